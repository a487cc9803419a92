#include "gpu/subdivider.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <glm/matrix.hpp>
#include <glm/vec2.hpp>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "core/error.hpp"
#include "gpu/commands.hpp"
#include "gpu/context.hpp"
#include "gpu/curve_constants.hpp"
#include "gpu/error.hpp"
#include "gpu/natural_solver.hpp"
#include "gpu/pipeline.hpp"
#include "gpu/resident_curve.hpp"
#include "gpu/resident_pieces.hpp"
#include "gpu/scan.hpp"

// The generated headers define internal-linkage arrays: only this file includes these.
#include "spirv/subdivide_count_comp.h"
#include "spirv/subdivide_emit_comp.h"
#include "spirv/subdivide_emit_leaves_comp.h"
#include "spirv/subdivide_expand_comp.h"
#include "spirv/subdivide_finish_comp.h"
#include "spirv/subdivide_leaves_comp.h"
#include "spirv/subdivide_offsets_comp.h"
#include "spirv/subdivide_pieces_count_comp.h"
#include "spirv/subdivide_pieces_emit_comp.h"
#include "spirv/subdivide_split_comp.h"

namespace vks::gpu {

// The C++ view of the shared structs must match std430 / push-constant offsets in GLSL.
namespace subdivide_layout_checks {
using layout::GpuVertex;
using layout::SubdivideHeader;
using layout::SubdivideParams;
using layout::SubdividePush;
static_assert(sizeof(GpuVertex) == 20 && offsetof(GpuVertex, u) == 4 &&
              offsetof(GpuVertex, position) == 8);
static_assert(offsetof(SubdivideParams, bezier_rows) == 64);
static_assert(offsetof(SubdivideParams, view_projection) == 128);
static_assert(offsetof(SubdivideParams, gather_offsets) == 192);
static_assert(offsetof(SubdivideParams, gather_stride) == 208);
static_assert(offsetof(SubdivideParams, final_vertex) == 220);
static_assert(offsetof(SubdivideParams, mode) == 224);
static_assert(offsetof(SubdivideParams, capacity) == 232);
static_assert(offsetof(SubdivideParams, line_length) == 240);
static_assert(offsetof(SubdivideParams, min_w) == 252);
static_assert(offsetof(SubdivideParams, half_height) == 260);
static_assert(sizeof(SubdivideParams) == 272);
// The header doubles as the draw and the dispatch indirect command.
static_assert(offsetof(SubdivideHeader, vertex_count) ==
              offsetof(VkDrawIndirectCommand, vertexCount));
static_assert(offsetof(SubdivideHeader, first_instance) ==
              offsetof(VkDrawIndirectCommand, firstInstance));
static_assert(offsetof(SubdivideHeader, dispatch_x) == sizeof(VkDrawIndirectCommand));
static_assert(offsetof(SubdivideHeader, dispatch_z) - offsetof(SubdivideHeader, dispatch_x) ==
              offsetof(VkDispatchIndirectCommand, z));
static_assert(offsetof(SubdivideHeader, total) == 28 && sizeof(SubdivideHeader) == 48);
static_assert(sizeof(SubdividePush) == 32);
static_assert(VKS_SPEED_BOUND_PIECES == kSpeedBoundPieces);
static_assert(VKS_SUBDIVIDE_RECURSIVE == 0 && VKS_SUBDIVIDE_SCREEN_FLATNESS == 3);
}  // namespace subdivide_layout_checks

namespace {

constexpr VkDeviceSize kDefaultChunkBytes = VkDeviceSize{64} << 20;

// The bounded emit passes write four vertices at a time (80 bytes as five uvec4 stores:
// subdivide_emit.comp), the last quad of an output into the buffer's padding. So every buffer
// they write holds a whole number of quads, and a chunk before the last a multiple of 4
// vertices (which also keeps a padded chunk within maxStorageBufferRange).
constexpr std::uint64_t kQuadVertices = 4;

// The count and emit passes bind two buffers more than spline_layout.h's binding counts
// (subdivide_common.glsl): the MaxLength break tables at VKS_*_BINDING_COUNT and the block
// totals of the two-level offsets after them.
constexpr std::uint32_t kCountBindings = VKS_COUNT_BINDING_COUNT;
constexpr std::uint32_t kEmitBindings = VKS_EMIT_BINDING_COUNT;

std::uint64_t padded_vertices(std::uint64_t vertices) {
  return (vertices + kQuadVertices - 1) / kQuadVertices * kQuadVertices;
}

// The header (and the scan's total, which it holds) to the indirect dispatch, later compute
// passes and the host.
void header_barrier(VkCommandBuffer commands) {
  memory_barrier(commands, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                 VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT |
                     VK_PIPELINE_STAGE_HOST_BIT,
                 VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT |
                     VK_ACCESS_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_HOST_READ_BIT);
}

float positive_float(double value, const char* what) {
  const auto f = static_cast<float>(value);
  if (!(f > 0.0f) || !std::isfinite(f)) {
    throw std::invalid_argument(std::string(what) + " " + std::to_string(value) +
                                " is not a positive finite float32, which the GPU computes in");
  }
  return f;
}

float finite_float(double value, const char* what) {
  const auto f = static_cast<float>(value);
  if (!std::isfinite(f)) {
    throw std::invalid_argument(std::string(what) + " is not a finite float32");
  }
  return f;
}

std::uint32_t mode_code(SubdivisionMode mode) {
  switch (mode) {
    case SubdivisionMode::Recursive:
      return VKS_SUBDIVIDE_RECURSIVE;
    case SubdivisionMode::MaxLength:
      return VKS_SUBDIVIDE_MAX_LENGTH;
    case SubdivisionMode::Flatness:
      return VKS_SUBDIVIDE_FLATNESS;
    case SubdivisionMode::ScreenFlatness:
      return VKS_SUBDIVIDE_SCREEN_FLATNESS;
  }
  throw std::invalid_argument("unknown subdivision mode");
}

Buffer host_header(Context& context) {
  // Host-visible: the host zeroes it before the first pass and reads the totals after the
  // fence without a copy; 48 bytes that indirect commands read from host-visible memory cost
  // nothing worth a staging copy.
  Buffer header(context, sizeof(layout::SubdivideHeader),
                VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT,
                MemoryUse::Readback);
  std::memset(header.mapped(), 0, sizeof(layout::SubdivideHeader));
  header.flush_host_writes();
  return header;
}

layout::SubdivideHeader read_header_of(const Buffer& header) {
  header.invalidate_for_host_reads();
  layout::SubdivideHeader out{};
  std::memcpy(&out, header.mapped(), sizeof(out));
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------

struct Subdivider::Plan {
  // The input: a uniform cubic (curve, spec) or pieces.
  const ResidentCurve* curve = nullptr;
  CurveSpec spec;
  const ResidentPieces* pieces = nullptr;
  layout::SubdivideParams params{};
  SubdivisionMode mode = SubdivisionMode::MaxLength;
  bool natural = false;
  bool closed = false;
  std::uint64_t segments = 0;
  std::uint64_t entries = 0;  // segments plus the final vertex of an open curve
  std::uint64_t max_vertices = 0;
  // MaxLength: the count pass stores each segment's break table for the emit pass (false when
  // they do not fit one storage buffer: then the emit computes them).
  bool stored_tables = false;
};

// The count and emit pipelines of one source kind (uniform cubics, or pieces of one degree)
// per bounded mode, each built on first use: the mode is a specialization constant
// (VKS_SPEC_SUBDIVIDE_MODE in subdivide_common.glsl), so the other modes' branches compile
// out, which on lavapipe is the difference between paying for one mode and for all three.
// Slot kModeCount: MaxLength without stored break tables (Plan::stored_tables).
struct Subdivider::PieceStage {
  std::array<std::unique_ptr<ComputePipeline>, kModeCount + 1> count;
  std::array<std::unique_ptr<ComputePipeline>, kModeCount + 1> emit;
};

struct Subdivider::Pipelines {
  NaturalSolver natural;
  ExclusiveScan scan;
  ComputePipeline finish;
  PieceStage cubic;  // subdivide_count.comp, subdivide_emit.comp
  Buffer tables;     // tables_for()
  // Pieces (subdivide_pieces_*.comp) per degree, built on first use.
  std::array<std::unique_ptr<PieceStage>, VKS_MAX_PIECE_DEGREE + 1> pieces;
  // Recursive mode, built on its first use (five more shader compilations).
  struct Recursive {
    ComputePipeline split;
    ComputePipeline expand;
    ComputePipeline leaves;
    ComputePipeline offsets;
    ComputePipeline emit_leaves;
  };
  std::unique_ptr<Recursive> recursive;
};

// Records, submits and waits; with timestamps around each submission when timed.
class Subdivider::Submitter {
 public:
  Submitter(Context& context, bool timed) : context_(&context), commands_(context) {
    if (timed && context.device_info().compute_timestamps) {
      VkQueryPoolCreateInfo create{};
      create.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
      create.queryType = VK_QUERY_TYPE_TIMESTAMP;
      create.queryCount = 2;
      VkQueryPool pool = VK_NULL_HANDLE;
      VKS_CHECK(vkCreateQueryPool(context.device(), &create, nullptr, &pool));
      queries_ = UniqueQueryPool(context.device(), pool);
    }
  }

  void submit(const std::function<void(VkCommandBuffer)>& record) {
    commands_.begin();
    const VkCommandBuffer cb = commands_.get();
    if (queries_) {
      vkCmdResetQueryPool(cb, queries_.get(), 0, 2);
      vkCmdWriteTimestamp(cb, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, queries_.get(), 0);
    }
    record(cb);
    if (queries_) vkCmdWriteTimestamp(cb, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries_.get(), 1);
    commands_.submit();
    commands_.wait();
    ++submissions_;
    if (queries_) {
      std::uint64_t stamps[2] = {0, 0};
      VKS_CHECK(vkGetQueryPoolResults(context_->device(), queries_.get(), 0, 2, sizeof(stamps),
                                      stamps, sizeof(std::uint64_t),
                                      VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
      gpu_ns_ +=
          static_cast<double>(stamps[1] - stamps[0]) * context_->device_info().timestamp_period;
    }
  }

  bool timed() const { return static_cast<bool>(queries_); }
  double gpu_ns() const { return gpu_ns_; }
  std::uint32_t submissions() const { return submissions_; }

 private:
  Context* context_;
  UniqueQueryPool queries_;
  CommandBuffer commands_;  // declared after the pool: destroyed first, waiting for its work
  double gpu_ns_ = 0.0;
  std::uint32_t submissions_ = 0;
};

// Where an emit pass writes: one output buffer and the descriptor sets that bind it (one
// for the bounded emit, one per level for the recursive one), allocated on first use.
struct Subdivider::EmitTarget {
  VkBuffer output = VK_NULL_HANDLE;
  std::vector<VkDescriptorSet> sets;
};

struct Subdivider::BoundedRun {
  const Plan* plan = nullptr;
  Buffer params;  // host-written parameter block
  // The two-level offsets (subdivide_common.glsl): uint[entries], each entry's first vertex
  // within its block of `run` entries (the count pass scans its block), and uint[blocks],
  // each block's total, then (scanned in place) its first vertex.
  Buffer counts;
  Buffer blocks;
  Buffer header;
  // MaxLength: every segment's break table, its speed-bound pieces s_m / K (kSpeedBoundPieces
  // floats), which the count pass computes and the emit pass reads instead of computing them
  // again for each run that reaches the segment: Subdivider::tables_for's buffer.
  VkBuffer tables = VK_NULL_HANDLE;
  DescriptorPool descriptors;
  std::unique_ptr<ExclusiveScan::Recording> scan;
  VkBuffer source = VK_NULL_HANDLE;

  BoundedRun(Context& context, const Plan& p, std::uint32_t run)
      : plan(&p),
        params(context, sizeof(layout::SubdivideParams), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
               MemoryUse::Upload),
        counts(context, std::max<VkDeviceSize>(p.entries * sizeof(std::uint32_t), 16),
               VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::DeviceLocal),
        blocks(context, std::max<VkDeviceSize>(block_count(p, run) * sizeof(std::uint32_t), 16),
               VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::DeviceLocal),
        header(host_header(context)),
        // natural, count, finish, and emit sets for up to three outputs (two stream slots or
        // one resident / timing buffer)
        descriptors(context, 8, 8 * kEmitBindings) {}

  static std::uint64_t block_count(const Plan& p, std::uint32_t run) {
    return (p.entries + run - 1) / run;
  }
};

struct Subdivider::RecursiveRun {
  struct Level {
    std::uint64_t count = 0;        // intervals n_d
    std::uint32_t split_total = 0;  // of them split (the scan's total)
    Buffer intervals;               // uvec2[n_d]; none at level 0 (implicit)
    Buffer flags;                   // uint[n_d]: split flags, scanned in place
    Buffer leaves;                  // uint[n_d + final]: leaves below, then first vertex
    std::unique_ptr<ExclusiveScan::Recording> scan;
  };
  const Plan* plan = nullptr;
  Buffer params;
  Buffer header;
  Buffer limit;  // uint[S]: the depth limit refused a split in this segment
  Buffer dummy;  // bound where a pass reads nothing (level 0's intervals, below the last)
  std::vector<Level> levels;
  std::unique_ptr<ExclusiveScan::Recording> leaves_scan;
  std::vector<std::unique_ptr<DescriptorPool>> descriptors;  // one pool per stage
  VkBuffer source = VK_NULL_HANDLE;
  std::uint64_t final_entry() const { return plan->entries - plan->segments; }

  RecursiveRun(Context& context, const Plan& p)
      : plan(&p),
        params(context, sizeof(layout::SubdivideParams), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
               MemoryUse::Upload),
        header(host_header(context)),
        limit(context, std::max<VkDeviceSize>(p.segments * sizeof(std::uint32_t), 16),
              VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
              MemoryUse::DeviceLocal),
        dummy(context, 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::DeviceLocal) {}

  // A pool per stage of the run, sized for the `sets` that stage allocates.
  DescriptorPool& pool(Context& context, std::size_t sets) {
    const auto n = static_cast<std::uint32_t>(sets);
    descriptors.push_back(
        std::make_unique<DescriptorPool>(context, n, n * VKS_LEAVES_BINDING_COUNT));
    return *descriptors.back();
  }
};

// ---------------------------------------------------------------------------------------

Subdivider::Subdivider(Context& context, const SubdividerOptions& options)
    : context_(&context), run_(options.items_per_invocation) {
  if (run_ == 0 || run_ > 1024) {
    throw std::invalid_argument("SubdividerOptions::items_per_invocation must be in 1..1024");
  }
  VkDeviceSize bytes = options.max_chunk_bytes;
  if (bytes == 0) {
    bytes = kDefaultChunkBytes;
    const VkPhysicalDeviceMemoryProperties& memory = context.memory_properties();
    for (std::uint32_t h = 0; h < memory.memoryHeapCount; ++h) {
      bytes = std::min<VkDeviceSize>(bytes, memory.memoryHeaps[h].size / 8);
    }
  }
  bytes = std::min<VkDeviceSize>(bytes, context.limits().maxStorageBufferRange);
  chunk_vertices_ = bytes / sizeof(GpuVertex);
  if (chunk_vertices_ >= kQuadVertices) chunk_vertices_ -= chunk_vertices_ % kQuadVertices;
  chunk_vertices_ = std::max<std::uint64_t>(chunk_vertices_, 1);

  const MemoryTypeChoice device_local =
      choose_memory_type(context.memory_properties(), ~0u, MemoryUse::DeviceLocal);
  constexpr VkMemoryPropertyFlags kDirect =
      VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
  direct_readback_ = !options.force_staged_readback && (device_local.flags & kDirect) == kDirect;

  // The final barrier of a resident polyline names the vertex stages only where the queue
  // can run them (a compute-only queue family may not use them in a barrier).
  std::uint32_t families = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(context.physical_device(), &families, nullptr);
  std::vector<VkQueueFamilyProperties> properties(families);
  vkGetPhysicalDeviceQueueFamilyProperties(context.physical_device(), &families, properties.data());
  graphics_queue_ = context.queue_family() < families &&
                    (properties[context.queue_family()].queueFlags & VK_QUEUE_GRAPHICS_BIT) != 0;

  const std::uint32_t specialization[] = {run_};
  pipelines_.reset(new Pipelines{
      NaturalSolver(context),
      ExclusiveScan(context),
      ComputePipeline(context, kSubdivideFinishComp, VKS_FINISH_BINDING_COUNT, 0, specialization),
      {},
      Buffer(),
      {},
      nullptr});
}

Subdivider::~Subdivider() = default;

Subdivider::Plan Subdivider::plan(const ResidentCurve& curve, const CurveSpec& spec,
                                  const SubdivisionOptions& options) const {
  if (&curve.context() != context_) {
    throw std::invalid_argument("the resident curve belongs to another gpu::Context");
  }
  const std::size_t n = curve.point_count();
  if (auto error = point_count_error(spec.basis, n, spec.closed)) throw SplineError(*error);
  if (!std::isfinite(spec.tension)) throw SplineError("the tension must be a finite number");
  validate(options);  // the CPU reference's checks, so both sides refuse the same options
  if (options.mode == SubdivisionMode::Recursive && options.max_depth > kMaxDepth) {
    throw std::invalid_argument(
        "the GPU recursion depth limit is at most " + std::to_string(kMaxDepth) +
        " (u = i 2^-depth must be exact in float32), got " + std::to_string(options.max_depth));
  }

  Plan p;
  p.curve = &curve;
  p.spec = spec;
  p.mode = options.mode;
  p.natural = spec.basis == BasisType::Natural;
  p.closed = spec.closed;
  p.segments = segment_count(spec.basis, n, spec.closed);
  p.entries = p.segments + (spec.closed ? 0 : 1);
  p.max_vertices = options.max_vertices;
  if (p.entries * sizeof(std::uint32_t) > context_->limits().maxStorageBufferRange) {
    throw std::length_error("a curve of " + std::to_string(p.segments) +
                            " segments needs more counts than one storage buffer holds");
  }

  write_curve_constants(p.params, curve_constants(spec, n));
  // The count and emit passes take segment k + 1's shared rows from segment k's
  // (subdivide_common.glsl, Rows): the gather offsets must be a permutation of 0..3.
  unsigned rows_seen = 0;
  for (int r = 0; r < 4; ++r) {
    const std::uint32_t offset = p.params.gather_offsets[r];
    if (offset < 4) rows_seen |= 1u << offset;
  }
  if (rows_seen != 0xfu) {
    throw std::logic_error("the gather offsets of " + std::string(basis_name(spec.basis)) +
                           " are not a permutation of 0..3");
  }
  fill_mode(p, options);
  return p;
}

Subdivider::Plan Subdivider::plan(const ResidentPieces& pieces,
                                  const SubdivisionOptions& options) const {
  if (&pieces.context() != context_) {
    throw std::invalid_argument("the resident pieces belong to another gpu::Context");
  }
  validate(options);
  if (options.mode == SubdivisionMode::Recursive) {
    throw std::invalid_argument(
        "the GPU subdivides NURBS and parameterized Catmull-Rom curves by max-length, flatness "
        "or screen flatness; the recursive mode is for the uniform cubics");
  }
  if (pieces.piece_count() == 0) throw SplineError("the curve has no pieces to subdivide");
  Plan p;
  p.pieces = &pieces;
  p.mode = options.mode;
  p.closed = pieces.closed();
  p.segments = pieces.piece_count();
  p.entries = p.segments + (p.closed ? 0 : 1);
  p.max_vertices = options.max_vertices;
  if (p.entries * sizeof(std::uint32_t) > context_->limits().maxStorageBufferRange) {
    throw std::length_error("a curve of " + std::to_string(p.segments) +
                            " pieces needs more counts than one storage buffer holds");
  }
  p.params.gather_stride = static_cast<std::uint32_t>(pieces.degree() + 1);
  p.params.rational = pieces.rational() ? 1u : 0u;
  p.params.source_count = static_cast<std::uint32_t>(p.segments * (pieces.degree() + 1));
  fill_mode(p, options);
  return p;
}

void Subdivider::fill_mode(Plan& p, const SubdivisionOptions& options) const {
  p.stored_tables =
      options.mode == SubdivisionMode::MaxLength &&
      p.segments * kSpeedBoundPieces * sizeof(float) <= context_->limits().maxStorageBufferRange;
  layout::SubdivideParams& q = p.params;
  q.segment_count = static_cast<std::uint32_t>(p.segments);
  q.final_vertex = p.closed ? 0u : 1u;
  q.mode = mode_code(options.mode);
  q.max_depth = options.max_depth;
  q.capacity = VKS_SCAN_SATURATED;
  switch (options.mode) {
    case SubdivisionMode::Recursive:
    case SubdivisionMode::MaxLength:
      q.line_length = positive_float(options.length, "the maximum line length");
      break;
    case SubdivisionMode::Flatness:
      q.tolerance = positive_float(options.tolerance, "the tolerance");
      break;
    case SubdivisionMode::ScreenFlatness: {
      const ScreenSpace& s = options.screen;
      q.tolerance = positive_float(options.tolerance, "the screen tolerance");
      q.fallback_tolerance = positive_float(s.fallback_tolerance, "the fallback tolerance");
      q.min_w = finite_float(s.min_w, "min_w");
      q.half_width = positive_float(0.5 * s.viewport_width, "half the viewport width");
      q.half_height = positive_float(0.5 * s.viewport_height, "half the viewport height");
      for (int col = 0; col < 4; ++col) {
        for (int row = 0; row < 4; ++row) {
          q.view_projection[col][row] =
              finite_float(s.view_projection[col][row], "the view-projection matrix");
        }
      }
      break;
    }
  }
}

VkBuffer Subdivider::prepare_source(VkCommandBuffer commands, const Plan& plan,
                                    DescriptorPool& descriptors) {
  if (plan.pieces != nullptr) return plan.pieces->pieces_buffer();
  if (!plan.natural) return plan.curve->points_buffer();
  return pipelines_->natural.prepare(commands, *plan.curve, plan.spec.closed, descriptors);
}

void Subdivider::forget_source(const Plan& plan) const {
  // The tangents may not have been computed; recompute next time.
  if (plan.natural) plan.curve->natural_cache().closed.reset();
}

const ComputePipeline& Subdivider::count_pipeline(const Plan& plan) {
  return bounded_pipeline(plan, false);
}

const ComputePipeline& Subdivider::emit_pipeline(const Plan& plan) {
  return bounded_pipeline(plan, true);
}

// The count (emit = false) or emit pipeline for the plan's source and mode, built on first
// use with the specialization {items per invocation, degree, mode, stored tables}: constant
// ids 0 (VKS_SPEC_ITEMS_PER_INVOCATION), 1 (VKS_SPEC_DEGREE; the uniform cubics' shaders
// declare no degree, so the entry is ignored there), 2 (VKS_SPEC_SUBDIVIDE_MODE) and 3
// (VKS_SPEC_STORED_TABLES, subdivide_common.glsl).
const ComputePipeline& Subdivider::bounded_pipeline(const Plan& plan, bool emit) {
  const std::uint32_t mode = plan.params.mode;
  if (mode == VKS_SUBDIVIDE_RECURSIVE || mode >= kModeCount) {
    throw std::logic_error("the bounded passes have no pipeline for mode " + std::to_string(mode));
  }
  const bool pieces = plan.pieces != nullptr;
  const int degree = pieces ? plan.pieces->degree() : 0;
  PieceStage& stage = pieces ? piece_stage(degree) : pipelines_->cubic;
  const bool computed_tables = mode == VKS_SUBDIVIDE_MAX_LENGTH && !plan.stored_tables;
  std::unique_ptr<ComputePipeline>& slot =
      (emit ? stage.emit : stage.count)[computed_tables ? kModeCount : mode];
  if (!slot) {
    const std::uint32_t specialization[] = {run_, static_cast<std::uint32_t>(degree), mode,
                                            computed_tables ? 0u : 1u};
    std::span<const std::uint32_t> spirv;
    if (pieces) {
      spirv = emit ? std::span<const std::uint32_t>(kSubdividePiecesEmitComp)
                   : std::span<const std::uint32_t>(kSubdividePiecesCountComp);
    } else {
      spirv = emit ? std::span<const std::uint32_t>(kSubdivideEmitComp)
                   : std::span<const std::uint32_t>(kSubdivideCountComp);
    }
    slot =
        std::make_unique<ComputePipeline>(*context_, spirv, emit ? kEmitBindings : kCountBindings,
                                          sizeof(layout::SubdividePush), specialization);
  }
  return *slot;
}

Subdivider::PieceStage& Subdivider::piece_stage(int degree) {
  if (degree < 1 || degree > VKS_MAX_PIECE_DEGREE) {
    throw SplineError("pieces of degree " + std::to_string(degree) + " are not supported (1.." +
                      std::to_string(VKS_MAX_PIECE_DEGREE) + ")");
  }
  std::unique_ptr<PieceStage>& slot = pipelines_->pieces[static_cast<std::size_t>(degree)];
  if (!slot) slot = std::make_unique<PieceStage>();
  return *slot;
}

void Subdivider::dispatch_items(VkCommandBuffer commands, const ComputePipeline& pipeline,
                                VkDescriptorSet set, layout::SubdividePush push,
                                std::uint64_t items) const {
  const std::uint64_t per_group = std::uint64_t{VKS_WORKGROUP_SIZE} * run_;
  const std::uint64_t groups = (items + per_group - 1) / per_group;
  const std::uint64_t max_groups = context_->limits().maxComputeWorkGroupCount[0];
  for (std::uint64_t first = 0; first < groups; first += max_groups) {
    push.first = static_cast<std::uint32_t>(first * per_group);
    pipeline.bind(commands, set, &push);
    vkCmdDispatch(commands, static_cast<std::uint32_t>(std::min(groups - first, max_groups)), 1, 1);
  }
}

// --- Bounded modes -----------------------------------------------------------------------

std::unique_ptr<Subdivider::BoundedRun> Subdivider::start_bounded(const Plan& plan,
                                                                  std::uint64_t capacity) {
  auto run = std::make_unique<BoundedRun>(*context_, plan, run_);
  run->tables = tables_for(plan);
  layout::SubdivideParams params = plan.params;
  params.capacity = static_cast<std::uint32_t>(capacity);
  std::memcpy(run->params.mapped(), &params, sizeof(params));
  run->params.flush_host_writes();
  return run;
}

// The MaxLength break tables' buffer, kept from call to call and grown as needed (16 unused
// bytes when the plan stores none): a fresh one per call paid its first-touch page faults inside
// the count pass on lavapipe, 1,500 of them and 8 ms at 1e5 segments, more than the
// subdivision itself when every segment is one line. Calls do not overlap (one at a time per
// Subdivider), and each waits for its GPU work, so one buffer serves them all.
VkBuffer Subdivider::tables_for(const Plan& plan) {
  const VkDeviceSize bytes =
      plan.stored_tables ? plan.segments * kSpeedBoundPieces * sizeof(float) : 16;
  Buffer& tables = pipelines_->tables;
  if (tables.get() == VK_NULL_HANDLE || tables.size() < bytes) {
    tables = Buffer();  // free the old one first
    tables = Buffer(*context_, std::max<VkDeviceSize>(bytes, 16),
                    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::DeviceLocal);
  }
  return tables.get();
}

// count -> scan -> finish. Ends with the header visible to the indirect dispatch, compute
// and the host.
void Subdivider::record_bounded_counts(VkCommandBuffer commands, BoundedRun& run) {
  const Pipelines& p = *pipelines_;
  const ComputePipeline& count = count_pipeline(*run.plan);
  const VkDescriptorSet count_set =
      run.descriptors.allocate(count, {run.params.get(), run.source, run.counts.get(),
                                       run.header.get(), run.tables, run.blocks.get()});
  layout::SubdividePush push{};
  push.count = static_cast<std::uint32_t>(run.plan->entries);
  dispatch_items(commands, count, count_set, push, run.plan->entries);
  compute_barrier(commands);
  // The count pass scanned each block of run_ entries; the blocks' totals remain.
  run.scan = p.scan.record(commands, run.blocks.get(), BoundedRun::block_count(*run.plan, run_));
  const VkDescriptorSet finish_set = run.descriptors.allocate(
      p.finish, {run.params.get(), run.scan->total_buffer(), run.header.get()});
  p.finish.bind(commands, finish_set, nullptr);
  vkCmdDispatch(commands, 1, 1, 1);
  header_barrier(commands);
}

// --- Recursive mode ----------------------------------------------------------------------

std::unique_ptr<Subdivider::RecursiveRun> Subdivider::run_recursive(const Plan& plan,
                                                                    std::uint64_t capacity,
                                                                    Submitter& submitter) {
  if (!pipelines_->recursive) {
    const std::uint32_t specialization[] = {run_};
    const auto push = static_cast<std::uint32_t>(sizeof(layout::SubdividePush));
    pipelines_->recursive.reset(
        new Pipelines::Recursive{ComputePipeline(*context_, kSubdivideSplitComp,
                                                 VKS_SPLIT_BINDING_COUNT, push, specialization),
                                 ComputePipeline(*context_, kSubdivideExpandComp,
                                                 VKS_TREE_BINDING_COUNT, push, specialization),
                                 ComputePipeline(*context_, kSubdivideLeavesComp,
                                                 VKS_TREE_BINDING_COUNT, push, specialization),
                                 ComputePipeline(*context_, kSubdivideOffsetsComp,
                                                 VKS_TREE_BINDING_COUNT, push, specialization),
                                 ComputePipeline(*context_, kSubdivideEmitLeavesComp,
                                                 VKS_LEAVES_BINDING_COUNT, push, specialization)});
  }
  const Pipelines::Recursive& rp = *pipelines_->recursive;
  const ExclusiveScan& scan = pipelines_->scan;
  auto run = std::make_unique<RecursiveRun>(*context_, plan);
  {
    layout::SubdivideParams params = plan.params;
    params.capacity = static_cast<std::uint32_t>(capacity);
    std::memcpy(run->params.mapped(), &params, sizeof(params));
    run->params.flush_host_writes();
  }
  const VkDeviceSize range = context_->limits().maxStorageBufferRange;
  auto uint_buffer = [&](std::uint64_t count) {
    return Buffer(*context_, std::max<VkDeviceSize>(count * sizeof(std::uint32_t), 16),
                  VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::DeviceLocal);
  };
  auto intervals_of = [&](std::size_t d) {
    return d == 0 ? run->dummy.get() : run->levels[d].intervals.get();
  };
  auto push_for = [&](std::size_t d) {
    layout::SubdividePush push{};
    push.count = static_cast<std::uint32_t>(run->levels[d].count);
    push.level = static_cast<std::uint32_t>(d);
    push.split_total = run->levels[d].split_total;
    push.final_entry = d == 0 ? static_cast<std::uint32_t>(run->final_entry()) : 0u;
    return push;
  };
  // Tests every interval of level d and scans the flags (their total: the splits).
  auto record_split = [&](VkCommandBuffer cb, std::size_t d, DescriptorPool& pool) {
    RecursiveRun::Level& level = run->levels[d];
    const VkDescriptorSet set =
        pool.allocate(rp.split, {run->params.get(), run->source, intervals_of(d), level.flags.get(),
                                 run->limit.get(), run->header.get()});
    dispatch_items(cb, rp.split, set, push_for(d), level.count);
    compute_barrier(cb);
    level.scan = scan.record(cb, level.flags.get(), level.count);
  };

  // Level 0: one interval per segment.
  {
    RecursiveRun::Level level0;
    level0.count = plan.segments;
    level0.flags = uint_buffer(plan.segments);
    level0.leaves = uint_buffer(plan.entries);
    run->levels.push_back(std::move(level0));
  }
  DescriptorPool& first_pool = run->pool(*context_, 2);  // natural, split
  submitter.submit([&](VkCommandBuffer cb) {
    run->source = prepare_source(cb, plan, first_pool);
    vkCmdFillBuffer(cb, run->limit.get(), 0, VK_WHOLE_SIZE, 0);
    memory_barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                   VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                   VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
    record_split(cb, 0, first_pool);
  });
  run->levels[0].split_total = run->levels[0].scan->read_total();

  // Each further level: expand the previous level's splits, test them, scan. One submission
  // per level: the host needs the count of the next level to allocate it.
  std::uint64_t finished = 0;  // leaves of the levels before the newest
  for (std::size_t d = 1;; ++d) {
    const RecursiveRun::Level& previous = run->levels[d - 1];
    finished += previous.count - previous.split_total;
    if (previous.split_total == 0) break;
    const std::uint64_t count = 2 * std::uint64_t{previous.split_total};
    // Every interval still pending yields at least one vertex: refuse before allocating.
    if (finished + count + run->final_entry() > plan.max_vertices) {
      throw std::length_error("the recursion would emit more than " +
                              std::to_string(plan.max_vertices) +
                              " vertices; use a larger length or a smaller depth limit");
    }
    if (count * sizeof(glm::uvec2) > range) {
      throw std::length_error("level " + std::to_string(d) + " of the recursion holds " +
                              std::to_string(count) +
                              " intervals, more than one storage buffer on this device");
    }
    RecursiveRun::Level level;
    level.count = count;
    level.intervals = Buffer(*context_, count * sizeof(glm::uvec2),
                             VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::DeviceLocal);
    level.flags = uint_buffer(count);
    level.leaves = uint_buffer(count);
    run->levels.push_back(std::move(level));
    DescriptorPool& pool = run->pool(*context_, 2);  // expand, split
    submitter.submit([&](VkCommandBuffer cb) {
      const VkDescriptorSet set = pool.allocate(
          rp.expand, {intervals_of(d - 1), run->levels[d - 1].flags.get(), intervals_of(d)});
      dispatch_items(cb, rp.expand, set, push_for(d - 1), run->levels[d - 1].count);
      compute_barrier(cb);
      record_split(cb, d, pool);
    });
    run->levels[d].split_total = run->levels[d].scan->read_total();
  }

  // The tree: leaves bottom-up, each segment's first vertex by a scan of level 0, each
  // interval's first vertex top-down, then the header.
  DescriptorPool& tree_pool = run->pool(*context_, 2 * run->levels.size() + 1);
  const std::size_t depth = run->levels.size();
  submitter.submit([&](VkCommandBuffer cb) {
    for (std::size_t d = depth; d-- > 0;) {
      const RecursiveRun::Level& level = run->levels[d];
      const VkBuffer below = d + 1 < depth ? run->levels[d + 1].leaves.get() : run->dummy.get();
      const VkDescriptorSet set =
          tree_pool.allocate(rp.leaves, {level.flags.get(), level.leaves.get(), below});
      dispatch_items(cb, rp.leaves, set, push_for(d),
                     level.count + (d == 0 ? run->final_entry() : 0));
      compute_barrier(cb);
    }
    run->leaves_scan = scan.record(cb, run->levels[0].leaves.get(), plan.entries);
    for (std::size_t d = 0; d + 1 < depth; ++d) {
      const RecursiveRun::Level& level = run->levels[d];
      const VkDescriptorSet set = tree_pool.allocate(
          rp.offsets, {level.flags.get(), level.leaves.get(), run->levels[d + 1].leaves.get()});
      dispatch_items(cb, rp.offsets, set, push_for(d), level.count);
      compute_barrier(cb);
    }
    const VkDescriptorSet finish_set = tree_pool.allocate(
        pipelines_->finish,
        {run->params.get(), run->leaves_scan->total_buffer(), run->header.get()});
    pipelines_->finish.bind(cb, finish_set, nullptr);
    vkCmdDispatch(cb, 1, 1, 1);
    header_barrier(cb);
  });
  return run;
}

// --- Emission ------------------------------------------------------------------------------

// Writes vertices [chunk_first, chunk_first + chunk_count) into target.output from index 0.
// Exactly one of bounded / recursive is set.
void Subdivider::record_emit(VkCommandBuffer commands, BoundedRun* bounded, RecursiveRun* recursive,
                             std::uint64_t chunk_first, std::uint64_t chunk_count,
                             EmitTarget& target) {
  layout::SubdividePush push{};
  push.chunk_first = static_cast<std::uint32_t>(chunk_first);
  push.chunk_count = static_cast<std::uint32_t>(chunk_count);
  if (bounded != nullptr) {
    const ComputePipeline& emit = emit_pipeline(*bounded->plan);
    if (target.sets.empty()) {
      target.sets.push_back(bounded->descriptors.allocate(
          emit, {bounded->params.get(), bounded->source, bounded->counts.get(),
                 bounded->header.get(), target.output, bounded->tables, bounded->blocks.get()}));
    }
    push.count = push.chunk_count;
    dispatch_items(commands, emit, target.sets[0], push, chunk_count);
    return;
  }
  const Pipelines::Recursive& rp = *pipelines_->recursive;
  RecursiveRun& run = *recursive;
  if (target.sets.empty()) {
    DescriptorPool& pool = run.pool(*context_, run.levels.size());
    for (std::size_t d = 0; d < run.levels.size(); ++d) {
      const RecursiveRun::Level& level = run.levels[d];
      target.sets.push_back(pool.allocate(
          rp.emit_leaves,
          {run.params.get(), run.source, d == 0 ? run.dummy.get() : level.intervals.get(),
           level.flags.get(), level.leaves.get(), run.header.get(), target.output}));
    }
  }
  for (std::size_t d = 0; d < run.levels.size(); ++d) {
    const RecursiveRun::Level& level = run.levels[d];
    push.count = static_cast<std::uint32_t>(level.count);
    push.level = static_cast<std::uint32_t>(d);
    push.split_total = level.split_total;
    push.final_entry = d == 0 ? static_cast<std::uint32_t>(run.final_entry()) : 0u;
    // No barrier between levels: every leaf owns its own vertex, so the levels' writes never
    // touch the same bytes (no hazard in the memory model); the caller's barrier after the
    // last level covers them all.
    dispatch_items(commands, rp.emit_leaves, target.sets[d], push, level.count + push.final_entry);
  }
}

GpuSubdivisionSummary Subdivider::check_total(const Plan& plan,
                                              const layout::SubdivideHeader& header,
                                              std::uint32_t levels) const {
  if (header.total == VKS_SCAN_SATURATED || header.total > plan.max_vertices) {
    const std::uint64_t limit = std::min<std::uint64_t>(plan.max_vertices, VKS_SCAN_SATURATED - 1);
    throw std::length_error("the subdivision would emit more than " + std::to_string(limit) +
                            " vertices; use a larger length or tolerance");
  }
  GpuSubdivisionSummary out;
  out.vertex_count = header.total;
  out.segments = plan.segments;
  out.segments_at_depth_limit = header.segments_at_depth_limit;
  out.segments_behind_camera = header.segments_behind_camera;
  out.levels = levels;
  return out;
}

// --- Public entry points -------------------------------------------------------------------

GpuSubdivisionSummary Subdivider::subdivide(const ResidentCurve& curve, const CurveSpec& spec,
                                            const SubdivisionOptions& options,
                                            const VertexCallback& consume) {
  return stream(plan(curve, spec, options), consume);
}

GpuSubdivisionSummary Subdivider::subdivide(const ResidentPieces& pieces,
                                            const SubdivisionOptions& options,
                                            const VertexCallback& consume) {
  return stream(plan(pieces, options), consume);
}

GpuSubdivisionSummary Subdivider::stream(const Plan& p, const VertexCallback& consume) {
  try {
    Submitter submitter(*context_, false);
    std::unique_ptr<BoundedRun> bounded;
    std::unique_ptr<RecursiveRun> recursive;
    GpuSubdivisionSummary summary;
    if (p.mode == SubdivisionMode::Recursive) {
      recursive = run_recursive(p, VKS_SCAN_SATURATED, submitter);
      summary = check_total(p, read_header_of(recursive->header),
                            static_cast<std::uint32_t>(recursive->levels.size()));
    } else {
      bounded = start_bounded(p, VKS_SCAN_SATURATED);
      submitter.submit([&](VkCommandBuffer cb) {
        bounded->source = prepare_source(cb, p, bounded->descriptors);
        record_bounded_counts(cb, *bounded);
      });
      summary = check_total(p, read_header_of(bounded->header), 0);
    }

    // The vertices, chunk by chunk: one slot computes while the callback reads the other.
    const std::uint64_t total = summary.vertex_count;
    const std::uint64_t chunks = (total + chunk_vertices_ - 1) / chunk_vertices_;
    const VkDeviceSize capacity =
        padded_vertices(std::min(total, chunk_vertices_)) * sizeof(GpuVertex);
    struct Slot {
      Buffer output;
      Buffer readback;
      CommandBuffer commands;  // declared last: destroyed first, waiting for its work
      EmitTarget target;
      std::uint64_t first = 0;
      std::uint64_t count = 0;
      Slot(Context& context, VkDeviceSize bytes, bool direct)
          : output(context, bytes,
                   VK_BUFFER_USAGE_STORAGE_BUFFER_BIT |
                       (direct ? 0 : VK_BUFFER_USAGE_TRANSFER_SRC_BIT),
                   direct ? MemoryUse::Readback : MemoryUse::DeviceLocal),
            readback(direct ? Buffer()
                            : Buffer(context, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                     MemoryUse::Readback)),
            commands(context) {
        target.output = output.get();
      }
    };
    std::vector<std::unique_ptr<Slot>> slots;
    for (std::uint64_t s = 0; s < std::min<std::uint64_t>(chunks, 2); ++s) {
      slots.push_back(std::make_unique<Slot>(*context_, capacity, direct_readback_));
    }
    auto deliver = [&](Slot& slot) {
      slot.commands.wait();
      const Buffer& host = direct_readback_ ? slot.output : slot.readback;
      host.invalidate_for_host_reads();
      const auto* vertices = reinterpret_cast<const GpuVertex*>(host.mapped());
      consume(std::span<const GpuVertex>(vertices, slot.count), slot.first);
    };
    for (std::uint64_t c = 0; c < chunks; ++c) {
      Slot& slot = *slots[c % 2];  // its previous chunk (c - 2) was delivered last round
      slot.first = c * chunk_vertices_;
      slot.count = std::min(chunk_vertices_, total - slot.first);
      slot.commands.begin();
      const VkCommandBuffer cb = slot.commands.get();
      // Write-after-read: this slot's previous copy (or host read, which the fence ordered)
      // must be done before the shader writes again.
      vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                           0, 0, nullptr, 0, nullptr, 0, nullptr);
      record_emit(cb, bounded.get(), recursive.get(), slot.first, slot.count, slot.target);
      if (direct_readback_) {
        memory_barrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                       VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
      } else {
        memory_barrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                       VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
        const VkBufferCopy copy{0, 0, slot.count * sizeof(GpuVertex)};
        vkCmdCopyBuffer(cb, slot.output.get(), slot.readback.get(), 1, &copy);
        memory_barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                       VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
      }
      slot.commands.submit();
      if (c > 0) deliver(*slots[(c - 1) % 2]);
    }
    if (chunks > 0) deliver(*slots[(chunks - 1) % 2]);
    return summary;
  } catch (...) {
    forget_source(p);
    throw;
  }
}

std::vector<GpuVertex> Subdivider::subdivide_all(const ResidentCurve& curve, const CurveSpec& spec,
                                                 const SubdivisionOptions& options,
                                                 GpuSubdivisionSummary* summary) {
  return collect(plan(curve, spec, options), summary);
}

std::vector<GpuVertex> Subdivider::subdivide_all(const ResidentPieces& pieces,
                                                 const SubdivisionOptions& options,
                                                 GpuSubdivisionSummary* summary) {
  return collect(plan(pieces, options), summary);
}

std::vector<GpuVertex> Subdivider::collect(const Plan& p, GpuSubdivisionSummary* summary) {
  std::vector<GpuVertex> out;
  const GpuSubdivisionSummary s =
      stream(p, [&](std::span<const GpuVertex> vertices, std::uint64_t first) {
        if (first != out.size()) throw std::logic_error("chunks arrived out of order");
        out.insert(out.end(), vertices.begin(), vertices.end());
      });
  if (summary != nullptr) *summary = s;
  return out;
}

ResidentPolyline Subdivider::subdivide_resident(const ResidentCurve& curve, const CurveSpec& spec,
                                                const SubdivisionOptions& options,
                                                std::uint64_t capacity,
                                                GpuSubdivisionSummary* summary) {
  return resident(plan(curve, spec, options), capacity, summary);
}

ResidentPolyline Subdivider::subdivide_resident(const ResidentPieces& pieces,
                                                const SubdivisionOptions& options,
                                                std::uint64_t capacity,
                                                GpuSubdivisionSummary* summary) {
  return resident(plan(pieces, options), capacity, summary);
}

ResidentPolyline Subdivider::resident(const Plan& p, std::uint64_t capacity,
                                      GpuSubdivisionSummary* summary) {
  if (capacity == 0) throw std::invalid_argument("a resident polyline needs a capacity above 0");
  // Whole quads (padded_vertices) within one storage buffer.
  const std::uint64_t max_capacity = std::min<std::uint64_t>(
      context_->limits().maxStorageBufferRange / sizeof(GpuVertex) / kQuadVertices * kQuadVertices,
      VKS_SCAN_SATURATED - 1);
  if (capacity > max_capacity) {
    throw std::length_error("a resident polyline of " + std::to_string(capacity) +
                            " vertices exceeds one storage buffer (at most " +
                            std::to_string(max_capacity) + " on this device)");
  }
  ResidentPolyline out;
  out.context_ = context_;
  out.capacity_ = capacity;
  out.vertices_ = Buffer(*context_, padded_vertices(capacity) * sizeof(GpuVertex),
                         VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT |
                             VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                         MemoryUse::DeviceLocal);
  // Everything a draw of the result can touch, made visible to it.
  auto final_barrier = [&](VkCommandBuffer cb) {
    VkPipelineStageFlags stages =
        VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
    VkAccessFlags access = VK_ACCESS_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_SHADER_READ_BIT;
    if (graphics_queue_) {
      stages |= VK_PIPELINE_STAGE_VERTEX_INPUT_BIT | VK_PIPELINE_STAGE_VERTEX_SHADER_BIT;
      access |= VK_ACCESS_VERTEX_ATTRIBUTE_READ_BIT;
    }
    memory_barrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT, stages,
                   access);
  };
  EmitTarget target;
  target.output = out.vertices_.get();
  try {
    Submitter submitter(*context_, false);
    if (p.mode == SubdivisionMode::Recursive) {
      std::unique_ptr<RecursiveRun> run = run_recursive(p, capacity, submitter);
      const layout::SubdivideHeader header = read_header_of(run->header);
      if (summary != nullptr) {
        *summary = check_total(p, header, static_cast<std::uint32_t>(run->levels.size()));
      }
      submitter.submit([&](VkCommandBuffer cb) {
        record_emit(cb, nullptr, run.get(), 0, capacity, target);
        final_barrier(cb);
      });
      out.header_ = std::move(run->header);
    } else {
      // One submission, no host decision between the passes: count, scan, header, then the
      // emit pass dispatched indirectly over the vertex count the GPU found.
      std::unique_ptr<BoundedRun> run = start_bounded(p, capacity);
      submitter.submit([&](VkCommandBuffer cb) {
        run->source = prepare_source(cb, p, run->descriptors);
        record_bounded_counts(cb, *run);
        const ComputePipeline& emit = emit_pipeline(p);
        if (target.sets.empty()) {
          target.sets.push_back(run->descriptors.allocate(
              emit, {run->params.get(), run->source, run->counts.get(), run->header.get(),
                     target.output, run->tables, run->blocks.get()}));
        }
        layout::SubdividePush push{};
        push.chunk_count = static_cast<std::uint32_t>(capacity);
        emit.bind(cb, target.sets[0], &push);
        vkCmdDispatchIndirect(cb, run->header.get(), offsetof(layout::SubdivideHeader, dispatch_x));
        final_barrier(cb);
      });
      if (summary != nullptr) {
        layout::SubdivideHeader header = read_header_of(run->header);
        // Reported, not thrown: the draw is already truncated to the capacity.
        GpuSubdivisionSummary s;
        s.vertex_count = header.total;
        s.segments = p.segments;
        s.segments_behind_camera = header.segments_behind_camera;
        *summary = s;
      }
      out.header_ = std::move(run->header);
    }
  } catch (...) {
    forget_source(p);
    throw;
  }
  return out;
}

SubdivisionTiming Subdivider::time_dispatch(const ResidentCurve& curve, const CurveSpec& spec,
                                            const SubdivisionOptions& options, int repetitions) {
  return time_plan(plan(curve, spec, options), repetitions);
}

SubdivisionTiming Subdivider::time_dispatch(const ResidentPieces& pieces,
                                            const SubdivisionOptions& options, int repetitions) {
  return time_plan(plan(pieces, options), repetitions);
}

SubdivisionTiming Subdivider::time_plan(const Plan& p, int repetitions) {
  if (p.natural) {
    DescriptorPool descriptors(*context_, 1, VKS_NATURAL_BINDING_COUNT);
    try {
      context_->submit_and_wait([&](VkCommandBuffer cb) { prepare_source(cb, p, descriptors); });
    } catch (...) {
      forget_source(p);
      throw;
    }
  }
  SubdivisionTiming best;
  // One output buffer for every repetition, as the evaluator's timing does: a fresh one would
  // make each run pay the first-touch page faults of its memory (lavapipe, UMA).
  std::optional<Buffer> output;
  for (int rep = 0; rep < std::max(repetitions, 1); ++rep) {
    Submitter submitter(*context_, true);
    const auto start = std::chrono::steady_clock::now();
    std::unique_ptr<BoundedRun> bounded;
    std::unique_ptr<RecursiveRun> recursive;
    GpuSubdivisionSummary summary;
    if (p.mode == SubdivisionMode::Recursive) {
      recursive = run_recursive(p, VKS_SCAN_SATURATED, submitter);
      summary = check_total(p, read_header_of(recursive->header), 0);
    } else {
      bounded = start_bounded(p, VKS_SCAN_SATURATED);
      submitter.submit([&](VkCommandBuffer cb) {
        bounded->source = prepare_source(cb, p, bounded->descriptors);
        record_bounded_counts(cb, *bounded);
      });
      summary = check_total(p, read_header_of(bounded->header), 0);
    }
    const std::uint64_t total = summary.vertex_count;
    const VkDeviceSize bytes = std::max<VkDeviceSize>(
        padded_vertices(std::min(total, chunk_vertices_)) * sizeof(GpuVertex), 16);
    if (!output || output->size() < bytes) {
      output.emplace(*context_, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::DeviceLocal);
    }
    EmitTarget target;
    target.output = output->get();
    submitter.submit([&](VkCommandBuffer cb) {
      for (std::uint64_t first = 0; first < total; first += chunk_vertices_) {
        compute_barrier(cb);  // every chunk rewrites the one buffer: order the writes
        record_emit(cb, bounded.get(), recursive.get(), first,
                    std::min(chunk_vertices_, total - first), target);
      }
    });
    const double wall =
        std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count();
    const bool better =
        rep == 0 || (submitter.timed() ? submitter.gpu_ns() < best.gpu_ns : wall < best.wall_ns);
    if (better) {
      best.gpu_ns = submitter.gpu_ns();
      best.wall_ns = wall;
      best.vertices = total;
      best.submissions = submitter.submissions();
      best.has_timestamps = submitter.timed();
    }
  }
  return best;
}

// --- ResidentPolyline ----------------------------------------------------------------------

layout::SubdivideHeader ResidentPolyline::read_header() const {
  return read_header_of(header_);
}

std::vector<GpuVertex> ResidentPolyline::read_vertices(std::uint64_t count) const {
  count = std::min(count, capacity_);
  std::vector<GpuVertex> out(count);
  if (count == 0) return out;
  const VkDeviceSize bytes = count * sizeof(GpuVertex);
  const Buffer readback(*context_, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUse::Readback);
  context_->submit_and_wait([&](VkCommandBuffer cb) {
    memory_barrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                   VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
    const VkBufferCopy copy{0, 0, bytes};
    vkCmdCopyBuffer(cb, vertices_.get(), readback.get(), 1, &copy);
    memory_barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                   VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
  });
  readback.invalidate_for_host_reads();
  std::memcpy(out.data(), readback.mapped(), bytes);
  return out;
}

}  // namespace vks::gpu
