// Adaptive subdivision of a resident curve on the GPU: the modes of core/subdivision.hpp
// (Recursive, MaxLength, Flatness, ScreenFlatness) as compute passes, producing the CPU
// reference's vertex list in the CPU reference's order. docs/SUBDIVISION.md describes the
// passes, the bounds and the float32 ambiguity policy the tests apply.
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "core/spline.hpp"
#include "core/subdivision.hpp"
#include "gpu/buffer.hpp"
#include "spline_layout.h"

namespace vks::gpu {

class ComputePipeline;
class Context;
class DescriptorPool;
class ResidentCurve;
class ResidentPieces;

// One output vertex: segment, u (float32) and p(u) (float32), 20 bytes.
using GpuVertex = layout::GpuVertex;

// What a GPU subdivision reports besides its vertices.
struct GpuSubdivisionSummary {
  std::uint64_t vertex_count = 0;  // every vertex, the final u = 1 included
  std::size_t segments = 0;
  std::size_t segments_at_depth_limit = 0;  // Recursive (as Subdivision's)
  std::size_t segments_behind_camera = 0;   // ScreenFlatness (as Subdivision's)
  std::uint32_t levels = 0;                 // Recursive: breadth-first levels tested
};

// Receives vertices [first, first + vertices.size()) in order, chunk by chunk. The span
// points into mapped device memory and is valid only during the call.
using VertexCallback =
    std::function<void(std::span<const GpuVertex> vertices, std::uint64_t first)>;

struct SubdividerOptions {
  // Items (segments, intervals, vertices) each invocation handles in a row. 32 rather than
  // the shaders' VKS_ITEMS_PER_INVOCATION (16): the bounded emit pass prepares the entries a
  // run crosses once per run, and on lavapipe 32 beat 16 by 8-25 % and, for MaxLength, 64 and
  // 128 by 10-15 % (docs/SUBDIVISION.md). A multiple of 4 lets the emit write whole quads of
  // vertices; any other run length takes them one at a time.
  std::uint32_t items_per_invocation = kDefaultItemsPerInvocation;
  static constexpr std::uint32_t kDefaultItemsPerInvocation = 32;
  // The largest output chunk in bytes; 0 picks min(maxStorageBufferRange, 64 MiB, 1/8 of
  // the smallest heap), as the evaluator does. Tests force it small to exercise chunking.
  VkDeviceSize max_chunk_bytes = 0;
  // Copy chunks to a host-cached buffer even where device-local memory is host-visible.
  bool force_staged_readback = false;
};

// A polyline kept on the GPU for drawing without a readback: the vertices and the header
// the GPU wrote (layout::SubdivideHeader) whose first 16 bytes are a VkDrawIndirectCommand
// with vertexCount = min(total, capacity). The work that wrote them has completed and a
// barrier made them visible to indirect reads, vertex input and shader reads of later
// commands on the context's queue: vkCmdDrawIndirect(cb, indirect_buffer(), 0, 1, 0) with a
// line strip and vertex_buffer() bound (stride sizeof(GpuVertex), position at offset
// offsetof(GpuVertex, position), R32G32B32_SFLOAT) draws it.
class ResidentPolyline {
 public:
  VkBuffer vertex_buffer() const { return vertices_.get(); }
  VkBuffer indirect_buffer() const { return header_.get(); }
  std::uint64_t capacity() const { return capacity_; }
  // Reads the header back (host-visible memory; no GPU work). For tests and tools: drawing
  // never needs it. header.total > capacity means the output was cut short.
  layout::SubdivideHeader read_header() const;
  // Copies the first `count` vertices back (a transfer and a wait): for tests.
  std::vector<GpuVertex> read_vertices(std::uint64_t count) const;

 private:
  friend class Subdivider;
  Context* context_ = nullptr;
  Buffer vertices_;
  Buffer header_;
  std::uint64_t capacity_ = 0;
};

struct SubdivisionTiming {
  double gpu_ns = 0.0;   // sum over the submissions of the timestamps around their work
  double wall_ns = 0.0;  // host time of the whole subdivision, readbacks of counts included
  std::uint64_t vertices = 0;
  std::uint32_t submissions = 0;
  bool has_timestamps = false;
  double vertices_per_second() const {
    const double ns = has_timestamps ? gpu_ns : wall_ns;
    return ns > 0.0 ? static_cast<double>(vertices) * 1e9 / ns : 0.0;
  }
};

// Owns the subdivision pipelines. Calls block until their GPU work is done; not thread-safe
// (one call at a time per Context, which shares its queue).
class Subdivider {
 public:
  explicit Subdivider(Context& context, const SubdividerOptions& options = {});
  ~Subdivider();
  Subdivider(const Subdivider&) = delete;
  Subdivider& operator=(const Subdivider&) = delete;

  // Subdivides `curve` read as `spec` and hands every vertex to `consume`, chunk by chunk in
  // order (the next chunk is computed while the callback runs). Nothing is uploaded: the
  // points are resident, a Natural curve's tangents are solved on the GPU (cached per closed
  // flag), and the parameters (basis, gather rule, mode, L or T, the screen) travel in a
  // 272-byte block written through mapped memory. The host reads back only the total count
  // (and, in Recursive mode, one count per level), then the vertices.
  //
  // Throws what vks::subdivide throws for bad options (std::invalid_argument), SplineError
  // for a point count that does not suit the basis or a non-finite tension,
  // std::invalid_argument for Recursive max_depth > 24 (u = i 2^-d must be exact in float32)
  // or a length/tolerance that float32 rounds to 0 or infinity, and std::length_error when
  // the output exceeds options.max_vertices (a count that overflows 32 bits included) or one
  // level of the recursion exceeds a storage buffer, before any vertex buffer is allocated.
  GpuSubdivisionSummary subdivide(const ResidentCurve& curve, const CurveSpec& spec,
                                  const SubdivisionOptions& options, const VertexCallback& consume);

