// Uniform samples of a resident curve on the GPU (shaders/evaluate.comp), streamed back in
// bounded chunks.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "core/spline.hpp"
#include "spline_layout.h"

namespace vks::gpu {

class ComputePipeline;
class Context;
class DescriptorPool;
class ResidentCurve;
class ResidentPieces;

// One output row: position p(u) and first derivative dp/du, float32 (24 bytes).
using GpuSample = layout::GpuSample;

// Where each row of an evaluation lies, the same rows as the CPU CSV: segment-major, sample
// j of segment k at u = j/N for j = 0..N-1, plus for an open curve a last row (segment S-1,
// u = 1).
struct SampleGrid {
  std::uint64_t segments = 0;
  std::uint32_t samples_per_segment = 0;
  bool closed = false;

  std::uint64_t row_count() const { return segments * samples_per_segment + (closed ? 0 : 1); }
  std::uint64_t segment_of(std::uint64_t row) const {
    const std::uint64_t k = row / samples_per_segment;
    return k < segments ? k : segments - 1;
  }
  // Exactly the CPU's u: j / N in double, 1 for the final row.
  double u_of(std::uint64_t row) const {
    if (row >= segments * samples_per_segment) return 1.0;
    return static_cast<double>(row % samples_per_segment) / samples_per_segment;
  }
};

// Receives rows [first_row, first_row + rows.size()) of an evaluation, in order. The span
// points into mapped device memory and is valid only during the call.
using SampleCallback =
    std::function<void(std::span<const GpuSample> rows, std::uint64_t first_row)>;

struct EvaluatorOptions {
  // Samples each invocation produces (a specialization constant of the shaders).
  std::uint32_t samples_per_invocation = VKS_SAMPLES_PER_INVOCATION;
  // The largest output chunk in bytes; 0 picks min(maxStorageBufferRange, 64 MiB, 1/8 of
  // the smallest memory heap). Tests force it small to exercise chunking.
  VkDeviceSize max_chunk_bytes = 0;
  // Always compute into device-local memory and copy to a host-cached readback buffer, even
  // where device-local memory is itself host-visible and cached (lavapipe, UMA), which
  // otherwise lets the shader write straight into the memory the host reads.
  bool force_staged_readback = false;
};

enum class Kernel {
  Evaluate,   // evaluate.comp
  WriteOnly,  // write_only.comp: same dispatch shape and stores, no arithmetic (the ceiling)
};

struct DispatchTiming {
  double gpu_ns = 0.0;   // from timestamps around the dispatches (0 without timestamps)
  double wall_ns = 0.0;  // host time from submit to fence, same work
  std::uint64_t samples = 0;
  std::uint32_t dispatches = 0;
  bool has_timestamps = false;
  double samples_per_second() const {
    const double ns = has_timestamps ? gpu_ns : wall_ns;
    return ns > 0.0 ? static_cast<double>(samples) * 1e9 / ns : 0.0;
  }
};

// Owns the pipelines of the spline passes. Calls block until their GPU work is done, so
// nothing stays in flight between calls. Not thread-safe: one call at a time per Context
// (they share its queue, which Vulkan requires the caller to synchronize).
class Evaluator {
 public:
  explicit Evaluator(Context& context, const EvaluatorOptions& options = {});
  ~Evaluator();
  Evaluator(const Evaluator&) = delete;
  Evaluator& operator=(const Evaluator&) = delete;

  // Evaluates `curve` as `spec` with `samples_per_segment` (N) samples per segment and hands
  // every row to `consume`, chunk by chunk in row order; the next chunk is computed while
  // the callback runs. Host memory stays within two chunks whatever the row count. Nothing
  // is uploaded: the points are resident, the basis matrix and gather rule are push
  // constants, and a Natural curve's tangents are solved on the GPU (cached per closed
  // flag). Throws SplineError when the point count does not suit the basis or the tension is
  // not finite, std::invalid_argument for N = 0, N > 2^24 or a curve of another context.
  SampleGrid sample(const ResidentCurve& curve, const CurveSpec& spec,
                    std::uint32_t samples_per_segment, const SampleCallback& consume);

  // All rows in one vector (for small outputs: the caller owns the memory).
  std::vector<GpuSample> sample_all(const ResidentCurve& curve, const CurveSpec& spec,
                                    std::uint32_t samples_per_segment);

  // GPU time of the dispatches of sample() for `kernel`, without readback: all chunks in one
  // command buffer into one device-local buffer, timestamps before and after; the best of
  // `repetitions` runs. A Natural curve's tangent solve runs before and is not timed.
  DispatchTiming time_dispatch(const ResidentCurve& curve, const CurveSpec& spec,
                               std::uint32_t samples_per_segment, Kernel kernel = Kernel::Evaluate,
                               int repetitions = 1);

  // The same for pieces (NURBS, parameterized Catmull-Rom: gpu::ResidentPieces): segment k
  // is piece k, u its own parameter in [0, 1], dC/du with respect to it; the rows of the CPU
  // reference's rational de Casteljau (vks::rational_de_casteljau) at the same u. Nothing is
  // uploaded. Throws std::invalid_argument for N out of range or pieces of another context.
  SampleGrid sample(const ResidentPieces& pieces, std::uint32_t samples_per_segment,
                    const SampleCallback& consume);
  std::vector<GpuSample> sample_all(const ResidentPieces& pieces,
                                    std::uint32_t samples_per_segment);
  // Kernel::WriteOnly times the same write-only shader as for the uniform cubics (the rows
  // and their stores are the same).
  DispatchTiming time_dispatch(const ResidentPieces& pieces, std::uint32_t samples_per_segment,
                               Kernel kernel = Kernel::Evaluate, int repetitions = 1);

  VkDeviceSize chunk_bytes() const { return chunk_rows_ * sizeof(GpuSample); }
  std::uint32_t samples_per_invocation() const { return run_; }
  bool direct_readback() const { return direct_readback_; }

 private:
  struct Plan;
  // Called once, inside the first chunk's command buffer: the buffer the kernel reads.
  using SourceFunction = std::function<VkBuffer(VkCommandBuffer, DescriptorPool&)>;
  Plan plan(const ResidentCurve& curve, const CurveSpec& spec,
            std::uint32_t samples_per_segment) const;
  Plan plan(const ResidentPieces& pieces, std::uint32_t samples_per_segment) const;
  Plan grid_plan(std::uint64_t segments, std::uint32_t samples_per_segment, bool closed) const;
  const ComputePipeline& pieces_pipeline(int degree);
  SampleGrid stream(const Plan& plan, const ComputePipeline& pipeline,
                    const SourceFunction& prepare_source, const SampleCallback& consume);
  DispatchTiming time_plan(const Plan& plan, const ComputePipeline& pipeline, VkBuffer source,
                           int repetitions);

  Context* context_;
  std::uint32_t run_;
  std::uint64_t chunk_rows_ = 0;
  bool direct_readback_ = false;
  struct Pipelines;
  std::unique_ptr<Pipelines> pipelines_;
};

}  // namespace vks::gpu
