// Closest points (issue 15): gpu::ClosestPoints against the CPU reference vks::closest_points
// on one curve of 1e5 segments (the helix B-spline of the other benchmarks, as cubic Bezier
// pieces made once), with the tree's pruning beside the brute force.
//
// closest_points/<backend>/S=100000/Q: Q query points around the curve (a third on it, a third
// within 3 helix radii, a third up to 30), tolerance 1e-3 (1e-5 of the curve's extent). Counters:
// queries_per_second (the GPU: the pass's wall time, upload, tree build, dispatch and
// readback included; the CPU: one thread), segments_examined_per_query (segments whose
// u-intervals were searched, all passes) and, on the GPU, uncertified (queries whose
// certificate came out above the tolerance), rounding_limited (those of them above it only
// where float rounding stops the halving), unfinished (work still pending when the passes ran
// out), passes (the most dispatches a query took: the first, then the resumptions) and
// worst_certified_over_tolerance (the largest certificate in tolerances). The
// closest_points/gpu_tree_one_pass run is the tree without the resumption, the earlier
// behaviour. The CPU runs fewer queries: it is the reference, not a contender.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <random>
#include <vector>

#include "bench_support.hpp"
#include "gpu_support.hpp"
#include "vkspline/core/closest_point.hpp"
#include "vkspline/core/nurbs.hpp"
#include "vkspline/core/spline.hpp"
#include "vkspline/gpu/closest_points.hpp"
#include "vkspline/gpu/curve_source.hpp"
#include "vkspline/gpu/resident_curve.hpp"
#include "vkspline/gpu/resident_pieces.hpp"

namespace vks::bench {
namespace {

constexpr std::uint64_t kSegments = 100000;
// Above the GPU's float floor: the helix reaches |z| = 100, where the bounds' rounding terms
// come to about 90u X = 5e-4 (docs/CLOSEST_POINT.md); at 1e-4 most certificates stay above
// the tolerance (measured: 93% of the queries).
constexpr double kTolerance = 1e-3;

std::vector<Vec3> queries_near(const std::vector<Vec3>& points, std::size_t count) {
  std::mt19937_64 rng(15);
  std::uniform_int_distribution<std::size_t> pick(0, points.size() - 1);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Vec3> out;
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const Vec3 p = points[pick(rng)];
    const double scale = i % 3 == 0 ? 0.0 : i % 3 == 1 ? 3.0 : 30.0;
    out.push_back(p + scale * Vec3(normal(rng), normal(rng), normal(rng)));
  }
  return out;
}

void bm_closest(benchmark::State& state, bool gpu, bool use_tree, std::size_t count,
                std::uint32_t max_passes) {
  if (gpu_started() && skip_query_benchmark_in_quick_plan(state)) return;
  const std::vector<Vec3> points = helix_points(BasisType::BSpline, kSegments);
  const std::vector<Vec3> queries = queries_near(points, count);
  const Spline spline(points, CurveSpec{BasisType::BSpline, kDefaultTension, false});
  double examined = 0.0;
  double uncertified = 0.0;
  double rounding = 0.0;
  double unfinished = 0.0;
  double passes = 0.0;
  double worst = 0.0;
  std::vector<double> seconds;
  if (gpu) {
    if (!gpu_started()) {
      state.SkipWithError("no GPU");
      return;
    }
    gpu::Context& context = gpu_context();
    const gpu::ResidentCurve resident(context, points);
    const gpu::ResidentPieces pieces = gpu::ResidentPieces::bezier(
        gpu::CurveSource(resident, CurveSpec{BasisType::BSpline, kDefaultTension, false}));
    gpu::ClosestPoints pass(context);
    pass.find_raw(pieces, std::vector<Vec3>(queries.begin(), queries.begin() + 64));  // pipelines
    for (auto _ : state) {
      const auto start = std::chrono::steady_clock::now();
      const std::vector<gpu::GpuClosestResult> rows =
          pass.find_raw(pieces, queries,
                        {.tolerance = kTolerance, .use_tree = use_tree, .max_passes = max_passes});
      const double s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      state.SetIterationTime(s);
      seconds.push_back(s);
      examined = 0.0;
      uncertified = 0.0;
      rounding = 0.0;
      unfinished = 0.0;
      passes = 0.0;
      for (const gpu::GpuClosestResult& r : rows) {
        examined += r.segments_examined;
        if (r.certified > kTolerance * (1 + 1e-6)) uncertified += 1.0;
        if (r.status == VKS_CLOSEST_ROUNDING) rounding += 1.0;
        if (r.status == VKS_CLOSEST_UNFINISHED) unfinished += 1.0;
        passes = std::max(passes, static_cast<double>(r.passes));
        worst = std::max(worst, r.certified / kTolerance);
      }
    }
  } else {
    std::vector<Segment> segments;
    segments.reserve(spline.segment_count());
    for (std::size_t k = 0; k < spline.segment_count(); ++k) segments.push_back(spline.bezier(k));
    const std::vector<BezierPiece> pieces = polynomial_pieces(segments);
    for (auto _ : state) {
      ClosestPointStats stats;
      const auto start = std::chrono::steady_clock::now();
      const std::vector<ClosestPoint> found =
          closest_points(pieces, queries, {.tolerance = kTolerance}, &stats);
      const double s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      benchmark::DoNotOptimize(found.data());
      state.SetIterationTime(s);
      seconds.push_back(s);
      examined = static_cast<double>(stats.segments_examined);
    }
  }
  const double n = static_cast<double>(count);
  state.counters["queries_per_second"] = n / median(seconds);
  state.counters["segments_examined_per_query"] = examined / n;
  state.counters["segments"] = static_cast<double>(kSegments);
  state.counters["queries"] = n;
  if (gpu) {
    state.counters["uncertified"] = uncertified;
    state.counters["rounding_limited"] = rounding;
    state.counters["unfinished"] = unfinished;
    state.counters["passes"] = passes;
    state.counters["worst_certified_over_tolerance"] = worst;
  }
}

std::size_t gpu_tree_queries() {
  const char* text = std::getenv("VKS_BENCH_CLOSEST_QUERIES");
  const long long n = text != nullptr ? std::atoll(text) : 0;
  return n > 0 ? static_cast<std::size_t>(n) : std::size_t{1000000};
}

// Self-registered (bench/main.cpp is not this file's to change); each runs once.
const bool kRegistered = [] {
  // 1e6 queries take minutes on lavapipe (set VKSPLINE_FENCE_TIMEOUT_MS above 60000 there):
  // VKS_BENCH_CLOSEST_QUERIES sets the GPU tree's count (default 1e6).
  const std::uint32_t all = gpu::ClosestPointsOptions{}.max_passes;
  benchmark::RegisterBenchmark("closest_points/gpu_tree/S=100000", bm_closest, true, true,
                               gpu_tree_queries(), all)
      ->UseManualTime()
      ->Iterations(1)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("closest_points/gpu_tree_one_pass/S=100000", bm_closest, true, true,
                               gpu_tree_queries(), std::uint32_t{1})
      ->UseManualTime()
      ->Iterations(1)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("closest_points/gpu_brute_force/S=100000/Q=10000", bm_closest, true,
                               false, std::size_t{10000}, all)
      ->UseManualTime()
      ->Iterations(1)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("closest_points/cpu_reference/S=100000/Q=2000", bm_closest, false,
                               false, std::size_t{2000}, all)
      ->UseManualTime()
      ->Iterations(1)
      ->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace
}  // namespace vks::bench
