// Pieces (NURBS, parameterized Catmull-Rom) against the uniform cubic path: issue 6's
// "evaluation throughput next to the uniform cubic path".
//
// ratio_gpu_pieces_vs_uniform/<kind>/SxN: each iteration times evaluate_pieces.comp on the
// pieces of a curve of S spans, then evaluate.comp on the uniform cubic of the same points
// and S segments (the B-spline for the NURBS kinds, Catmull-Rom for centripetal), N samples
// a segment, best of two repetitions each; `ratio` = median of the pairs' (pieces points/s)
// / (uniform points/s). `prepare_ms` is ResidentPieces' construction (upload and the pieces
// pass, once per curve).
#include <benchmark/benchmark.h>

#include <chrono>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "gpu_support.hpp"
#include "vkspline/core/nurbs.hpp"
#include "vkspline/gpu/resident_curve.hpp"
#include "vkspline/gpu/resident_pieces.hpp"

namespace vks::bench {
namespace {

struct Kind {
  std::string name;
  int degree = 3;         // NURBS degree (unused for centripetal)
  bool rational = false;  // NURBS weights in 0.5..2 (else 1)
  bool centripetal = false;
};

void bm_pieces(benchmark::State& state, Kind kind, Size size) {
  begin_memory_window();
  gpu::Context& context = gpu_context();
  gpu::Evaluator& evaluator = gpu_evaluator();
  const BasisType uniform_basis = kind.centripetal ? BasisType::CatmullRom : BasisType::BSpline;
  // The B-spline's points for S segments; a degree-p NURBS with uniform knots over n points
  // has n - p spans: take S + p points of the same helix.
  std::vector<Vec3> points = helix_points(uniform_basis, size.segments);
  const gpu::ResidentCurve uniform(context, points);
  std::vector<Vec3> nurbs_points =
      helix_points(BasisType::BSpline, size.segments + static_cast<std::uint64_t>(kind.degree) - 3);
  const auto start = std::chrono::steady_clock::now();
  std::unique_ptr<gpu::ResidentPieces> pieces;
  std::unique_ptr<gpu::ResidentCurve> centripetal_points;
  if (kind.centripetal) {
    centripetal_points = std::make_unique<gpu::ResidentCurve>(context, points);
    pieces = std::make_unique<gpu::ResidentPieces>(
        gpu::ResidentPieces::catmull_rom(*centripetal_points, 0.5, false));
  } else {
    std::vector<double> weights(nurbs_points.size(), 1.0);
    if (kind.rational) {
      std::mt19937_64 rng(7);
      std::uniform_real_distribution<double> w(0.5, 2.0);
      for (double& x : weights) x = w(rng);
    }
    const NurbsCurve curve(kind.degree, nurbs_points, weights,
                           uniform_knots(kind.degree, nurbs_points.size()));
    pieces =
        std::make_unique<gpu::ResidentPieces>(gpu::ResidentPieces::nurbs(context, curve, false));
  }
  const double prepare_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (pieces->piece_count() != size.segments) {
    state.SkipWithError("piece count differs from the uniform segment count");
    return;
  }
  const CurveSpec spec{uniform_basis, kDefaultTension, false};
  std::vector<double> pieces_ns, uniform_ns, ratio;
  for (auto _ : state) {
    const auto p = gpu::detail::time_sampling(evaluator, *pieces, size.samples,
                                              gpu::detail::Kernel::Evaluate, 2);
    const auto u = gpu::detail::time_sampling(evaluator, {uniform, spec}, size.samples,
                                              gpu::detail::Kernel::Evaluate, 2);
    state.SetIterationTime((ns_of(p) + ns_of(u)) * 1e-9);
    pieces_ns.push_back(ns_of(p));
    uniform_ns.push_back(ns_of(u));
    ratio.push_back(ns_of(u) / ns_of(p));
  }
  const double rows = static_cast<double>(size.rows());
  state.counters["pieces_points_per_second"] = rows * 1e9 / median(pieces_ns);
  state.counters["uniform_points_per_second"] = rows * 1e9 / median(uniform_ns);
  state.counters["ratio"] = median(ratio);
  state.counters["prepare_ms"] = prepare_ms;
  state.counters["degree"] = kind.centripetal ? 3 : kind.degree;
  state.counters["segments"] = static_cast<double>(size.segments);
  state.counters["samples_per_segment"] = size.samples;
  state.counters["points"] = rows;
  report_memory(state, 0.0,
                static_cast<double>(pieces->piece_count() *
                                    static_cast<std::size_t>(pieces->degree() + 1) * 16));
}

}  // namespace

void register_gpu_pieces(const Plan& plan) {
  if (!gpu_started()) return;
  std::vector<Kind> kinds = {{"nurbs3", 3, false, false},
                             {"nurbs3-rational", 3, true, false},
                             {"centripetal", 3, false, true}};
  if (!plan.quick) {
    kinds.push_back({"nurbs2-rational", 2, true, false});
    kinds.push_back({"nurbs5-rational", 5, true, false});
    kinds.push_back({"nurbs7-rational", 7, true, false});
  }
  for (const Kind& kind : kinds) {
    benchmark::RegisterBenchmark(
        run_name("ratio_gpu_pieces_vs_uniform", kind.name, kAnchor).c_str(), bm_pieces, kind,
        kAnchor)
        ->UseManualTime()
        ->Iterations(plan.ratio_iterations)
        ->Unit(benchmark::kMillisecond);
  }
}

}  // namespace vks::bench
