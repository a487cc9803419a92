#include "vkspline/gpu/closest_points.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec4.hpp>
#include <optional>
#include <string>

#include "gpu/commands.hpp"
#include "gpu/detail/stage.hpp"
#include "gpu/detail/vulkan_functions.hpp"
#include "gpu/pipeline.hpp"
#include "spirv/closest_query_comp.h"
#include "spirv/closest_tree_comp.h"
#include "vkspline/core/error.hpp"
#include "vkspline/gpu/buffer.hpp"
#include "vkspline/gpu/context.hpp"
#include "vkspline/gpu/resident_pieces.hpp"
#include "vkspline/shaders/spline_layout.h"

namespace vks::gpu {

static_assert(sizeof(GpuClosestResult) == 48);
static_assert(sizeof(layout::GpuBoxNode) == 32);
static_assert(sizeof(layout::ClosestTreePush) == 32);
static_assert(sizeof(layout::ClosestQueryPush) == 32);

struct ClosestPoints::Pipelines {
  ComputePipeline tree;
  ComputePipeline query;
};

std::uint32_t default_step_budget(const Context& context) {
  return context.device_info().type == VK_PHYSICAL_DEVICE_TYPE_CPU ? VKS_CLOSEST_STEP_BUDGET
                                                                   : VKS_CLOSEST_STEP_BUDGET_GPU;
}

ClosestPoints::ClosestPoints(Context& context) : context_(&context) {}
ClosestPoints::~ClosestPoints() = default;

ClosestPoints::Pipelines& ClosestPoints::pipelines(int degree) {
  if (degree < 1 || degree > VKS_MAX_PIECE_DEGREE) {
    throw SplineError("pieces of degree " + std::to_string(degree) + " are not supported");
  }
  auto& slot = pipelines_[static_cast<std::size_t>(degree)];
  if (!slot) {
    const std::uint32_t specialization[] = {0u, static_cast<std::uint32_t>(degree),
                                            default_step_budget(*context_)};
    slot.reset(
        new Pipelines{ComputePipeline(*context_, kClosestTreeComp, VKS_CLOSEST_TREE_BINDING_COUNT,
                                      sizeof(layout::ClosestTreePush), specialization),
                      ComputePipeline(*context_, kClosestQueryComp, VKS_CLOSEST_BINDING_COUNT,
                                      sizeof(layout::ClosestQueryPush), specialization)});
  }
  return *slot;
}

namespace {

std::uint32_t groups_for(std::uint64_t items) {
  return static_cast<std::uint32_t>((items + VKS_WORKGROUP_SIZE - 1) / VKS_WORKGROUP_SIZE);
}

void check_range(const Context& context, VkDeviceSize bytes, const std::string& what) {
  if (bytes > context.limits().maxStorageBufferRange) {
    throw_limit(what + " need " + std::to_string(bytes) +
                " bytes, more than maxStorageBufferRange: split the work");
  }
}

}  // namespace

std::vector<GpuClosestResult> ClosestPoints::find_raw(const CurveSource& source,
                                                      std::span<const Vec3> queries,
                                                      const ClosestPointsOptions& options) {
  const detail::Stage stage("finding closest points");
  source.check_context(*context_);
  if (!(options.tolerance > 0.0) || !std::isfinite(options.tolerance)) {
    throw_bad_input("the closest points' tolerance must be finite and > 0, got " +
                    std::to_string(options.tolerance));
  }
  std::vector<GpuClosestResult> rows(queries.size());
  if (queries.empty()) return rows;
  const Vec3 o = source.origin();
  std::vector<glm::vec4> local(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const Vec3& q = queries[i];
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) {
      throw_bad_input("query point " + std::to_string(i) + " is not finite");
    }
    local[i] = glm::vec4(glm::vec3(q - o), 0.0f);
  }
  const std::uint64_t max_items =
      std::uint64_t{context_->limits().maxComputeWorkGroupCount[0]} * VKS_WORKGROUP_SIZE;
  if (queries.size() > max_items) {
    throw_limit(std::to_string(queries.size()) + " queries pass one dispatch (" +
                std::to_string(max_items) + "): send them in batches");
  }

