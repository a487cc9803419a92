// Frames along a curve: gpu::Framer (the multi-level scan, shaders/frames_*.comp) against the
// CPU reference vks::curve_frames (sequential double reflection, double), issue 15.
//
// ratio_gpu_frames_vs_cpu/<method>/SxN: the uniform cubic B-spline helix of S segments
// (helix_points) as cubic Bezier pieces (ResidentPieces::bezier, once, untimed), N samples a
// segment at u = j / N (s by chords; uploaded once, untimed). Each iteration times one
// Framer::frames call (wall clock: its buffers, one submission and its wait; the read-back is
// not timed) and one curve_frames call on the same samples; `gpu_frames_per_second`,
// `cpu_frames_per_second` are the medians' rates, `ratio` the median of the pairs' GPU / CPU
// rate. Registered from this file (a static registrar; the benchmark skips itself without a
// GPU), so that a filter such as --benchmark_filter=ratio_gpu_frames runs it alone.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdint>
#include <glm/geometric.hpp>
#include <span>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "gpu_support.hpp"
#include "vkspline/core/curve_frames.hpp"
#include "vkspline/core/nurbs.hpp"
#include "vkspline/core/spline.hpp"
#include "vkspline/gpu/buffer.hpp"
#include "vkspline/gpu/frames.hpp"
#include "vkspline/gpu/resident_curve.hpp"
#include "vkspline/gpu/resident_pieces.hpp"

namespace vks::bench {
namespace {

constexpr std::uint64_t kSegments = 100000;
constexpr int kSamplesPerSegment = 4;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void bm_frames(benchmark::State& state, CurveFrameMethod method) {
  if (!gpu_started()) {
    state.SkipWithError("no GPU");
    return;
  }
  if (skip_query_benchmark_in_quick_plan(state)) return;
  gpu::Context& context = gpu_context();
  const std::vector<Vec3> points = helix_points(BasisType::BSpline, kSegments);
  const CurveSpec spec{BasisType::BSpline, kDefaultTension, false};
  const Spline spline(points, spec);
  std::vector<Segment> segments;
  segments.reserve(spline.segment_count());
  for (std::size_t k = 0; k < spline.segment_count(); ++k) segments.push_back(spline.bezier(k));
  const std::vector<BezierPiece> pieces = polynomial_pieces(segments);

  std::vector<FrameParameter> samples;
  samples.reserve(pieces.size() * kSamplesPerSegment + 1);
  double s = 0.0;
  Vec3 previous(0.0);
  auto add = [&](std::uint32_t k, double u) {
    const Vec3 p = piece_derivatives(pieces[k], u).d[0];
    if (!samples.empty()) s += glm::length(p - previous);
    previous = p;
    samples.push_back({k, static_cast<float>(u), static_cast<float>(s)});
  };
  for (std::uint32_t k = 0; k < pieces.size(); ++k) {
    for (int j = 0; j < kSamplesPerSegment; ++j)
      add(k, static_cast<double>(j) / kSamplesPerSegment);
  }
  add(static_cast<std::uint32_t>(pieces.size() - 1), 1.0);
  const double length = s;

  const gpu::ResidentCurve curve(context, points);
  const gpu::ResidentPieces resident = gpu::ResidentPieces::bezier({curve, spec});
  const std::vector<gpu::GpuSpacedPoint> spaced = gpu::spaced_points(samples);
  const gpu::Buffer uploaded = gpu::upload_device_local(context, std::as_bytes(std::span(spaced)),
                                                        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  gpu::Framer framer(context);
  CurveFrameOptions options;
  options.method = method;
  // Warm-up: the first call builds the degree's pipeline.
  (void)framer.frames(resident, uploaded.get(), spaced.size(), length, options);

  std::vector<double> gpu_s, cpu_s, ratio;
  for (auto _ : state) {
    auto start = std::chrono::steady_clock::now();
    const gpu::FrameBuffer frames =
        framer.frames(resident, uploaded.get(), spaced.size(), length, options);
    const double g = seconds_since(start);
    start = std::chrono::steady_clock::now();
    const CurveFrames cpu = curve_frames(pieces, false, samples, length, options);
    const double c = seconds_since(start);
    benchmark::DoNotOptimize(cpu.samples.data());
    benchmark::DoNotOptimize(frames.buffer());
    state.SetIterationTime(g + c);
    gpu_s.push_back(g);
    cpu_s.push_back(c);
    ratio.push_back(c / g);
  }
  const double count = static_cast<double>(samples.size());
  state.counters["gpu_frames_per_second"] = count / median(gpu_s);
  state.counters["cpu_frames_per_second"] = count / median(cpu_s);
  state.counters["ratio"] = median(ratio);
  state.counters["segments"] = static_cast<double>(kSegments);
  state.counters["samples_per_segment"] = kSamplesPerSegment;
  state.counters["frames"] = count;
}

const bool registered = [] {
  for (const auto& [name, method] : {std::pair{"rmf", CurveFrameMethod::RotationMinimizing},
                                     std::pair{"frenet", CurveFrameMethod::Frenet}}) {
    const std::string full = std::string("ratio_gpu_frames_vs_cpu/") + name + "/" +
                             std::to_string(kSegments) + "x" + std::to_string(kSamplesPerSegment);
    benchmark::RegisterBenchmark(full.c_str(), bm_frames, method)
        ->UseManualTime()
        ->Iterations(5)
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace
}  // namespace vks::bench