  // All vertices in one vector (for small outputs: the caller owns the memory).
  std::vector<GpuVertex> subdivide_all(const ResidentCurve& curve, const CurveSpec& spec,
                                       const SubdivisionOptions& options,
                                       GpuSubdivisionSummary* summary = nullptr);

  // The polyline into a device-local vertex buffer of `capacity` vertices plus the indirect
  // draw header. The bounded modes read nothing back: count, scan, header and an indirect
  // dispatch of the emit pass run in one submission, and a total above the capacity (or an
  // overflow) only truncates the draw (vertex_count = capacity; read_header() tells). The
  // Recursive mode still reads one count per level to size the next level. Throws
  // std::length_error when capacity vertices exceed one storage buffer, std::invalid_argument
  // for capacity 0, otherwise as subdivide().
  ResidentPolyline subdivide_resident(const ResidentCurve& curve, const CurveSpec& spec,
                                      const SubdivisionOptions& options, std::uint64_t capacity,
                                      GpuSubdivisionSummary* summary = nullptr);

  // The GPU time of a whole subdivision (count, scan, emit; for Recursive every level) into
  // one device-local buffer without reading the vertices back: the best of `repetitions`.
  // The output buffer is kept across repetitions (the first pays its first-touch page
  // faults, which on lavapipe cost more than the emit pass); the per-call buffers of the
  // passes are not. A Natural curve's tangent solve runs before and is not timed. For the
  // benchmarks.
  SubdivisionTiming time_dispatch(const ResidentCurve& curve, const CurveSpec& spec,
                                  const SubdivisionOptions& options, int repetitions = 1);

  // The same four for pieces (NURBS, parameterized Catmull-Rom: gpu::ResidentPieces), in the
  // bounded modes (MaxLength, Flatness, ScreenFlatness) with the rational bounds of
  // core/rational_subdivision.hpp: segment k is piece k, the vertices those of
  // vks::subdivide_pieces. Recursive mode throws std::invalid_argument.
  GpuSubdivisionSummary subdivide(const ResidentPieces& pieces, const SubdivisionOptions& options,
                                  const VertexCallback& consume);
  std::vector<GpuVertex> subdivide_all(const ResidentPieces& pieces,
                                       const SubdivisionOptions& options,
                                       GpuSubdivisionSummary* summary = nullptr);
  ResidentPolyline subdivide_resident(const ResidentPieces& pieces,
                                      const SubdivisionOptions& options, std::uint64_t capacity,
                                      GpuSubdivisionSummary* summary = nullptr);
  SubdivisionTiming time_dispatch(const ResidentPieces& pieces, const SubdivisionOptions& options,
                                  int repetitions = 1);

  VkDeviceSize chunk_bytes() const { return chunk_vertices_ * sizeof(GpuVertex); }
  bool direct_readback() const { return direct_readback_; }

  // The deepest Recursive max_depth the GPU takes: u = i 2^-d stays exact in float32.
  static constexpr std::uint32_t kMaxDepth = 24;

 private:
  struct Plan;
  struct Pipelines;
  struct BoundedRun;
  struct RecursiveRun;
  struct EmitTarget;
  class Submitter;

  Plan plan(const ResidentCurve& curve, const CurveSpec& spec,
            const SubdivisionOptions& options) const;
  Plan plan(const ResidentPieces& pieces, const SubdivisionOptions& options) const;
  void fill_mode(Plan& plan, const SubdivisionOptions& options) const;
  VkBuffer prepare_source(VkCommandBuffer commands, const Plan& plan, DescriptorPool& descriptors);
  void forget_source(const Plan& plan) const;
  const ComputePipeline& count_pipeline(const Plan& plan);
  const ComputePipeline& emit_pipeline(const Plan& plan);
  const ComputePipeline& bounded_pipeline(const Plan& plan, bool emit);
  static constexpr std::uint32_t kModeCount = VKS_SUBDIVIDE_SCREEN_FLATNESS + 1;
  struct PieceStage;
  PieceStage& piece_stage(int degree);
  GpuSubdivisionSummary stream(const Plan& plan, const VertexCallback& consume);
  std::vector<GpuVertex> collect(const Plan& plan, GpuSubdivisionSummary* summary);
  ResidentPolyline resident(const Plan& plan, std::uint64_t capacity,
                            GpuSubdivisionSummary* summary);
  SubdivisionTiming time_plan(const Plan& plan, int repetitions);
  void dispatch_items(VkCommandBuffer commands, const ComputePipeline& pipeline,
                      VkDescriptorSet set, layout::SubdividePush push, std::uint64_t items) const;
  std::unique_ptr<BoundedRun> start_bounded(const Plan& plan, std::uint64_t capacity);
  VkBuffer tables_for(const Plan& plan);
  void record_bounded_counts(VkCommandBuffer commands, BoundedRun& run);
  std::unique_ptr<RecursiveRun> run_recursive(const Plan& plan, std::uint64_t capacity,
                                              Submitter& submitter);
  void record_emit(VkCommandBuffer commands, BoundedRun* bounded, RecursiveRun* recursive,
                   std::uint64_t chunk_first, std::uint64_t chunk_count, EmitTarget& target);
  GpuSubdivisionSummary check_total(const Plan& plan, const layout::SubdivideHeader& header,
                                    std::uint32_t levels) const;

  Context* context_;
  std::uint32_t run_;
  std::uint64_t chunk_vertices_ = 0;
  bool direct_readback_ = false;
  bool graphics_queue_ = false;
  std::unique_ptr<Pipelines> pipelines_;
};

}  // namespace vks::gpu
