// The benchmarks' timing hooks: the GPU time of a pass's dispatches, without reading its
// output back. Not part of the public API (bench/ includes it; applications need not).
#pragma once

#include <cstdint>

#include "core/subdivision.hpp"
#include "gpu/curve_source.hpp"

namespace vks::gpu {

class Evaluator;
class Subdivider;

namespace detail {

enum class Kernel {
  Evaluate,   // evaluate.comp (evaluate_pieces.comp for pieces)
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

// The passes befriend this; its functions are defined beside each pass.
struct TimingAccess {
  static DispatchTiming time_sampling(Evaluator& evaluator, const CurveSource& source,
                                      std::uint32_t samples_per_segment, Kernel kernel,
                                      int repetitions);
  static SubdivisionTiming time_subdivision(Subdivider& subdivider, const CurveSource& source,
                                            const SubdivisionOptions& options, int repetitions);
};

// The GPU time of Evaluator::sample's dispatches for `kernel`: all chunks in one command
// buffer into one device-local buffer, the best of `repetitions` runs. A Natural curve's
// tangent solve runs before and is not timed.
inline DispatchTiming time_sampling(Evaluator& evaluator, const CurveSource& source,
                                    std::uint32_t samples_per_segment,
                                    Kernel kernel = Kernel::Evaluate, int repetitions = 1) {
  return TimingAccess::time_sampling(evaluator, source, samples_per_segment, kernel, repetitions);
}

// The GPU time of a whole subdivision (count, scan, emit; for Recursive every level) into one
// device-local buffer without reading the vertices back: the best of `repetitions`. The output
// buffer is kept across repetitions (the first pays its first-touch page faults); the per-call
// buffers of the passes are not. A Natural curve's tangent solve runs before and is not timed.
inline SubdivisionTiming time_subdivision(Subdivider& subdivider, const CurveSource& source,
                                          const SubdivisionOptions& options, int repetitions = 1) {
  return TimingAccess::time_subdivision(subdivider, source, options, repetitions);
}

}  // namespace detail
}  // namespace vks::gpu