  std::optional<ResidentPieces> converted;
  if (!source.is_pieces()) converted.emplace(ResidentPieces::bezier(source));
  const ResidentPieces& pieces = converted ? *converted : source.pieces();
  const std::uint64_t segments = pieces.piece_count();
  if (segments > (std::uint64_t{1} << VKS_CLOSEST_MAX_TREE_DEPTH)) {
    throw_limit("the closest points' tree takes at most 2^30 segments: split the curve");
  }
  std::uint64_t leaf_first = 1;
  while (leaf_first < segments) leaf_first *= 2;
  if (leaf_first > max_items) throw_limit("the tree's leaves pass one dispatch: split the curve");
  const VkDeviceSize tree_bytes = 2 * leaf_first * sizeof(layout::GpuBoxNode);
  check_range(*context_, tree_bytes, "the tree's nodes");
  check_range(*context_, queries.size() * sizeof(GpuClosestResult), "the results");
  if (options.max_passes == 0) throw_bad_input("the closest points' max_passes must be >= 1");

  Pipelines& pipes = pipelines(pieces.degree());
  Buffer tree(*context_, tree_bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::DeviceLocal);
  const Buffer query_buffer = upload_device_local(*context_, std::as_bytes(std::span(local)),
                                                  VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  Buffer results(*context_, queries.size() * sizeof(GpuClosestResult),
                 VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                 MemoryUse::DeviceLocal);
  // The first pass keeps no state: its state and slots bindings are a placeholder.
  const Buffer placeholder(*context_, 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                           MemoryUse::DeviceLocal);
  DescriptorPool descriptors(*context_, {&pipes.tree, &pipes.query});
  const VkDescriptorSet tree_set =
      descriptors.allocate(pipes.tree, {{VKS_CLOSEST_TREE_BINDING_PIECES, pieces.pieces_buffer()},
                                        {VKS_CLOSEST_TREE_BINDING_TREE, tree.get()}});
  const VkDescriptorSet query_set =
      descriptors.allocate(pipes.query, {{VKS_CLOSEST_BINDING_PIECES, pieces.pieces_buffer()},
                                         {VKS_CLOSEST_BINDING_TREE, tree.get()},
                                         {VKS_CLOSEST_BINDING_QUERIES, query_buffer.get()},
                                         {VKS_CLOSEST_BINDING_RESULTS, results.get()},
                                         {VKS_CLOSEST_BINDING_STATE, placeholder.get()},
                                         {VKS_CLOSEST_BINDING_SLOTS, placeholder.get()}});
  layout::ClosestQueryPush qp{};
  qp.query_count = static_cast<std::uint32_t>(queries.size());
  qp.leaf_first = static_cast<std::uint32_t>(leaf_first);
  qp.segment_count = static_cast<std::uint32_t>(segments);
  qp.use_tree = options.use_tree ? 1u : 0u;
  qp.tolerance = static_cast<float>(options.tolerance);
  qp.mode = 0;
  qp.step_limit = options.step_limit;
  context_->submit_and_wait([&](VkCommandBuffer cb) {
    layout::ClosestTreePush tp{};
    tp.mode = 0;
    tp.leaf_first = static_cast<std::uint32_t>(leaf_first);
    tp.segment_count = static_cast<std::uint32_t>(segments);
    pipes.tree.bind(cb, tree_set, &tp);
    vkCmdDispatch(cb, groups_for(leaf_first), 1, 1);
    for (std::uint64_t first = leaf_first / 2; first >= 1; first /= 2) {
      compute_barrier(cb);
      tp.mode = 1;
      tp.first = static_cast<std::uint32_t>(first);
      tp.count = static_cast<std::uint32_t>(first);
      pipes.tree.bind(cb, tree_set, &tp);
      vkCmdDispatch(cb, groups_for(first), 1, 1);
    }
    compute_barrier(cb);
    pipes.query.bind(cb, query_set, &qp);
    vkCmdDispatch(cb, groups_for(queries.size()), 1, 1);
  });
  read_device_buffer(*context_, results.get(), rows.data(), rows.size() * sizeof(GpuClosestResult));
  if (options.max_passes == 1) return rows;

  // Resumption: the queries the budget stopped, in slots of a state buffer sized for them
  // (in chunks where they pass maxStorageBufferRange), until none is left or max_passes.
  std::vector<std::uint32_t> unfinished;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].status == VKS_CLOSEST_UNFINISHED)
      unfinished.push_back(static_cast<std::uint32_t>(i));
  }
  if (unfinished.empty()) return rows;
  constexpr VkDeviceSize kStateBytes = VKS_CLOSEST_STATE_WORDS * sizeof(std::uint32_t);
  const std::size_t chunk = static_cast<std::size_t>(
      std::min<VkDeviceSize>(context_->limits().maxStorageBufferRange / kStateBytes, max_items));
  for (std::size_t first = 0; first < unfinished.size(); first += chunk) {
    const std::size_t count = std::min(chunk, unfinished.size() - first);
    std::vector<std::uint32_t> slot_words(count + 1, 0u);
    std::copy_n(unfinished.begin() + static_cast<std::ptrdiff_t>(first), count,
                slot_words.begin() + 1);
    const Buffer slots =
        upload_device_local(*context_, std::as_bytes(std::span(slot_words)),
                            VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
                                VK_BUFFER_USAGE_TRANSFER_DST_BIT);
    const Buffer state(*context_, count * kStateBytes,
                       VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                       MemoryUse::DeviceLocal);
    // Each chunk's own set, from its own pool (the first pool holds the first pass's two).
    DescriptorPool resume_descriptors(*context_, {&pipes.query});
    const VkDescriptorSet resume_set = resume_descriptors.allocate(
        pipes.query, {{VKS_CLOSEST_BINDING_PIECES, pieces.pieces_buffer()},
                      {VKS_CLOSEST_BINDING_TREE, tree.get()},
                      {VKS_CLOSEST_BINDING_QUERIES, query_buffer.get()},
                      {VKS_CLOSEST_BINDING_RESULTS, results.get()},
                      {VKS_CLOSEST_BINDING_STATE, state.get()},
                      {VKS_CLOSEST_BINDING_SLOTS, slots.get()}});
    layout::ClosestQueryPush rp = qp;
    rp.mode = 1;
    rp.query_count = static_cast<std::uint32_t>(count);
    for (std::uint32_t pass = 2; pass <= options.max_passes; ++pass) {
      context_->submit_and_wait([&](VkCommandBuffer cb) {
        // The earlier passes' and readbacks' uses before the counter's reset and this pass.
        memory_barrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                       VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT,
                       VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                       VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT |
                           VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT);
        if (pass == 2) vkCmdFillBuffer(cb, state.get(), 0, VK_WHOLE_SIZE, 0u);
        vkCmdFillBuffer(cb, slots.get(), 0, sizeof(std::uint32_t), 0u);
        memory_barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                       VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                       VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
        pipes.query.bind(cb, resume_set, &rp);
        vkCmdDispatch(cb, groups_for(count), 1, 1);
      });
      std::uint32_t left = 0;
      read_device_buffer(*context_, slots.get(), &left, sizeof left);
      if (left == 0) break;
    }
  }
  read_device_buffer(*context_, results.get(), rows.data(), rows.size() * sizeof(GpuClosestResult));
  return rows;
}

std::vector<GpuClosestPoint> ClosestPoints::find(const CurveSource& source,
                                                 std::span<const Vec3> queries,
                                                 const ClosestPointsOptions& options) {
  const std::vector<GpuClosestResult> rows = find_raw(source, queries, options);
  const Vec3 o = source.origin();
  std::vector<GpuClosestPoint> out(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const GpuClosestResult& r = rows[i];
    GpuClosestPoint& g = out[i];
    g.nearest.segment = r.segment;
    g.nearest.u = r.u;
    g.nearest.point = o + Vec3(r.point[0], r.point[1], r.point[2]);
    g.nearest.distance = glm::length(g.nearest.point - queries[i]);
    g.certified = r.certified;
    g.segments_examined = r.segments_examined;
    g.status = r.status;
    g.passes = r.passes;
  }
  return out;
}

}  // namespace vks::gpu
