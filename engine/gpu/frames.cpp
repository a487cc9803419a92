#include "vkspline/gpu/frames.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <glm/geometric.hpp>
#include <string>

#include "gpu/commands.hpp"
#include "gpu/detail/stage.hpp"
#include "gpu/pipeline.hpp"
#include "vkspline/core/error.hpp"
#include "vkspline/gpu/context.hpp"
#include "vkspline/gpu/resident_pieces.hpp"

// The generated headers define internal-linkage arrays: only this file includes these.
#include "gpu/detail/vulkan_functions.hpp"
#include "spirv/frames_eval_comp.h"
#include "spirv/frames_finish_comp.h"
#include "spirv/frames_scan_apply_comp.h"
#include "spirv/frames_scan_blocks_comp.h"
#include "spirv/frames_step_comp.h"

namespace vks::gpu {
namespace {

static_assert(sizeof(layout::GpuFrame) == 64);
static_assert(offsetof(layout::GpuFrame, normal) == 32);
static_assert(offsetof(layout::GpuFrame, frenet) == 60);
static_assert(sizeof(layout::GpuFrameMap) == 32);
static_assert(sizeof(layout::FramesPush) == 48);
static_assert(sizeof(layout::GpuSpacedPoint) == 32);

std::uint64_t blocks_of(std::uint64_t count) {
  return (count + VKS_FRAMES_SCAN_BLOCK - 1) / VKS_FRAMES_SCAN_BLOCK;
}

}  // namespace

struct Framer::Pipelines {
  ComputePipeline step;
  ComputePipeline finish;
  ComputePipeline scan_blocks;
  ComputePipeline scan_apply;
  std::array<std::unique_ptr<ComputePipeline>, VKS_MAX_PIECE_DEGREE + 1> eval;
};

Framer::Framer(Context& context) : context_(&context) {
  const auto push = static_cast<std::uint32_t>(sizeof(layout::FramesPush));
  const auto scan_push = static_cast<std::uint32_t>(sizeof(layout::ScanPush));
  pipelines_.reset(new Pipelines{
      .step = ComputePipeline(context, kFramesStepComp, VKS_FRAMES_BINDING_COUNT, push),
      .finish = ComputePipeline(context, kFramesFinishComp, VKS_FRAMES_BINDING_COUNT, push),
      .scan_blocks =
          ComputePipeline(context, kFramesScanBlocksComp, VKS_FRAMES_SCAN_BINDING_COUNT, scan_push),
      .scan_apply =
          ComputePipeline(context, kFramesScanApplyComp, VKS_FRAMES_SCAN_BINDING_COUNT, scan_push),
      .eval = {}});
}

Framer::~Framer() = default;

const ComputePipeline& Framer::eval_pipeline(int degree) {
  if (degree < 1 || degree > VKS_MAX_PIECE_DEGREE) {
    throw SplineError("pieces of degree " + std::to_string(degree) + " are not supported (1.." +
                      std::to_string(VKS_MAX_PIECE_DEGREE) + ")");
  }
  std::unique_ptr<ComputePipeline>& slot = pipelines_->eval[static_cast<std::size_t>(degree)];
  if (!slot) {
    // constant_id 0 is not declared by frames_eval.comp; VKS_SPEC_DEGREE is 1.
    const std::uint32_t specialization[] = {0u, static_cast<std::uint32_t>(degree)};
    slot = std::make_unique<ComputePipeline>(*context_, kFramesEvalComp, VKS_FRAMES_BINDING_COUNT,
                                             sizeof(layout::FramesPush), specialization);
  }
  return *slot;
}

FrameBuffer Framer::frames(const CurveSource& source, std::span<const GpuSpacedPoint> samples,
                           double length, const CurveFrameOptions& options) {
  if (samples.empty()) throw_bad_input("Framer::frames: no samples to evaluate the frames at");
  // The CPU reference's checks (curve_frames), so both refuse the same samples.
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const GpuSpacedPoint& p = samples[i];
    if (p.segment >= source.segment_count() || !(p.u >= 0.0f && p.u <= 1.0f) ||
        !std::isfinite(p.s)) {
      throw_bad_input("Framer::frames: sample " + std::to_string(i) + " (segment " +
                      std::to_string(p.segment) + ", u " + std::to_string(p.u) + ", s " +
                      std::to_string(p.s) + ") is not on the curve of " +
                      std::to_string(source.segment_count()) +
                      " segments: segment < count, u in [0, 1], s finite");
    }
  }
  const Buffer uploaded =
      upload_device_local(*context_, std::as_bytes(samples), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  return frames(source, uploaded.get(), samples.size(), length, options);
}

FrameBuffer Framer::frames(const CurveSource& source, VkBuffer samples, std::uint64_t count,
                           double length, const CurveFrameOptions& options) {
  const detail::Stage stage("computing frames");
  source.check_context(*context_);
  if (count == 0) throw_bad_input("Framer::frames: no samples to evaluate the frames at");
  if (!(length > 0.0) || !std::isfinite(length)) {
    throw_bad_input("Framer::frames: the curve's length must be a positive number");
  }
  const double up_length = glm::length(options.up);
  if (!(up_length > 0.0) || !std::isfinite(up_length)) {
    throw_bad_input("Framer::frames: the up vector must be finite and non-zero");
  }
  if (!(options.zero_curvature >= 0.0) || !std::isfinite(options.zero_curvature)) {
    throw_bad_input("Framer::frames: zero_curvature must be a non-negative number");
  }
  if (source.is_pieces()) {
    const ResidentPieces& pieces = source.pieces();
    return run(source, pieces.pieces_buffer(), pieces.degree(), samples, count, length, options);
  }
  const ResidentPieces pieces = ResidentPieces::bezier(source);
  return run(source, pieces.pieces_buffer(), 3, samples, count, length, options);
}

FrameBuffer Framer::run(const CurveSource& source, VkBuffer pieces, int degree, VkBuffer samples,
                        std::uint64_t count, double length, const CurveFrameOptions& options) {
  const ComputePipeline& eval = eval_pipeline(degree);
  const bool rmf = options.method == CurveFrameMethod::RotationMinimizing;
  const bool distribute = rmf && source.closed() && options.distribute_holonomy;
  const std::uint64_t total = count + (distribute ? 1 : 0);

  const VkDeviceSize range = context_->limits().maxStorageBufferRange;
  if (total > 0xFFFFFFFFull || total * sizeof(GpuFrame) > range) {
    throw_limit("frames at " + std::to_string(count) + " samples exceed one storage buffer on " +
                "this device (" + std::to_string(range) + " bytes): use fewer samples");
  }

  FrameBuffer out;
  out.context_ = context_;
  out.count_ = count;
  out.origin_ = source.origin();
  out.frames_ = Buffer(*context_, total * sizeof(GpuFrame),
                       VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                       MemoryUse::DeviceLocal);
  // The scan's levels: level 0 the elements, level j + 1 the block totals of level j.
  std::vector<std::uint64_t> counts{total};
  while (counts.back() > VKS_FRAMES_SCAN_BLOCK) counts.push_back(blocks_of(counts.back()));
  std::vector<Buffer> levels;
  for (const std::uint64_t c : counts) {
    levels.emplace_back(*context_, std::max<VkDeviceSize>(c * sizeof(layout::GpuFrameMap), 32),
                        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::DeviceLocal);
  }
  // The last level's total (one block's), unused.
  const Buffer last_total(*context_, sizeof(layout::GpuFrameMap),
                          VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::DeviceLocal);

  const auto n_levels = static_cast<std::uint32_t>(counts.size());
  DescriptorPool descriptors(*context_, 3 + 2 * n_levels,
                             3 * VKS_FRAMES_BINDING_COUNT + 4 * n_levels);
  const std::initializer_list<BufferBinding> bindings = {
      {VKS_FRAMES_BINDING_PIECES, pieces},
      {VKS_FRAMES_BINDING_SAMPLES, samples},
      {VKS_FRAMES_BINDING_FRAMES, out.frames_.get()},
      {VKS_FRAMES_BINDING_MAPS, levels[0].get()}};
  const VkDescriptorSet eval_set = descriptors.allocate(eval, bindings);
  const VkDescriptorSet step_set = descriptors.allocate(pipelines_->step, bindings);
  const VkDescriptorSet finish_set = descriptors.allocate(pipelines_->finish, bindings);
  std::vector<VkDescriptorSet> block_sets, apply_sets;
  for (std::uint32_t j = 0; j < n_levels; ++j) {
    const VkBuffer sums = j + 1 < n_levels ? levels[j + 1].get() : last_total.get();
    const std::initializer_list<BufferBinding> scan = {
        {VKS_FRAMES_SCAN_BINDING_DATA, levels[j].get()}, {VKS_FRAMES_SCAN_BINDING_SUMS, sums}};
    block_sets.push_back(descriptors.allocate(pipelines_->scan_blocks, scan));
    apply_sets.push_back(descriptors.allocate(pipelines_->scan_apply, scan));
  }

  layout::FramesPush push{};
  const Vec3 up = options.up / glm::length(options.up);
  push.up =
      glm::vec4(static_cast<float>(up.x), static_cast<float>(up.y), static_cast<float>(up.z), 0.0f);
  push.count = static_cast<std::uint32_t>(count);
  push.total = static_cast<std::uint32_t>(total);
  push.method = rmf ? VKS_FRAMES_METHOD_RMF : VKS_FRAMES_METHOD_FRENET;
  push.arc_length = static_cast<float>(length);
  push.zero_curvature = static_cast<float>(options.zero_curvature);
  push.distribute = distribute ? 1u : 0u;
  push.piece_count = static_cast<std::uint32_t>(source.segment_count());

  const std::uint64_t max_groups = context_->limits().maxComputeWorkGroupCount[0];
  // One per-sample pass over `items` in dispatches of at most max_groups groups.
  auto per_sample = [&](VkCommandBuffer cb, const ComputePipeline& pipeline, VkDescriptorSet set,
                        std::uint64_t items) {
    const std::uint64_t groups = (items + VKS_WORKGROUP_SIZE - 1) / VKS_WORKGROUP_SIZE;
    for (std::uint64_t g = 0; g < groups; g += max_groups) {
      layout::FramesPush p = push;
      p.first = static_cast<std::uint32_t>(g * VKS_WORKGROUP_SIZE);
      pipeline.bind(cb, set, &p);
      vkCmdDispatch(cb, static_cast<std::uint32_t>(std::min(groups - g, max_groups)), 1, 1);
    }
    compute_barrier(cb);
  };
  auto per_block = [&](VkCommandBuffer cb, const ComputePipeline& pipeline, VkDescriptorSet set,
                       std::uint64_t values) {
    const std::uint64_t blocks = std::max<std::uint64_t>(blocks_of(values), 1);
    for (std::uint64_t first = 0; first < blocks; first += max_groups) {
      const layout::ScanPush p{static_cast<std::uint32_t>(values),
                               static_cast<std::uint32_t>(first), 0, 0};
      pipeline.bind(cb, set, &p);
      vkCmdDispatch(cb, static_cast<std::uint32_t>(std::min(blocks - first, max_groups)), 1, 1);
    }
    compute_barrier(cb);
  };

  context_->submit_and_wait([&](VkCommandBuffer cb) {
    per_sample(cb, eval, eval_set, total);
    per_sample(cb, pipelines_->step, step_set, total);
    for (std::uint32_t j = 0; j < n_levels; ++j) {
      per_block(cb, pipelines_->scan_blocks, block_sets[j], counts[j]);
    }
    for (std::uint32_t j = n_levels - 1; j-- > 0;) {
      per_block(cb, pipelines_->scan_apply, apply_sets[j], counts[j]);
    }
    per_sample(cb, pipelines_->finish, finish_set, count);
    memory_barrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                   VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                   VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT);
  });
  return out;
}

std::vector<GpuFrame> FrameBuffer::read() const {
  std::vector<GpuFrame> out(count_);
  read_device_buffer(*context_, frames_.get(), out.data(), count_ * sizeof(GpuFrame));
  return out;
}

std::vector<GpuSpacedPoint> spaced_points(std::span<const FrameParameter> samples) {
  std::vector<GpuSpacedPoint> out(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    out[i].segment = samples[i].segment;
    out[i].u = static_cast<float>(samples[i].u);
    out[i].s = static_cast<float>(samples[i].s);
    out[i].index = static_cast<std::uint32_t>(i);
  }
  return out;
}

}  // namespace vks::gpu
