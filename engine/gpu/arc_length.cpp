#include "vkspline/gpu/arc_length.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <span>
#include <string>

#include "gpu/commands.hpp"
#include "gpu/detail/stage.hpp"
#include "gpu/detail/vulkan_functions.hpp"
#include "gpu/pipeline.hpp"
#include "gpu/scan.hpp"
#include "spirv/arc_length_panels_comp.h"
#include "spirv/arc_length_scan_comp.h"
#include "spirv/arc_length_spacing_comp.h"
#include "vkspline/core/arc_length.hpp"
#include "vkspline/core/error.hpp"
#include "vkspline/gpu/context.hpp"
#include "vkspline/shaders/spline_layout.h"

namespace vks::gpu {
namespace {

static_assert(sizeof(layout::GpuArcPanel) == 32);
static_assert(sizeof(layout::ArcLengthPush) == 96);
static_assert(sizeof(layout::ArcScanPush) == 16);
static_assert(VKS_ARC_GAUSS_POINTS % 4 == 0);
static_assert(sizeof(layout::GpuSpacedPoint) == 32);
static_assert(sizeof(layout::GpuSpacingStart) == 8);
static_assert(sizeof(layout::SpacingPush) == 96);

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

void ArcLength::record_ff_scan(VkCommandBuffer cb, DescriptorPool& sets,
                               std::vector<Buffer>& scratch, VkBuffer in, VkBuffer out,
                               std::uint64_t count) const {
  Context& context = *context_;
  // Reduce level by level, then down-sweep from the top (arc_length_scan.comp).
  std::vector<std::uint64_t> counts = {count};
  while (counts.back() > VKS_ARC_SCAN_RUN) {
    counts.push_back((counts.back() + VKS_ARC_SCAN_RUN - 1) / VKS_ARC_SCAN_RUN);
  }
  std::vector<VkBuffer> values = {in};
  std::vector<VkBuffer> scanned = {out};
  for (std::size_t j = 1; j < counts.size(); ++j) {
    scratch.push_back(device_buffer(context, counts[j] * sizeof(glm::vec4), "the panel scan"));
    values.push_back(scratch.back().get());
    scratch.push_back(
        device_buffer(context, (counts[j] + 1) * sizeof(glm::vec4), "the panel scan"));
    scanned.push_back(scratch.back().get());
  }
  for (std::size_t j = 0; j + 1 < counts.size(); ++j) {  // reduce level j into j + 1
    const VkDescriptorSet set =
        sets.allocate(*table_scan_, {{VKS_ARC_SCAN_BINDING_IN, values[j]},
                                     {VKS_ARC_SCAN_BINDING_OFFSETS, values[j]},
                                     {VKS_ARC_SCAN_BINDING_OUT, values[j + 1]}});
    const layout::ArcScanPush push{static_cast<std::uint32_t>(counts[j]), 0u, 0u, 0u};
    table_scan_->bind(cb, set, &push);
    vkCmdDispatch(cb, groups_for(context, counts[j + 1]), 1, 1);
    compute_barrier(cb);
  }
  for (std::size_t j = counts.size(); j-- > 0;) {  // down-sweep level j
    const bool top = j + 1 == counts.size();
    const VkDescriptorSet set = sets.allocate(
        *table_scan_, {{VKS_ARC_SCAN_BINDING_IN, values[j]},
                       {VKS_ARC_SCAN_BINDING_OFFSETS, top ? values[j] : scanned[j + 1]},
                       {VKS_ARC_SCAN_BINDING_OUT, scanned[j]}});
    const layout::ArcScanPush push{static_cast<std::uint32_t>(counts[j]), 1u, top ? 0u : 1u, 0u};
    table_scan_->bind(cb, set, &push);
    const std::uint64_t runs = (counts[j] + VKS_ARC_SCAN_RUN - 1) / VKS_ARC_SCAN_RUN;
    vkCmdDispatch(cb, groups_for(context, runs), 1, 1);
    compute_barrier(cb);
  }
}

std::uint32_t ArcLength::ff_scan_levels(std::uint64_t count) {
  std::uint32_t levels = 1;
  while (count > VKS_ARC_SCAN_RUN) {
    count = (count + VKS_ARC_SCAN_RUN - 1) / VKS_ARC_SCAN_RUN;
    ++levels;
  }
  return levels;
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
  Buffer wholes = device_buffer(context, n * sizeof(float), what);
  out.offsets_ = device_buffer(context, (n + 1) * sizeof(std::uint32_t), what);
  out.lengths_ = device_buffer(context, n * sizeof(glm::vec2), what);
  out.bounds_ = device_buffer(context, n * sizeof(float), what);
  out.table_ = device_buffer(context, (n + 1) * sizeof(glm::vec2), what);
  Buffer status(context, sizeof(std::uint32_t),
                VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                MemoryUse::Readback);
  Buffer placeholder = device_buffer(context, 16, what);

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

  // One descriptor set per dispatch: every binding given, placeholders where a mode reads none.
  struct Bound {
    VkBuffer items = VK_NULL_HANDLE;
    VkBuffer counts = VK_NULL_HANDLE;
    VkBuffer next = VK_NULL_HANDLE;
    VkBuffer sums = VK_NULL_HANDLE;
    VkBuffer prefix = VK_NULL_HANDLE;
  };
  auto set_of = [&](DescriptorPool& pool, const Bound& b) {
    auto or_placeholder = [&](VkBuffer buffer) {
      return buffer != VK_NULL_HANDLE ? buffer : placeholder.get();
    };
    return pool.allocate(pipeline, {{VKS_ARC_BINDING_PIECES, out.pieces_buffer_},
                                    {VKS_ARC_BINDING_WHOLES, wholes.get()},
                                    {VKS_ARC_BINDING_ITEMS, or_placeholder(b.items)},
                                    {VKS_ARC_BINDING_COUNTS, or_placeholder(b.counts)},
                                    {VKS_ARC_BINDING_NEXT, or_placeholder(b.next)},
                                    {VKS_ARC_BINDING_OFFSETS, out.offsets_.get()},
                                    {VKS_ARC_BINDING_SUMS, or_placeholder(b.sums)},
                                    {VKS_ARC_BINDING_PREFIX, or_placeholder(b.prefix)},
                                    {VKS_ARC_BINDING_TABLE, out.table_.get()},
                                    {VKS_ARC_BINDING_LENGTHS, out.lengths_.get()},
                                    {VKS_ARC_BINDING_BOUNDS, out.bounds_.get()},
                                    {VKS_ARC_BINDING_STATUS, status.get()}});
  };
  auto dispatch = [&](VkCommandBuffer cb, VkDescriptorSet set, std::uint32_t mode,
                      std::uint64_t count, std::uint64_t invocations) {
    push.mode = mode;
    push.count = static_cast<std::uint32_t>(count);
    pipeline.bind(cb, set, &push);
    vkCmdDispatch(cb, groups_for(context, invocations), 1, 1);
    compute_barrier(cb);
  };

  // Level 0: the roots, classified and their counts scanned; each later level is expanded from
  // the one before, classified and scanned in one submission, the host sizing it from the
  // scan's total. Every level is a tiling of each piece's [0, 1] in order of (piece, u);
  // the last (no item split) is the panels.
  Buffer items = device_buffer(context, n * sizeof(GpuArcPanel), what);
  Buffer counts = device_buffer(context, n * sizeof(std::uint32_t), what);
  std::uint64_t count = n;
  std::uint32_t total = 0;
  {
    DescriptorPool pool(context, {&pipeline}, 2);
    const VkDescriptorSet set = set_of(pool, {items.get(), counts.get(), {}, {}, {}});
    std::unique_ptr<ExclusiveScan::Recording> scanned;
    context.submit_and_wait([&](VkCommandBuffer cb) {
      dispatch(cb, set, VKS_ARC_MODE_ROOTS, n, n);
      dispatch(cb, set, VKS_ARC_MODE_CLASSIFY, n, n);
      scanned = scan_->record(cb, counts.get(), n);
    });
    total = scanned->read_total();
  }
  for (std::uint32_t level = 1; total != count; ++level) {
    if (total == VKS_SCAN_SATURATED || level > options_.max_depth) {
      throw Error(ErrorCode::Internal,
                  "gpu::ArcLength: level " + std::to_string(level) + " of " + std::to_string(n) +
                      " pieces' panels would pass 2^32 items or max_depth: a bug to report");
    }
    const std::string level_what = std::to_string(total) + " arc-length panels";
    Buffer next =
        device_buffer(context, static_cast<VkDeviceSize>(total) * sizeof(GpuArcPanel), level_what);
    Buffer next_counts = device_buffer(
        context, static_cast<VkDeviceSize>(total) * sizeof(std::uint32_t), level_what);
    DescriptorPool pool(context, {&pipeline}, 2);
    const VkDescriptorSet expand = set_of(pool, {items.get(), counts.get(), next.get(), {}, {}});
    const VkDescriptorSet classify = set_of(pool, {next.get(), next_counts.get(), {}, {}, {}});
    std::unique_ptr<ExclusiveScan::Recording> scanned;
    const std::uint64_t next_count = total;
    context.submit_and_wait([&](VkCommandBuffer cb) {
      dispatch(cb, expand, VKS_ARC_MODE_EXPAND, count, count);
      dispatch(cb, classify, VKS_ARC_MODE_CLASSIFY, next_count, next_count);
      scanned = scan_->record(cb, next_counts.get(), next_count);
    });
    items = std::move(next);
    counts = std::move(next_counts);
    count = next_count;
    total = scanned->read_total();
  }
  out.panel_count_ = static_cast<std::uint32_t>(count);
  out.panels_ = std::move(items);
  out.scan_levels_ = ff_scan_levels(count);

  // The panels' sums, the float-float scan of (Q, bound), the prefixes and the table.
  const std::string panels_what = std::to_string(count) + " arc-length panels";
  Buffer sums = device_buffer(context, count * sizeof(glm::vec4), panels_what);
  Buffer prefix = device_buffer(context, (count + 1) * sizeof(glm::vec4), panels_what);
  std::vector<Buffer> scratch;
  DescriptorPool pool(context, {&pipeline, table_scan_.get()},
                      static_cast<std::uint32_t>(2 * ff_scan_levels(count) + 2));
  const VkDescriptorSet set = set_of(pool, {out.panels_.get(), {}, {}, sums.get(), prefix.get()});
  context.submit_and_wait([&](VkCommandBuffer cb) {
    vkCmdFillBuffer(cb, status.get(), 0, VK_WHOLE_SIZE, VKS_ARC_STATUS_OK);
    memory_barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                   VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                   VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
    dispatch(cb, set, VKS_ARC_MODE_PANELS, count, count);
    record_ff_scan(cb, pool, scratch, sums.get(), prefix.get(), count);
    dispatch(cb, set, VKS_ARC_MODE_FINISH, count, std::max<std::uint64_t>(count, n + 1));
    memory_barrier(
        cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
        VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_SHADER_READ_BIT,
        VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT |
            VK_PIPELINE_STAGE_HOST_BIT,
        VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_HOST_READ_BIT);
  });
  status.invalidate_for_host_reads();
  std::uint32_t bad = VKS_ARC_STATUS_OK;
  std::memcpy(&bad, status.mapped(), sizeof(bad));
  if (bad != VKS_ARC_STATUS_OK) {
    throw Error(ErrorCode::Internal,
                "gpu::ArcLength: the panels of piece " + std::to_string(bad) +
                    " do not tile its [0, 1] (the levels' classify and expand passes "
                    "disagree): a bug to report");
  }
  out.table_host_ = out.read_table();
  out.length_ = out.table_host_.back();
  double bound = 0.0;
  for (float b : out.read_piece_bounds()) bound += b;
  out.truncation_bound_ = bound;
  return out;
}

std::vector<GpuSpacedPoint> SpacedPoints::read() const {
  std::vector<GpuSpacedPoint> out(count_);
  if (!out.empty()) {
    read_device_buffer(*context_, points_.get(), out.data(), out.size() * sizeof(GpuSpacedPoint));
  }
  return out;
}

const ComputePipeline& ArcLength::spacing_pipeline(int degree) const {
  auto& slot = spacing_[degree];
  if (!slot) {
    const std::uint32_t specialization[] = {0u, static_cast<std::uint32_t>(degree)};
    slot = std::make_unique<ComputePipeline>(*context_, kArcLengthSpacingComp,
                                             VKS_SPACING_BINDING_COUNT, sizeof(layout::SpacingPush),
                                             specialization);
  }
  return *slot;
}

SpacedPoints ArcLength::space(const CurveSource& source, double spacing,
                              std::uint64_t max_points) const {
  const ArcLengths lengths = measure(source);
  return space(lengths, spacing, max_points);
}

SpacedPoints ArcLength::space(const ArcLengths& lengths, double spacing,
                              std::uint64_t max_points) const {
  if (lengths.context_ != context_) {
    throw_bad_input("gpu::ArcLength::space: the lengths were measured on another context");
  }
  if (!(spacing > 0.0) || !std::isfinite(spacing)) {
    throw_bad_input("the spacing must be finite and > 0, got " + std::to_string(spacing));
  }
  const detail::Stage stage("spacing points evenly by arc length");
  Context& context = *context_;
  const double length = lengths.length();
  const bool closed = lengths.closed();
  const std::uint64_t count = even_spacing_count(length, spacing, closed);
  const std::uint64_t regular = closed ? count : count - 1;  // #{i : i D < L}
  if (count > max_points || count > 0xFFFFFFFFull) {
    throw_limit("spacing " + std::to_string(spacing) + " on a curve of length " +
                std::to_string(length) + " gives " + std::to_string(count) +
                " points, more than the limit of " +
                std::to_string(std::min<std::uint64_t>(max_points, 0xFFFFFFFFull)) +
                ": ask for a larger spacing");
  }
  SpacedPoints out;
  out.context_ = &context;
  out.count_ = count;
  out.spacing_ = spacing;
  out.length_ = length;
  out.origin_ = lengths.origin();
  out.closed_ = closed;
  const std::string what = std::to_string(count) + " evenly spaced points";
  out.points_ = device_buffer(context, count * sizeof(GpuSpacedPoint), what);

  // Each piece's first point: #{i : i D < S_k}, the rule of even_spacing_count, in double.
  const std::vector<double>& table = lengths.table();
  const std::size_t n = lengths.piece_count();
  std::vector<layout::GpuSpacingStart> starts(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint64_t first =
        table[k] <= 0.0 ? 0 : std::min(even_spacing_count(table[k], spacing, true), regular);
    starts[k].first = static_cast<std::uint32_t>(k == 0 ? 0 : first);
    starts[k].base = static_cast<float>(static_cast<double>(starts[k].first) * spacing - table[k]);
  }
  check_fits(context, n * sizeof(layout::GpuSpacingStart), what);
  const Buffer starts_buffer = upload_device_local(context, std::as_bytes(std::span(starts)),
                                                   VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);

  const GaussRule rule = gauss_legendre(VKS_ARC_GAUSS_POINTS);
  layout::SpacingPush push{};
  for (int i = 0; i < VKS_ARC_GAUSS_POINTS; ++i) {
    push.nodes[i / 4][i % 4] = static_cast<float>(rule.nodes[static_cast<std::size_t>(i)]);
    push.weights[i / 4][i % 4] = static_cast<float>(rule.weights[static_cast<std::size_t>(i)]);
  }
  push.piece_count = static_cast<std::uint32_t>(n);
  push.point_count = static_cast<std::uint32_t>(count);
  push.regular_count = static_cast<std::uint32_t>(regular);
  push.spacing = static_cast<float>(spacing);
  const std::uint64_t groups = (count + VKS_WORKGROUP_SIZE - 1) / VKS_WORKGROUP_SIZE;
  const std::uint64_t max_x = context.limits().maxComputeWorkGroupCount[0];
  const std::uint64_t groups_x = std::max<std::uint64_t>(1, std::min(groups, max_x));
  const std::uint64_t groups_y = (groups + groups_x - 1) / groups_x;
  if (groups_y > context.limits().maxComputeWorkGroupCount[1]) {
    throw_limit(what +
                " need more workgroups than this device dispatches at once: ask for a "
                "larger spacing");
  }
  push.row_width = static_cast<std::uint32_t>(groups_x * VKS_WORKGROUP_SIZE);
  const ComputePipeline& pipeline = spacing_pipeline(lengths.degree());
  DescriptorPool pool(context, {&pipeline});
  const VkDescriptorSet set =
      pool.allocate(pipeline, {{VKS_SPACING_BINDING_PIECES, lengths.pieces_buffer()},
                               {VKS_SPACING_BINDING_TABLE, lengths.table_buffer()},
                               {VKS_SPACING_BINDING_FIRST, lengths.panel_offsets_buffer()},
                               {VKS_SPACING_BINDING_PANELS, lengths.panels_buffer()},
                               {VKS_SPACING_BINDING_STARTS, starts_buffer.get()},
                               {VKS_SPACING_BINDING_POINTS, out.points_.get()}});
  context.submit_and_wait([&](VkCommandBuffer cb) {
    pipeline.bind(cb, set, &push);
    vkCmdDispatch(cb, static_cast<std::uint32_t>(groups_x), static_cast<std::uint32_t>(groups_y),
                  1);
    memory_barrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                   VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                   VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT);
  });
  return out;
}

}  // namespace vks::gpu
