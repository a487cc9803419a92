// Interpolation properties: the interpolating bases pass through their points.
//
// GIVEN seeded random point sets (several sizes, scales and an offset far from the origin),
// WHEN a Catmull-Rom (several tensions), Hermite or natural curve is built from them, open
// and closed, THEN every segment starts and ends on the points the contract names, both in
// the reference evaluator (de Casteljau on Spline::bezier) and in the basis-matrix form
// U . B . G that the GPU evaluates.
//
// Tolerances. Let M be the largest coordinate magnitude of the data a route reads (points,
// tangents, Bezier points). de Casteljau does three levels of convex combinations, each
// adding at most ~2 eps M, on Bezier points that are themselves a few operations away from
// the data: position error <= ~10 eps M, first derivative 3 (q1 - q0) <= ~40 eps M. The
// matrix form sums 4 products per power coefficient and Horner-evaluates 4 coefficients:
// error <= ~10 eps sum_ij |B_ij| |G_j|. Every bound below is that estimate with a factor
// of about 2 to 3 of margin, never a free constant.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "property_support.hpp"
#include "vkspline/core/basis.hpp"
#include "vkspline/core/conversion.hpp"
#include "vkspline/core/reference.hpp"
#include "vkspline/core/spline.hpp"

namespace vks::test {
namespace {

std::vector<Scenario> scenarios() {
  std::vector<Scenario> out;
  std::uint32_t seed = 1001;
  for (std::size_t want : {2u, 4u, 5u, 9u, 24u}) {
    for (double scale : {1e-3, 1.0, 1e3, 1e6}) out.push_back({seed++, want, scale, Vec3(0.0)});
  }
  // Far from the origin: the curve spans ~2 but sits at 1e4.
  out.push_back({seed++, 12, 1.0, Vec3(1e4, -2e4, 3e4)});
  return out;
}

// The points of one curve of the sweep every test here runs: each scenario, open then closed,
// at the scenario's valid point count for the basis.
struct PointSet {
  bool closed;
  double scale;
  std::vector<Vec3> pts;
};

std::vector<PointSet> point_sets(BasisType basis) {
  std::vector<PointSet> out;
  for (const Scenario& sc : scenarios()) {
    for (bool closed : {false, true}) {
      const std::size_t n = valid_count(basis, closed, sc.want);
      out.push_back({closed, sc.scale, random_points(sc.seed, n, sc.scale, sc.offset)});
    }
  }
  return out;
}

constexpr double kTensions[] = {0.0, 0.25, 0.5, 1.0, 2.0, -0.5};

// The Catmull-Rom sweep: every Catmull-Rom point set at every tension s of kTensions.
struct TensionedSet {
  bool closed;
  double scale;
  double s;
  std::vector<Vec3> pts;
};

std::vector<TensionedSet> catmull_rom_sets() {
  std::vector<TensionedSet> out;
  for (const auto& [closed, scale, pts] : point_sets(BasisType::CatmullRom)) {
    for (double s : kTensions) out.push_back({closed, scale, s, pts});
  }
  return out;
}

}  // namespace

// GIVEN random points, WHEN a Catmull-Rom curve of any tension is evaluated by the
// reference, THEN segment k starts at p_k+1 and ends at p_k+2 (indices mod n when closed).
TEST(Interpolation, catmull_rom_reference_passes_through_its_points) {
  Tally tally;
  for (const auto& [closed, scale, s, pts] : catmull_rom_sets()) {
    const std::size_t n = pts.size();
    const vks::Spline spline(pts, {BasisType::CatmullRom, s, closed});
    const vks::ReferenceEvaluator ref(spline);
    ASSERT_EQ(ref.segment_count(), closed ? n : n - 3);
    const double tol = 32.0 * kEps * reference_magnitude(ref);
    const std::string what = label(BasisType::CatmullRom, closed, n, scale, s);
    for (std::size_t k = 0; k < ref.segment_count(); ++k) {
      check_near(tally, ref.at(k, 0.0).position, pts[(k + 1) % n], tol,
                 what + " seg " + std::to_string(k) + " u=0");
      check_near(tally, ref.at(k, 1.0).position, pts[(k + 2) % n], tol,
                 what + " seg " + std::to_string(k) + " u=1");
    }
  }
  tally.finish();
}

// GIVEN random points, WHEN a Catmull-Rom curve is evaluated in its basis-matrix form
// U . B(s) . G (what the GPU runs), THEN it too starts at p_k+1 and ends at p_k+2.
TEST(Interpolation, catmull_rom_matrix_form_passes_through_its_points) {
  Tally tally;
  for (const auto& [closed, scale, s, pts] : catmull_rom_sets()) {
    const std::size_t n = pts.size();
    const vks::Spline spline(pts, {BasisType::CatmullRom, s, closed});
    const glm::dmat4 b = vks::basis_matrix(BasisType::CatmullRom, s);
    const std::string what = label(BasisType::CatmullRom, closed, n, scale, s);
    for (std::size_t k = 0; k < spline.segment_count(); ++k) {
      const Segment g = spline.geometry(k);
      const double tol = 32.0 * kEps * matrix_magnitude(b, g);
      check_near(tally, vks::evaluate_matrix_form(b, g, 0.0).position, pts[(k + 1) % n], tol,
                 what + " seg " + std::to_string(k) + " u=0");
      check_near(tally, vks::evaluate_matrix_form(b, g, 1.0).position, pts[(k + 2) % n], tol,
                 what + " seg " + std::to_string(k) + " u=1");
    }
  }
  tally.finish();
}

// GIVEN random points, WHEN a Catmull-Rom curve with tension s is evaluated, THEN its
// tangent at p_i is s (p_i+1 - p_i-1): at both ends of every segment, in both routes.
TEST(Interpolation, catmull_rom_tangent_is_tension_times_neighbour_chord) {
  Tally tally;
  for (const auto& [closed, scale, s, pts] : catmull_rom_sets()) {
    const std::size_t n = pts.size();
    const vks::Spline spline(pts, {BasisType::CatmullRom, s, closed});
    const vks::ReferenceEvaluator ref(spline);
    const glm::dmat4 b = vks::basis_matrix(BasisType::CatmullRom, s);
    const std::string what = label(BasisType::CatmullRom, closed, n, scale, s);
    for (std::size_t k = 0; k < ref.segment_count(); ++k) {
      const Vec3& p0 = pts[k % n];
      const Vec3& p1 = pts[(k + 1) % n];
      const Vec3& p2 = pts[(k + 2) % n];
      const Vec3& p3 = pts[(k + 3) % n];
      const Vec3 t1 = s * (p2 - p0);
      const Vec3 t2 = s * (p3 - p1);
      // d1 = 3 (b1 - b0): cancellation of Bezier points of magnitude Mb.
      const double tol_ref = 64.0 * kEps * std::max(reference_magnitude(ref), max_abs(t1));
      check_near(tally, ref.at(k, 0.0).d1, t1, tol_ref,
                 what + " ref d1 u=0 seg " + std::to_string(k));
      check_near(tally, ref.at(k, 1.0).d1, t2, tol_ref,
                 what + " ref d1 u=1 seg " + std::to_string(k));
      const Segment g = spline.geometry(k);
      const double tol_mat = 64.0 * kEps * matrix_magnitude(b, g);
      check_near(tally, vks::evaluate_matrix_form(b, g, 0.0).d1, t1, tol_mat,
                 what + " matrix d1 u=0 seg " + std::to_string(k));
      check_near(tally, vks::evaluate_matrix_form(b, g, 1.0).d1, t2, tol_mat,
                 what + " matrix d1 u=1 seg " + std::to_string(k));
    }
  }
  tally.finish();
}

// GIVEN random positions and tangents p0, t0, p1, t1, ..., WHEN a Hermite curve is built,
// THEN segment k runs from p_k to p_k+1 with p'(0) = t_k and p'(1) = t_k+1; a closed curve's
// last segment ends at p_0 with tangent t_0. Both routes.
TEST(Interpolation, hermite_passes_through_positions_with_given_tangents) {
  Tally tally;
  for (const auto& [closed, scale, pts] : point_sets(BasisType::Hermite)) {
    const std::size_t n = pts.size();
    const std::size_t m = n / 2;
    const vks::Spline spline(pts, {BasisType::Hermite, 0.5, closed});
    const vks::ReferenceEvaluator ref(spline);
    ASSERT_EQ(ref.segment_count(), closed ? m : m - 1);
    const glm::dmat4 b = vks::basis_matrix(BasisType::Hermite);
    const double tol_ref = 64.0 * kEps * std::max(reference_magnitude(ref), max_abs_of(pts));
    const std::string what = label(BasisType::Hermite, closed, n, scale, 0.0);
    // A reference, not the structured binding itself: lambdas may capture bindings only
    // since C++20, and Clang before 16 refuses.
    const std::vector<Vec3>& points = pts;
    auto pos = [&points, n](std::size_t i) { return points[(2 * i) % n]; };
    auto tan = [&points, n](std::size_t i) { return points[(2 * i + 1) % n]; };
    for (std::size_t k = 0; k < ref.segment_count(); ++k) {
      const std::string seg = what + " seg " + std::to_string(k);
      const vks::CurvePoint a = ref.at(k, 0.0), e = ref.at(k, 1.0);
      check_near(tally, a.position, pos(k), tol_ref, seg + " ref p(0)");
      check_near(tally, e.position, pos(k + 1), tol_ref, seg + " ref p(1)");
      check_near(tally, a.d1, tan(k), tol_ref, seg + " ref p'(0)");
      check_near(tally, e.d1, tan(k + 1), tol_ref, seg + " ref p'(1)");
      const Segment g = spline.geometry(k);
      const double tol_mat = 64.0 * kEps * matrix_magnitude(b, g);
      const vks::CurvePoint ma = vks::evaluate_matrix_form(b, g, 0.0);
      const vks::CurvePoint me = vks::evaluate_matrix_form(b, g, 1.0);
      check_near(tally, ma.position, pos(k), tol_mat, seg + " matrix p(0)");
      check_near(tally, me.position, pos(k + 1), tol_mat, seg + " matrix p(1)");
      check_near(tally, ma.d1, tan(k), tol_mat, seg + " matrix p'(0)");
      check_near(tally, me.d1, tan(k + 1), tol_mat, seg + " matrix p'(1)");
    }
    if (closed) {
      check_near(tally, ref.at(ref.segment_count() - 1, 1.0).position, pts[0], tol_ref,
                 what + " closing segment ends at p_0");
    }
  }
  tally.finish();
}

// GIVEN random points, WHEN a natural spline is built, THEN segment k starts at p_k and ends
// at p_k+1; the open curve's last segment ends at p_n-1, the closed one's at p_0. Both routes.
TEST(Interpolation, natural_spline_passes_through_every_point) {
  Tally tally;
  for (const auto& [closed, scale, pts] : point_sets(BasisType::Natural)) {
    const std::size_t n = pts.size();
    const vks::Spline spline(pts, {BasisType::Natural, 0.5, closed});
    const vks::ReferenceEvaluator ref(spline);
    ASSERT_EQ(ref.segment_count(), closed ? n : n - 1);
    ASSERT_EQ(spline.natural_tangents().size(), n);
    const glm::dmat4 b = vks::basis_matrix(BasisType::Natural);
    const double tol_ref = 32.0 * kEps * reference_magnitude(ref);
    const std::string what = label(BasisType::Natural, closed, n, scale, 0.0);
    for (std::size_t k = 0; k < ref.segment_count(); ++k) {
      const std::string seg = what + " seg " + std::to_string(k);
      check_near(tally, ref.at(k, 0.0).position, pts[k], tol_ref, seg + " ref u=0");
      check_near(tally, ref.at(k, 1.0).position, pts[(k + 1) % n], tol_ref, seg + " ref u=1");
      // The reference's tangent at u=0 is the solved tangent D_k.
      check_near(tally, ref.at(k, 0.0).d1, spline.natural_tangents()[k],
                 64.0 * kEps * reference_magnitude(ref), seg + " ref p'(0) = D_k");
      const Segment g = spline.geometry(k);
      const double tol_mat = 32.0 * kEps * matrix_magnitude(b, g);
      check_near(tally, vks::evaluate_matrix_form(b, g, 0.0).position, pts[k], tol_mat,
                 seg + " matrix u=0");
      check_near(tally, vks::evaluate_matrix_form(b, g, 1.0).position, pts[(k + 1) % n], tol_mat,
                 seg + " matrix u=1");
    }
    const Vec3 last_end = ref.at(ref.segment_count() - 1, 1.0).position;
    check_near(tally, last_end, closed ? pts[0] : pts[n - 1], tol_ref, what + " last segment end");
  }
  tally.finish();
}

// GIVEN random Bezier control points, THEN segment k starts at point 3k and ends at 3k+3
// (a closed curve's last segment ends at point 0): the Bezier end points are interpolated.
TEST(Interpolation, bezier_passes_through_its_end_points) {
  Tally tally;
  for (const auto& [closed, scale, pts] : point_sets(BasisType::Bezier)) {
    const std::size_t n = pts.size();
    const vks::Spline spline(pts, {BasisType::Bezier, 0.5, closed});
    const vks::ReferenceEvaluator ref(spline);
    ASSERT_EQ(ref.segment_count(), closed ? n / 3 : (n - 1) / 3);
    const glm::dmat4 b = vks::basis_matrix(BasisType::Bezier);
    const double tol_ref = 32.0 * kEps * max_abs_of(pts);
    const std::string what = label(BasisType::Bezier, closed, n, scale, 0.0);
    for (std::size_t k = 0; k < ref.segment_count(); ++k) {
      const std::string seg = what + " seg " + std::to_string(k);
      check_near(tally, ref.at(k, 0.0).position, pts[3 * k], tol_ref, seg + " ref u=0");
      check_near(tally, ref.at(k, 1.0).position, pts[(3 * k + 3) % n], tol_ref, seg + " ref u=1");
      const Segment g = spline.geometry(k);
      const double tol_mat = 32.0 * kEps * matrix_magnitude(b, g);
      check_near(tally, vks::evaluate_matrix_form(b, g, 0.0).position, pts[3 * k], tol_mat,
                 seg + " matrix u=0");
      check_near(tally, vks::evaluate_matrix_form(b, g, 1.0).position, pts[(3 * k + 3) % n],
                 tol_mat, seg + " matrix u=1");
    }
  }
  tally.finish();
}

}  // namespace vks::test
