// The fast CPU evaluator: uniform samples in float32 from precomputed power-basis
// coefficients, written for speed (the benchmark's fair CPU competitor to the GPU path).
//
// It produces the same rows as the GPU evaluator (segment-major, u = j * (1/N) in float,
// plus an open curve's final row at u = 1) in the same 24-byte layout. It trades accuracy
// for speed: the power form a u^3 + b u^2 + c u + d (a third of the weights form's
// arithmetic) cancels where the weights form the GPU uses does not. vkspline_bench checks
// every run against double de Casteljau (max_error_rel, relative to the segment's size).
// It is not the reference: ReferenceEvaluator is.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "vkspline/core/spline.hpp"

namespace vks {

// Position and first derivative dp/du, float32: the byte layout of gpu::GpuSample.
struct FastSample {
  float position[3];
  float derivative[3];
};
static_assert(sizeof(FastSample) == 24);

struct FastEvalOptions {
  // Worker threads; 0 uses every hardware thread. Small outputs use fewer (a thread gets at
  // least kMinRowsPerThread rows), since starting one costs tens of microseconds.
  unsigned threads = 0;
  // Non-temporal (streaming) stores for outputs larger than this many bytes: they skip the
  // read-for-ownership of every output line, which the cache cannot use anyway once the
  // output outgrows it. Smaller outputs use ordinary stores and stay in cache.
  std::size_t streaming_threshold_bytes = std::size_t{8} << 20;
};

class FastEvaluator {
 public:
  static constexpr std::uint64_t kMinRowsPerThread = 16384;

  // Computes every segment's power coefficients (B . G in double, rounded once to float): one
  // allocation of 48 bytes a segment. Throws nothing of its own (the Spline is valid).
  explicit FastEvaluator(const Spline& spline, const FastEvalOptions& options = {});

  std::size_t segment_count() const { return coefficients_.size() / kFloatsPerSegment; }
  bool closed() const { return closed_; }
  // Rows of a sampling with n samples per segment (the GPU's SampleGrid::row_count()).
  std::uint64_t row_count(std::uint32_t n) const;
  // Bytes of precomputed coefficients this evaluator holds.
  std::size_t coefficient_bytes() const { return coefficients_.size() * sizeof(float); }

  // Writes rows [first_row, first_row + out.size()) of the sampling with n samples per
  // segment (n >= 1; first_row + out.size() <= row_count(n)), using the worker threads, which
  // it starts and joins within the call (below 2 kMinRowsPerThread rows the calling thread
  // does it alone); nothing else is allocated. Throws Error(BadInput) for n = 0 or rows past
  // row_count(n).
  void sample_rows(std::uint32_t n, std::uint64_t first_row, std::span<FastSample> out) const;

 private:
  static constexpr std::size_t kFloatsPerSegment = 12;  // a, b, c, d; xyz each

  void sample_range(std::uint32_t n, std::uint64_t first_row, std::span<FastSample> out,
                    bool streaming) const;

  std::vector<float> coefficients_;
  bool closed_ = false;
  FastEvalOptions options_;
};

}  // namespace vks
