#include "vkspline/gpu/arc_length.hpp"

#include <string>

#include "gpu/commands.hpp"
#include "gpu/detail/stage.hpp"
#include "gpu/detail/vulkan_functions.hpp"
#include "gpu/pipeline.hpp"
#include "gpu/scan.hpp"
#include "spirv/arc_length_panels_comp.h"
#include "spirv/arc_length_scan_comp.h"
#include "vkspline/core/arc_length.hpp"
#include "vkspline/core/error.hpp"
#include "vkspline/gpu/context.hpp"
#include "vkspline/shaders/spline_layout.h"

namespace vks::gpu {
namespace {

static_assert(sizeof(layout::GpuArcPanel) == 32);
static_assert(sizeof(layout::ArcLengthPush) == 80);
static_assert(sizeof(layout::ArcScanPush) == 16);
static_assert(VKS_ARC_GAUSS_POINTS % 4 == 0);

void check_fits(const Context& context, VkDeviceSize bytes, const std::string& what) {
  if (bytes > context.limits().maxStorageBufferRange) {
    throw_limit(what + " need " + std::to_string(bytes) +
                " bytes, more than this device's maxStorageBufferRange of " +
                std::to_string(context.limits().maxStorageBufferRange) +
                ": split the curve into several, or measure it on the CPU");
  }
}

Buffer device_buffer(Context& context, VkDeviceSize bytes, const std::string& what) {
  check_fits(context, bytes, what);
  return Buffer(context, bytes < 16 ? 16 : bytes,
                VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
                    VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                MemoryUse::DeviceLocal);
}

std::uint32_t groups_for(const Context& context, std::uint64_t invocations) {
  const std::uint64_t groups = (invocations + VKS_WORKGROUP_SIZE - 1) / VKS_WORKGROUP_SIZE;
  if (groups > context.limits().maxComputeWorkGroupCount[0]) {
    throw_limit(std::to_string(invocations) +
                " pieces need more workgroups than this device dispatches at once: split the "
                "curve into several");
  }
  return static_cast<std::uint32_t>(groups < 1 ? 1 : groups);
}

}  // namespace

std::vector<double> ArcLengths::read_table() const {
  std::vector<glm::vec2> raw(piece_count_ + 1);
  read_device_buffer(*context_, table_.get(), raw.data(), raw.size() * sizeof(glm::vec2));
  std::vector<double> out(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    out[i] = static_cast<double>(raw[i].x) + static_cast<double>(raw[i].y);
  }
  return out;
}

std::vector<GpuArcPanel> ArcLengths::read_panels() const {
  std::vector<GpuArcPanel> out(panel_count_);
  if (!out.empty()) {
    read_device_buffer(*context_, panels_.get(), out.data(), out.size() * sizeof(GpuArcPanel));
  }
  return out;
}

std::vector<std::uint32_t> ArcLengths::read_panel_offsets() const {
  std::vector<std::uint32_t> out(piece_count_ + 1);
  read_device_buffer(*context_, offsets_.get(), out.data(), out.size() * sizeof(std::uint32_t));
  return out;
}

std::vector<float> ArcLengths::read_piece_bounds() const {
  std::vector<float> out(piece_count_);
  read_device_buffer(*context_, bounds_.get(), out.data(), out.size() * sizeof(float));
  return out;
}

ArcLength::ArcLength(Context& context, const ArcLengthOptions& options)
    : context_(&context), options_(options) {
  if (!(options.tolerance > 0.0f) || !std::isfinite(options.tolerance)) {
    throw_bad_input("gpu::ArcLength: the tolerance must be finite and > 0");
  }
  if (options.max_depth > VKS_ARC_MAX_DEPTH) {
    throw_bad_input("gpu::ArcLength: max_depth must be 0 to " + std::to_string(VKS_ARC_MAX_DEPTH));
  }
  const detail::Stage stage("building the arc-length pipelines");
  scan_ = std::make_unique<ExclusiveScan>(context);
  table_scan_ = std::make_unique<ComputePipeline>(
      context, kArcLengthScanComp, VKS_ARC_SCAN_BINDING_COUNT, sizeof(layout::ArcScanPush));
}

ArcLength::~ArcLength() = default;

const ComputePipeline& ArcLength::panels_pipeline(int degree) const {
  auto& slot = panels_[degree];
  if (!slot) {
    const std::uint32_t specialization[] = {0u, static_cast<std::uint32_t>(degree)};
    static_assert(VKS_SPEC_DEGREE == 1);
    slot = std::make_unique<ComputePipeline>(*context_, kArcLengthPanelsComp, VKS_ARC_BINDING_COUNT,
                                             sizeof(layout::ArcLengthPush), specialization);
  }
  return *slot;
}

ArcLengths ArcLength::measure(const CurveSource& source) const {
  source.check_context(*context_);
  const detail::Stage stage("measuring arc length");
  Context& context = *context_;
  ArcLengths out;
  out.context_ = &context;
  if (!source.is_pieces()) out.owned_.emplace(ResidentPieces::bezier(source));
  const ResidentPieces& pieces = out.owned_ ? *out.owned_ : source.pieces();
  out.pieces_buffer_ = pieces.pieces_buffer();
  out.piece_count_ = pieces.piece_count();
  out.degree_ = pieces.degree();
  out.closed_ = pieces.closed();
  out.origin_ = pieces.origin();
  const std::uint64_t n = out.piece_count_;
  const std::string what = std::to_string(n) + " pieces' arc lengths";
  out.offsets_ = device_buffer(context, (n + 1) * sizeof(std::uint32_t), what);
  out.lengths_ = device_buffer(context, n * sizeof(glm::vec2), what);
  out.bounds_ = device_buffer(context, n * sizeof(float), what);
  out.table_ = device_buffer(context, (n + 1) * sizeof(glm::vec2), what);

  const GaussRule rule = gauss_legendre(VKS_ARC_GAUSS_POINTS);
  layout::ArcLengthPush push{};
  for (int i = 0; i < VKS_ARC_GAUSS_POINTS; ++i) {
    push.nodes[i / 4][i % 4] = static_cast<float>(rule.nodes[static_cast<std::size_t>(i)]);
    push.weights[i / 4][i % 4] = static_cast<float>(rule.weights[static_cast<std::size_t>(i)]);
  }
  push.piece_count = static_cast<std::uint32_t>(n);
  push.max_depth = options_.max_depth;
  push.tolerance = options_.tolerance;
  const ComputePipeline& pipeline = panels_pipeline(out.degree_);
  const std::uint32_t groups = groups_for(context, n);

  // Count, then scan the counts (n + 1 values, the last 0: offsets[n] = the total).
  DescriptorPool count_sets(context, {&pipeline});
  // The panels buffer does not exist yet: the count pass binds a placeholder it never writes.
  Buffer placeholder = device_buffer(context, 16, what);
  const VkDescriptorSet count_set =
      count_sets.allocate(pipeline, {{VKS_ARC_BINDING_PIECES, out.pieces_buffer_},
                                     {VKS_ARC_BINDING_OFFSETS, out.offsets_.get()},
                                     {VKS_ARC_BINDING_PANELS, placeholder.get()},
                                     {VKS_ARC_BINDING_LENGTHS, out.lengths_.get()},
                                     {VKS_ARC_BINDING_BOUNDS, out.bounds_.get()}});
  std::unique_ptr<ExclusiveScan::Recording> scanned;
  context.submit_and_wait([&](VkCommandBuffer cb) {
    vkCmdFillBuffer(cb, out.offsets_.get(), 0, VK_WHOLE_SIZE, 0u);
    memory_barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                   VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                   VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
    push.mode = 0u;
    pipeline.bind(cb, count_set, &push);
    vkCmdDispatch(cb, groups, 1, 1);
    compute_barrier(cb);
    scanned = scan_->record(cb, out.offsets_.get(), n + 1);
  });
  const std::uint32_t total = scanned->read_total();
  if (total == VKS_SCAN_SATURATED) {
    throw_limit(std::to_string(n) +
                " pieces need more than 2^32 arc-length panels: raise the tolerance or lower "
                "max_depth");
  }
  out.panel_count_ = total;
  out.panels_ = device_buffer(context, static_cast<VkDeviceSize>(total) * sizeof(GpuArcPanel),
                              std::to_string(total) + " arc-length panels");

  // Emit, then the float-float table: reduce level by level, then down-sweep from the top.
  std::vector<std::uint64_t> counts = {n};
  while (counts.back() > VKS_ARC_SCAN_RUN) {
    counts.push_back((counts.back() + VKS_ARC_SCAN_RUN - 1) / VKS_ARC_SCAN_RUN);
  }
  std::vector<Buffer> sums;            // level j >= 1's values
  std::vector<Buffer> scanned_levels;  // level j >= 1's exclusive scans (count + 1)
  for (std::size_t j = 1; j < counts.size(); ++j) {
    sums.push_back(device_buffer(context, counts[j] * sizeof(glm::vec2), what));
    scanned_levels.push_back(device_buffer(context, (counts[j] + 1) * sizeof(glm::vec2), what));
  }
  auto values = [&](std::size_t j) { return j == 0 ? out.lengths_.get() : sums[j - 1].get(); };
  auto scanned_of = [&](std::size_t j) {
    return j == 0 ? out.table_.get() : scanned_levels[j - 1].get();
  };
  DescriptorPool sets(context, {&pipeline, table_scan_.get()},
                      static_cast<std::uint32_t>(2 * counts.size() + 1));
  const VkDescriptorSet emit_set =
      sets.allocate(pipeline, {{VKS_ARC_BINDING_PIECES, out.pieces_buffer_},
                               {VKS_ARC_BINDING_OFFSETS, out.offsets_.get()},
                               {VKS_ARC_BINDING_PANELS, out.panels_.get()},
                               {VKS_ARC_BINDING_LENGTHS, out.lengths_.get()},
                               {VKS_ARC_BINDING_BOUNDS, out.bounds_.get()}});
  context.submit_and_wait([&](VkCommandBuffer cb) {
    push.mode = 1u;
    pipeline.bind(cb, emit_set, &push);
    vkCmdDispatch(cb, groups, 1, 1);
    compute_barrier(cb);
    for (std::size_t j = 0; j + 1 < counts.size(); ++j) {  // reduce level j into j + 1
      const VkDescriptorSet set =
          sets.allocate(*table_scan_, {{VKS_ARC_SCAN_BINDING_IN, values(j)},
                                       {VKS_ARC_SCAN_BINDING_OFFSETS, values(j)},
                                       {VKS_ARC_SCAN_BINDING_OUT, values(j + 1)}});
      const layout::ArcScanPush scan_push{static_cast<std::uint32_t>(counts[j]), 0u, 0u, 0u};
      table_scan_->bind(cb, set, &scan_push);
      vkCmdDispatch(cb, groups_for(context, counts[j + 1]), 1, 1);
      compute_barrier(cb);
    }
    for (std::size_t j = counts.size(); j-- > 0;) {  // down-sweep level j
      const bool top = j + 1 == counts.size();
      const VkDescriptorSet set = sets.allocate(
          *table_scan_, {{VKS_ARC_SCAN_BINDING_IN, values(j)},
                         {VKS_ARC_SCAN_BINDING_OFFSETS, top ? values(j) : scanned_of(j + 1)},
                         {VKS_ARC_SCAN_BINDING_OUT, scanned_of(j)}});
      const layout::ArcScanPush scan_push{static_cast<std::uint32_t>(counts[j]), 1u, top ? 0u : 1u,
                                          0u};
      table_scan_->bind(cb, set, &scan_push);
      const std::uint64_t runs = (counts[j] + VKS_ARC_SCAN_RUN - 1) / VKS_ARC_SCAN_RUN;
      vkCmdDispatch(cb, groups_for(context, runs), 1, 1);
      compute_barrier(cb);
    }
    memory_barrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                   VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                   VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT);
  });
  const std::vector<double> table = out.read_table();
  out.length_ = table.back();
  double bound = 0.0;
  for (float b : out.read_piece_bounds()) bound += b;
  out.truncation_bound_ = bound;
  return out;
}

}  // namespace vks::gpu
