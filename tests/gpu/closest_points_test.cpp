// gpu::ClosestPoints against the CPU reference (vks::closest_points on the double pieces of
// PiecesBound) on every curve kind, open and closed: NURBS of degree 1..7 with weights,
// parameterized Catmull-Rom, uniform cubics through ResidentPieces::bezier, every bundled
// track (tracks/) and every course track (VKS_USC_TRACKS). The derived bound
// (docs/CLOSEST_POINT.md), per query, with E(k, u) the evaluation bound of PiecesBound at a
// float u (its position bound's norm) and eps = 16u (|q| + |p| + d) the float distance's own
// rounding and the query's:
//   d_gpu >= d_cpu - tol_cpu - E(k_gpu, u_gpu) - eps      (the point is C~(u_gpu))
//   d_gpu <= d_cpu + certified + E(k_cpu, u_cpu) + eps     (the search's guarantee)
// and certified <= the tolerance asked for. Ties are not compared by segment: any answer at
// the guaranteed distance is right. The reported point is checked to be piece_evaluate's
// C(u) (within E of the double C(u)) at the reported distance. The worst case is printed as
// a fraction of the bound, for the tree and the brute force.
#include "vkspline/gpu/closest_points.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/geometric.hpp>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "gpu_fixture.hpp"
#include "nurbs_cases.hpp"
#include "pieces_bound.hpp"
#include "vkspline/core/basis.hpp"
#include "vkspline/core/closest_point.hpp"
#include "vkspline/core/error.hpp"
#include "vkspline/core/track.hpp"
#include "vkspline/gpu/resident_curve.hpp"
#include "vkspline/gpu/resident_pieces.hpp"

