// Arc length along a curve: gpu::ArcLength (panels by breadth-first bisection, the float-float
// table scan, shaders/arc_length_*.comp) against the CPU reference vks::PiecesArcLength (the
// same panels and bound in double, one piece after another), issue 15.
//
// The curve: the long track (long_track.hpp: goodRide repeated along x into S uniform
// Catmull-Rom segments), as cubic Bezier pieces on both sides (ResidentPieces::bezier on the
// GPU and polynomial_pieces of Spline::bezier on the CPU, each once, untimed). Each side runs
// its own default options (GPU: tolerance 1e-7, float32; CPU: 8 points, tolerance 1e-10,
// double), so each refines to its own panel count: `gpu_panels_per_segment` and
// `cpu_panels_per_segment` say how many.
//
// ratio_gpu_arc_length_vs_cpu/lengths/S: each iteration times one ArcLength::measure call
// (wall clock: its buffers, one submission and wait per bisection level and one for the panels
// and the table, the table's read-back) and one PiecesArcLength construction;
// `gpu_segments_per_second`, `cpu_segments_per_second` are the medians' rates, `ratio` the
// median of the pairs' GPU / CPU rate.
//
// ratio_gpu_arc_length_vs_cpu/spacing/SxN: spacing D = (CPU length) / (N S), about N points
// a segment. The lengths are measured once on each side (untimed); each iteration times one
// ArcLength::space call from the GPU's lengths (the host's first points per piece, an upload,
// one submission and its wait; the read-back is not timed) and one even_spacing call on the
// CPU table; `gpu_points_per_second`, `cpu_points_per_second`, `ratio` as above.
//
// Registered from this file (a static registrar; the benchmarks skip themselves without a GPU
// or without the track), so that --benchmark_filter=ratio_gpu_arc_length runs them alone.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gpu_support.hpp"
#include "long_track.hpp"
#include "vkspline/core/arc_length.hpp"
#include "vkspline/core/nurbs.hpp"
#include "vkspline/core/spline.hpp"
#include "vkspline/gpu/arc_length.hpp"
#include "vkspline/gpu/resident_curve.hpp"
#include "vkspline/gpu/resident_pieces.hpp"

namespace vks::bench {
namespace {

constexpr std::uint64_t kSegments = 100000;
constexpr int kPointsPerSegment = 4;
constexpr std::uint32_t kGpuMaxDepth = 16;  // the default

gpu::ArcLengthOptions gpu_options() {
  gpu::ArcLengthOptions options;
  options.max_depth = kGpuMaxDepth;
  return options;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The long track's points, spec and CPU pieces (copied: long_track() keeps one length at a
// time, and other benchmarks ask for theirs).
struct TrackCurve {
  std::vector<Vec3> points;
  CurveSpec spec;
  std::vector<BezierPiece> pieces;
};

TrackCurve track_curve() {
  const LongTrack& track = long_track(kSegments);
  TrackCurve curve{track.points, track.spec, {}};
  std::vector<Segment> segments;
  segments.reserve(track.spline.segment_count());
  for (std::size_t k = 0; k < track.spline.segment_count(); ++k) {
    segments.push_back(track.spline.bezier(k));
  }
  curve.pieces = polynomial_pieces(segments);
  return curve;
}

void report_panels(benchmark::State& state, const gpu::ArcLengths& gpu_lengths,
                   const PiecesArcLength& cpu_lengths) {
  const double segments = static_cast<double>(kSegments);
  state.counters["gpu_panels_per_segment"] = gpu_lengths.panel_count() / segments;
  state.counters["cpu_panels_per_segment"] =
      static_cast<double>(cpu_lengths.panel_count()) / segments;
  // |GPU - CPU| / CPU of the total length: a check that both measured the same curve.
  state.counters["length_difference"] =
      std::abs(gpu_lengths.length() - cpu_lengths.length()) / cpu_lengths.length();
  state.counters["gpu_truncation_bound"] = gpu_lengths.truncation_bound() / gpu_lengths.length();
  state.counters["gpu_max_depth"] = kGpuMaxDepth;
  state.counters["segments"] = segments;
}

void bm_lengths(benchmark::State& state) {
  if (!gpu_started()) {
    state.SkipWithError("no GPU");
    return;
  }
  if (skip_query_benchmark_in_quick_plan(state)) return;
  try {
    gpu::Context& context = gpu_context();
    const TrackCurve track = track_curve();
    const gpu::ResidentCurve curve(context, track.points);
    const gpu::ResidentPieces resident = gpu::ResidentPieces::bezier({curve, track.spec});
    const gpu::ArcLength arc(context, gpu_options());
    // Warm-up: the first call builds the degree's pipeline.
    (void)arc.measure(resident);

    std::vector<double> gpu_s, cpu_s, ratio;
    std::optional<gpu::ArcLengths> last_gpu;
    std::optional<PiecesArcLength> last_cpu;
    for (auto _ : state) {
      auto start = std::chrono::steady_clock::now();
      gpu::ArcLengths lengths = arc.measure(resident);
      const double g = seconds_since(start);
      start = std::chrono::steady_clock::now();
      PiecesArcLength cpu(track.pieces, false);
      const double c = seconds_since(start);
      benchmark::DoNotOptimize(cpu.length());
      benchmark::DoNotOptimize(lengths.panels_buffer());
      state.SetIterationTime(g + c);
      gpu_s.push_back(g);
      cpu_s.push_back(c);
      ratio.push_back(c / g);
      last_gpu.emplace(std::move(lengths));
      last_cpu.emplace(std::move(cpu));
    }
    const double segments = static_cast<double>(kSegments);
    state.counters["gpu_segments_per_second"] = segments / median(gpu_s);
    state.counters["cpu_segments_per_second"] = segments / median(cpu_s);
    state.counters["ratio"] = median(ratio);
    if (last_gpu && last_cpu) report_panels(state, *last_gpu, *last_cpu);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

void bm_spacing(benchmark::State& state) {
  if (!gpu_started()) {
    state.SkipWithError("no GPU");
    return;
  }
  if (skip_query_benchmark_in_quick_plan(state)) return;
  try {
    gpu::Context& context = gpu_context();
    const TrackCurve track = track_curve();
    const gpu::ResidentCurve curve(context, track.points);
    const gpu::ResidentPieces resident = gpu::ResidentPieces::bezier({curve, track.spec});
    const gpu::ArcLength arc(context, gpu_options());
    const gpu::ArcLengths lengths = arc.measure(resident);
    const PiecesArcLength table(track.pieces, false);
    const double spacing =
        table.length() / (static_cast<double>(kPointsPerSegment) * static_cast<double>(kSegments));
    // Warm-up: the first call builds the degree's pipeline.
    (void)arc.space(lengths, spacing);

    std::vector<double> gpu_s, cpu_s, ratio;
    std::uint64_t gpu_count = 0, cpu_count = 0;
    for (auto _ : state) {
      auto start = std::chrono::steady_clock::now();
      const gpu::SpacedPoints points = arc.space(lengths, spacing);
      const double g = seconds_since(start);
      start = std::chrono::steady_clock::now();
      const EvenSpacing cpu = even_spacing(table, spacing);
      const double c = seconds_since(start);
      benchmark::DoNotOptimize(cpu.points.data());
      benchmark::DoNotOptimize(points.buffer());
      state.SetIterationTime(g + c);
      gpu_count = points.count();
      cpu_count = cpu.points.size();
      gpu_s.push_back(g);
      cpu_s.push_back(c);
      ratio.push_back((static_cast<double>(gpu_count) / g) / (static_cast<double>(cpu_count) / c));
    }
    state.counters["gpu_points_per_second"] = static_cast<double>(gpu_count) / median(gpu_s);
    state.counters["cpu_points_per_second"] = static_cast<double>(cpu_count) / median(cpu_s);
    state.counters["ratio"] = median(ratio);
    state.counters["points"] = static_cast<double>(cpu_count);
    state.counters["gpu_points"] = static_cast<double>(gpu_count);
    state.counters["points_per_segment"] =
        static_cast<double>(cpu_count) / static_cast<double>(kSegments);
    report_panels(state, lengths, table);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

const bool registered = [] {
  const std::string base = "ratio_gpu_arc_length_vs_cpu/";
  benchmark::RegisterBenchmark((base + "lengths/" + std::to_string(kSegments)).c_str(), bm_lengths)
      ->UseManualTime()
      ->Iterations(5)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(
      (base + "spacing/" + std::to_string(kSegments) + "x" + std::to_string(kPointsPerSegment))
          .c_str(),
      bm_spacing)
      ->UseManualTime()
      ->Iterations(5)
      ->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace
}  // namespace vks::bench