namespace vks::gpu_test {
namespace {

namespace fs = std::filesystem;
constexpr double kU = 0x1p-24;

// One curve resident at the world origin (so the GPU's frame is the bound's) with its bound.
struct Case {
  std::string label;
  std::unique_ptr<gpu::ResidentCurve> points;
  std::unique_ptr<gpu::ResidentPieces> pieces;
  std::unique_ptr<gpu::CurveSource> source;
  PiecesBound bound;
  std::vector<BezierPiece> reference;  // the bound's double pieces
  bool converged = true;               // see check_case
};

void finish(Case& c) {
  for (std::size_t k = 0; k < c.bound.piece_count(); ++k) {
    c.reference.push_back(BezierPiece{0.0, 1.0, c.bound.piece(k)});
  }
}

Case nurbs_case(gpu::Context& context, const NurbsCurve& curve, bool closed, std::string label) {
  Case c;
  c.label = std::move(label);
  c.converged = c.label.find("1e-3..1e3") == std::string::npos;
  c.pieces = std::make_unique<gpu::ResidentPieces>(
      gpu::ResidentPieces::nurbs(context, curve, closed, Vec3(0.0)));
  c.source = std::make_unique<gpu::CurveSource>(*c.pieces);
  c.bound = PiecesBound::nurbs(curve);
  finish(c);
  return c;
}

Case catmull_rom_case(gpu::Context& context, const std::vector<Vec3>& points, double alpha,
                      bool closed, std::string label) {
  Case c;
  c.label = std::move(label);
  c.points = std::make_unique<gpu::ResidentCurve>(
      context, points, gpu::ResidentOptions{PointRoles::Positions, Vec3(0.0)});
  c.pieces = std::make_unique<gpu::ResidentPieces>(
      gpu::ResidentPieces::catmull_rom(*c.points, alpha, closed));
  c.source = std::make_unique<gpu::CurveSource>(*c.pieces);
  c.bound = PiecesBound::catmull_rom(points, alpha, closed);
  finish(c);
  return c;
}

// A uniform cubic (not Natural): the pass converts it with ResidentPieces::bezier.
Case uniform_case(gpu::Context& context, const std::vector<Vec3>& points, const CurveSpec& spec,
                  std::string label) {
  Case c;
  c.label = std::move(label);
  c.points = std::make_unique<gpu::ResidentCurve>(
      context, points, gpu::ResidentOptions{point_roles(spec.basis), Vec3(0.0)});
  c.source = std::make_unique<gpu::CurveSource>(*c.points, spec);
  c.bound = PiecesBound::bezier(Spline(points, spec));
  finish(c);
  return c;
}

// Every curve of a track file as a case (Natural uniform cubics have no PiecesBound: left out).
std::vector<Case> track_cases(gpu::Context& context, const fs::path& path) {
  std::vector<Case> out;
  const Track track = load_track(path);
  for (const Curve& curve : track.curves) {
    const std::string label = path.filename().string() + " " + curve.name;
    if (const auto* n = curve.as<NurbsParams>()) {
      out.push_back(nurbs_case(context, make_nurbs(curve), n->closed, label + " nurbs"));
    } else if (const auto* cr = curve.as<CatmullRomAlpha>()) {
      out.push_back(catmull_rom_case(context, curve.points, cr->alpha, cr->closed, label + " cr"));
    } else {
      const CurveSpec spec = curve.uniform_spec();
      if (spec.basis == BasisType::Natural) continue;
      out.push_back(uniform_case(context, curve.points, spec,
                                 label + " " + std::string(basis_name(spec.basis))));
      // Every course track also through the B-spline, open and closed.
      for (bool closed : {false, true}) {
        const CurveSpec b{BasisType::BSpline, spec.tension, closed};
        if (point_count_error(b.basis, curve.points.size(), closed)) continue;
        out.push_back(uniform_case(context, curve.points, b,
                                   label + (closed ? " bspline closed" : " bspline open")));
      }
    }
  }
  return out;
}

// Queries around the curve: on it, near it (within its size), far away (100 sizes), and for a
// closed-form check the centre of its box.
std::vector<Vec3> queries_for(const Case& c, std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Vec3 lo(1e300);
  Vec3 hi(-1e300);
  for (const BezierPiece& p : c.reference) {
    for (const Vec4& q : p.points) {
      lo = glm::min(lo, Vec3(q) / q.w);
      hi = glm::max(hi, Vec3(q) / q.w);
    }
  }
  const Vec3 mid = 0.5 * (lo + hi);
  const double size = std::max(glm::length(hi - lo), 1e-3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Vec3> out{mid};
  while (out.size() < count) {
    const std::size_t kind = out.size() % 3;
    if (kind == 0) {
      const std::size_t k = rng() % c.reference.size();
      out.push_back(rational_bezier_derivatives(c.reference[k].points, unit(rng), 0)[0]);
    } else {
      const double scale = kind == 1 ? 0.3 * size : 100.0 * size;
      out.push_back(mid + scale * Vec3(normal(rng), normal(rng), normal(rng)));
    }
  }
  return out;
}

double eval_bound(const PiecesBound& bound, std::size_t k, float u) {
  return glm::length(bound.at_parameter(k, u).position_bound);
}

struct Worst {
  double upper = 0.0;  // (d_gpu - d_cpu) / its bound, worst
  double lower = 0.0;  // (d_cpu - d_gpu) / its bound, worst
  std::size_t queries = 0;
  std::size_t violations = 0;
  std::string first;
  double examined = 0.0;
  double unconverged = 0.0;  // the worst certified / tol where it need not reach tol
  void merge(const Worst& w) {
    unconverged = std::max(unconverged, w.unconverged);
    upper = std::max(upper, w.upper);
    lower = std::max(lower, w.lower);
    queries += w.queries;
    violations += w.violations;
    if (first.empty()) first = w.first;
    examined += w.examined;
  }
};

// converged: the certificate must reach the tolerance asked for (queries within 10 sizes of
// the curve). The rule (docs/CLOSEST_POINT.md, "The guarantee"): with weights spread within a
// piece (1e-3..1e3 here) the second-order bound's R1, R2 carry the weight ratio, the box
// bound alone needs more halvings than the budget allows, and `certified` may be far above
// the tolerance (the worst is printed); there the stated bound is `certified` itself, and the
// distance is still checked against it.
Worst check_case(gpu::ClosestPoints& pass, const Case& c, std::size_t count, std::uint64_t seed,
                 bool use_tree, bool converged = true) {
  const std::vector<Vec3> queries = queries_for(c, count, seed);
  // The tolerance: 1e-4 of the curve's size, well above its float resolution.
  Vec3 lo(1e300);
  Vec3 hi(-1e300);
  for (const BezierPiece& p : c.reference) {
    for (const Vec4& q : p.points) {
      lo = glm::min(lo, Vec3(q) / q.w);
      hi = glm::max(hi, Vec3(q) / q.w);
    }
  }
  const double size = std::max({glm::length(hi - lo), glm::length(hi), glm::length(lo), 1e-3});
  const double tol = 1e-4 * size;
  const double tol_cpu = 1e-12 * size;
  const std::vector<ClosestPoint> cpu =
      closest_points(c.reference, queries, {.tolerance = tol_cpu});
  const std::vector<gpu::GpuClosestResult> gpu =
      pass.find_raw(*c.source, queries, {.tolerance = tol, .use_tree = use_tree});
  Worst w;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const Vec3& q = queries[i];
    const gpu::GpuClosestResult& g = gpu[i];
    const Vec3 p(g.point[0], g.point[1], g.point[2]);
    const double d = g.distance;
    const double eps = 16.0 * kU * (glm::length(q) + glm::length(p) + d);
    const double e_gpu = eval_bound(c.bound, g.segment, g.u);
    const double e_cpu = eval_bound(c.bound, cpu[i].segment, static_cast<float>(cpu[i].u));
    const double upper = cpu[i].distance + g.certified + e_cpu + eps;
    const double lower = cpu[i].distance - tol_cpu - e_gpu - eps;
    const double ubound = g.certified + e_cpu + eps;
    const double lbound = tol_cpu + e_gpu + eps;
    ++w.queries;
    w.examined += g.segments_examined;
    w.upper = std::max(w.upper, (d - cpu[i].distance) / ubound);
    w.lower = std::max(w.lower, (cpu[i].distance - d) / lbound);
    // The point is C~(u): within E of the double curve there, and at the reported distance.
    const Vec3 at = rational_bezier_derivatives(c.reference[g.segment].points, g.u, 0)[0];
    const bool point_ok = g.segment < c.reference.size() && glm::length(at - p) <= e_gpu &&
                          std::abs(glm::length(p - q) - d) <= eps;
    const bool near = d <= 10.0 * size;
    const bool certified_ok = !converged || !near || g.certified <= tol * (1 + 1e-6);
    if (!converged && near) w.unconverged = std::max(w.unconverged, g.certified / tol);
    const bool ok = d <= upper && d >= lower && certified_ok && point_ok;
    if (!ok) {
      if (w.violations == 0) {
        char text[512];
        std::snprintf(text, sizeof text,
                      "%s query %zu (%g %g %g): gpu d %.9g seg %u u %.9g certified %g; cpu d %.9g "
                      "seg %zu u %.9g; bounds [%g, %g], point off %g (E %g)",
                      c.label.c_str(), i, q.x, q.y, q.z, d, g.segment, g.u, g.certified,
                      cpu[i].distance, cpu[i].segment, cpu[i].u, lower, upper, glm::length(at - p),
                      e_gpu);
        w.first = text;
      }
      ++w.violations;
    }
  }
  return w;
}

class ClosestPointsTest : public GpuTest {};

void report(const char* what, const Worst& tree, const Worst& brute) {
  std::printf(
      "[ measured ] %s: %zu queries; worst d_gpu - d_cpu %.3f of its upper bound, d_cpu - d_gpu "
      "%.3f of its lower bound; segments examined per query: tree %.2f, brute force %.2f\n",
      what, tree.queries, std::max(tree.upper, brute.upper), std::max(tree.lower, brute.lower),
      tree.examined / static_cast<double>(std::max<std::size_t>(tree.queries, 1)),
      brute.examined / static_cast<double>(std::max<std::size_t>(brute.queries, 1)));
}

TEST_F(ClosestPointsTest, every_curve_kind_within_the_derived_bound) {
  gpu::ClosestPoints pass(context());
  Worst tree;
  Worst brute;
  std::uint64_t seed = 1500;
  std::vector<Case> cases;
  for (int degree = 1; degree <= kMaxNurbsDegree; ++degree) {
    for (Knots kind : {Knots::Clamped, Knots::Periodic}) {
      const Weights weights = degree % 2 == 0 ? Weights::Mild : Weights::Extreme;
      const NurbsCase nc =
          make_case(degree, kind, weights, 10 + static_cast<std::size_t>(degree), seed++);
      cases.push_back(nurbs_case(context(), nc.curve, nc.closed, nc.label));
    }
  }
  std::mt19937_64 rng(seed);
  std::vector<Vec3> points;
  for (int i = 0; i < 13; ++i) {
    points.emplace_back(random_float(rng, -10, 10), random_float(rng, -10, 10),
                        random_float(rng, -10, 10));
  }
  for (bool closed : {false, true}) {
    cases.push_back(catmull_rom_case(context(), points, 0.5, closed, "centripetal"));
    cases.push_back(catmull_rom_case(context(), points, 1.0, closed, "chordal"));
    cases.push_back(uniform_case(context(), points, {BasisType::BSpline, 0.5, closed}, "bspline"));
    cases.push_back(
        uniform_case(context(), points, {BasisType::CatmullRom, 0.5, closed}, "catmull-rom"));
  }
  for (const Case& c : cases) {
    tree.merge(check_case(pass, c, 48, seed, true, c.converged));
    brute.merge(check_case(pass, c, 48, seed++, false, c.converged));
  }
  EXPECT_EQ(tree.violations, 0u) << tree.first;
  EXPECT_EQ(brute.violations, 0u) << brute.first;
  report("synthetic curves", tree, brute);
  std::printf("[ measured ] weights 1e-3..1e3, queries within 10 sizes: worst certified %.3g tol\n",
              std::max(tree.unconverged, brute.unconverged));
}

TEST_F(ClosestPointsTest, every_bundled_and_course_track_within_the_derived_bound) {
  gpu::ClosestPoints pass(context());
  Worst tree;
  Worst brute;
  std::size_t files = 0;
  std::uint64_t seed = 77;
  std::vector<fs::path> paths;
  for (const auto& entry : fs::directory_iterator(fs::path(VKS_SOURCE_DIR) / "tracks")) {
    if (entry.path().extension() == ".json" || entry.path().extension() == ".sp") {
      paths.push_back(entry.path());
    }
  }
  const fs::path usc = fs::path(VKS_USC_TRACKS) / "splines";
  if (fs::is_directory(usc)) {
    for (const auto& entry : fs::directory_iterator(usc)) {
      if (entry.path().extension() == ".sp") paths.push_back(entry.path());
    }
  } else if (running_in_ci()) {
    FAIL() << "CI=true and no course tracks at " << usc;
  }
  std::sort(paths.begin(), paths.end());
  for (const fs::path& path : paths) {
    ++files;
    for (const Case& c : track_cases(context(), path)) {
      tree.merge(check_case(pass, c, 24, seed, true));
      brute.merge(check_case(pass, c, 24, seed++, false));
    }
  }
  EXPECT_GE(files, 2u);
  EXPECT_EQ(tree.violations, 0u) << tree.first;
  EXPECT_EQ(brute.violations, 0u) << brute.first;
  report("bundled and course tracks", tree, brute);
}

TEST_F(ClosestPointsTest, circle_centre_and_off_plane_closed_form) {
  // The bundled NURBS circle (unit, about the origin in z = 0) against
  // sqrt(dz^2 + (rho - r)^2), within the bound above with the CPU replaced by the closed form.
  // The centre is the worst case: every point is nearest, so nothing is pruned until the
  // lower bounds come within the tolerance of 1 everywhere. A float lower bound cannot come
  // closer than its rounding terms (docs/CLOSEST_POINT.md): for this rational quadratic (X = 1)
  // the slack 2 delta = 2 (2 gamma_12 + 5u) X ~ 58u, the box distance's 8u (|q| + X) and, for
  // the second-order bound, e_d |r| ~ sqrt3 (8p^2 + 18p) u ~ 118u and 2 e_r: about 1.2e-5 in
  // all, above 1e-5 = 168u. So the certificate is asked to reach tol = 1e-4 (certified <= tol),
  // and at 1e-5, below that floor, only to hold (the distance within it) and to stay within
  // tol + that floor; the measured certificates are printed.
  const fs::path path = fs::path(VKS_SOURCE_DIR) / "tracks" / "nurbs_circle.json";
  std::vector<Case> cases = track_cases(context(), path);
  ASSERT_FALSE(cases.empty());
  const Case& c = cases[0];
  std::vector<Vec3> queries{Vec3(0.0),     Vec3(0, 0, 2),    Vec3(0.25, -0.5, 0),
                            Vec3(3, 4, 0), Vec3(-2, 1, 1.5), Vec3(0.6, 0.8, -0.001)};
  gpu::ClosestPoints pass(context());
  const std::vector<ClosestPoint> cpu = closest_points(c.reference, queries, {.tolerance = 1e-12});
  double worst = 0.0;
  for (const double tol : {1e-4, 1e-5}) {
    const std::vector<gpu::GpuClosestResult> gpu =
        pass.find_raw(*c.source, queries, {.tolerance = tol});
    double worst_certified = 0.0;
    for (std::size_t i = 0; i < queries.size(); ++i) {
      const Vec3& q = queries[i];
      const double exact = closest_point_on_circle(Vec3(0.0), Vec3(0, 0, 1), 1.0, q).distance;
      EXPECT_NEAR(cpu[i].distance, exact, 1e-11) << i;
      const gpu::GpuClosestResult& g = gpu[i];
      const Vec3 p(g.point[0], g.point[1], g.point[2]);
      const double eps = 16.0 * kU * (glm::length(q) + glm::length(p) + g.distance);
      const double e_gpu = eval_bound(c.bound, g.segment, g.u);
      const double e_cpu = eval_bound(c.bound, cpu[i].segment, static_cast<float>(cpu[i].u));
      EXPECT_LE(g.distance, exact + g.certified + e_cpu + eps) << i;
      EXPECT_GE(g.distance, exact - e_gpu - eps) << i;
      // The floor of the comment above, per query: 58u + 8u (|q| + 1) + 118u + 2 (13u + 2u |q|).
      const double q_inf = std::max({std::abs(q.x), std::abs(q.y), std::abs(q.z)});
      const double floor = (58.0 + 8.0 * (q_inf + 1.0) + 118.0 + 2.0 * (13.0 + 2.0 * q_inf)) * kU;
      EXPECT_LE(g.certified, tol < floor ? tol + floor : tol) << i << " tol " << tol;
      worst_certified = std::max(worst_certified, static_cast<double>(g.certified));
      worst = std::max(worst, std::abs(g.distance - exact) / (g.certified + e_cpu + e_gpu + eps));
    }
    std::printf("[ measured ] NURBS circle, tolerance %g: worst certified %.3g\n", tol,
                worst_certified);
  }
  std::printf("[ measured ] NURBS circle: worst |d_gpu - closed form| %.3f of its bound\n", worst);
}

TEST_F(ClosestPointsTest, budget_exhausted_is_accounted_for) {
  // 9000 segments around the unit circle, then a short way in towards radius 0.5 at the end
  // of the curve, queried at (and just above) the centre: every segment of the circle ties at
  // distance ~1 and its box contains no help (the boxes of the top tree levels all hold the
  // centre), so the walk and the brute force both spend the query's budget
  // (VKS_CLOSEST_STEP_BUDGET) on the circle before they reach the true nearest part. The answer
  // must then say so: certified covers the gap (d <= d* + certified + E); at least one query of
  // each mode must be such a case.
  std::vector<Vec3> points;
  const int n = 9000;
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * 3.14159265358979 * i / n;
    points.emplace_back(std::cos(t), std::sin(t), 0.0);
  }
  for (int i = 1; i <= 8; ++i) points.emplace_back(1.0 - 0.0625 * i, 0.0, 0.0);
  const Case c = catmull_rom_case(context(), points, 0.5, false, "circle then inward");
  const std::vector<Vec3> queries{Vec3(0.0), Vec3(0.0, 0.0, 0.1)};
  const std::vector<ClosestPoint> cpu = closest_points(c.reference, queries, {.tolerance = 1e-12});
  gpu::ClosestPoints pass(context());
  const double tol = 1e-4;
  for (const bool use_tree : {true, false}) {
    // One pass of lavapipe's budget (on every device), no resumption.
    const std::vector<gpu::GpuClosestResult> gpu =
        pass.find_raw(*c.source, queries,
                      {.tolerance = tol,
                       .use_tree = use_tree,
                       .max_passes = 1,
                       .step_limit = VKS_CLOSEST_STEP_BUDGET});
    std::size_t ran_out = 0;
    for (std::size_t i = 0; i < queries.size(); ++i) {
      const gpu::GpuClosestResult& g = gpu[i];
      const Vec3 p(g.point[0], g.point[1], g.point[2]);
      const double eps = 16.0 * kU * (glm::length(queries[i]) + glm::length(p) + g.distance);
      const double e_cpu = eval_bound(c.bound, cpu[i].segment, static_cast<float>(cpu[i].u));
      EXPECT_LE(g.distance, cpu[i].distance + g.certified + e_cpu + eps)
          << i << " tree " << use_tree << " d " << g.distance << " certified " << g.certified;
      if (g.certified > tol) {
        ++ran_out;
        EXPECT_EQ(g.status, VKS_CLOSEST_UNFINISHED) << i << " tree " << use_tree;
      }
      std::printf("[ measured ] budget run out (%s): d %.6g, d* %.6g, certified %.6g\n",
                  use_tree ? "tree" : "brute force", g.distance, cpu[i].distance, g.certified);
    }
    EXPECT_GE(ran_out, 1u) << "the budget was meant to run out (tree " << use_tree << ")";
  }
}

// The resumption: a first pass that cannot finish (a dense helix, queries up to 30 radii off
// it that tie with many segments, a budget of 64 steps a pass), then further passes resuming
// the saved searches. Every query must end certified to the tolerance (the curve's
// coordinates are small, so no float floor is in the way) and agree with the CPU reference
// within the guarantee both ways; without the resumption the certificates stay above the
// tolerance.
TEST_F(ClosestPointsTest, resumption_finishes_every_query_to_its_tolerance) {
  std::vector<Vec3> points;
  for (int i = 0; i < 400; ++i) {
    const double t = 0.25 * i;
    points.emplace_back(std::cos(t), std::sin(t), 0.01 * t);
  }
  const Case c = catmull_rom_case(context(), points, 0.5, false, "dense helix");
  std::vector<Vec3> queries;
  for (int i = 0; i < 48; ++i) {
    const double r = i % 3 == 0 ? 0.0 : i % 3 == 1 ? 3.0 : 30.0;
    const double t = 0.37 * i;
    queries.emplace_back(r * std::cos(1.3 * t), r * std::sin(0.7 * t), 0.5 + 0.02 * i);
  }
  const std::vector<ClosestPoint> cpu = closest_points(c.reference, queries, {.tolerance = 1e-12});
  gpu::ClosestPoints pass(context());
  const double tol = 1e-4;
  const double tol_f = static_cast<float>(tol);
  for (const bool use_tree : {true, false}) {
    const gpu::ClosestPointsOptions one{
        .tolerance = tol, .use_tree = use_tree, .max_passes = 1, .step_limit = 64};
    std::size_t first_unfinished = 0;
    for (const gpu::GpuClosestResult& g : pass.find_raw(*c.source, queries, one)) {
      if (g.status == VKS_CLOSEST_UNFINISHED) ++first_unfinished;
    }
    EXPECT_GE(first_unfinished, queries.size() / 2) << "the first pass was meant not to finish";
    gpu::ClosestPointsOptions resumed = one;
    resumed.max_passes = 1000;
    const std::vector<gpu::GpuClosestResult> gpu = pass.find_raw(*c.source, queries, resumed);
    std::uint32_t most_passes = 0;
    for (std::size_t i = 0; i < queries.size(); ++i) {
      const gpu::GpuClosestResult& g = gpu[i];
      const Vec3 p(g.point[0], g.point[1], g.point[2]);
      const double eps = 16.0 * kU * (glm::length(queries[i]) + glm::length(p) + g.distance);
      const double e_cpu = eval_bound(c.bound, cpu[i].segment, static_cast<float>(cpu[i].u));
      const double e_gpu = eval_bound(c.bound, g.segment, g.u);
      EXPECT_EQ(g.status, VKS_CLOSEST_CERTIFIED) << i << " tree " << use_tree;
      EXPECT_LE(g.certified, tol_f) << i << " tree " << use_tree;
      EXPECT_LE(g.distance, cpu[i].distance + tol_f + e_cpu + eps) << i << " tree " << use_tree;
      EXPECT_GE(g.distance, cpu[i].distance - 1e-12 - e_gpu - eps) << i << " tree " << use_tree;
      most_passes = std::max(most_passes, g.passes);
    }
    std::printf(
        "[ measured ] resumption (%s, 64 steps a pass): %zu of %zu queries unfinished "
        "after the first pass; the most passes %u\n",
        use_tree ? "tree" : "brute force", first_unfinished, queries.size(), most_passes);
    EXPECT_GT(most_passes, 1u);
  }
}

TEST_F(ClosestPointsTest, bad_input_throws) {
  const fs::path path = fs::path(VKS_SOURCE_DIR) / "tracks" / "nurbs_circle.json";
  std::vector<Case> cases = track_cases(context(), path);
  gpu::ClosestPoints pass(context());
  const std::vector<Vec3> q{Vec3(0.0)};
  EXPECT_THROW(pass.find_raw(*cases[0].source, q, {.tolerance = 0.0}), Error);
  const std::vector<Vec3> bad{Vec3(NAN, 0, 0)};
  EXPECT_THROW(pass.find_raw(*cases[0].source, bad), Error);
  EXPECT_TRUE(pass.find_raw(*cases[0].source, {}).empty());
}

}  // namespace
}  // namespace vks::gpu_test
