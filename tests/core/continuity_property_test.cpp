// Continuity properties: how smoothly the segments of each basis join, measured directly from
// the reference evaluator and as reported by analyze_continuity.
//
// GIVEN seeded random point sets, open and closed, THEN
//  - Catmull-Rom (any tension), natural, B-spline and Hermite curves are C1 at every joint
//    (the closing joint included);
//  - natural and B-spline curves are C2 there; the open natural spline has p'' = 0 at both
//    ends;
//  - analyze_continuity reports order 2 for natural / B-spline, 1 for Catmull-Rom / Hermite
//    on generic data, and tells a C1 Bezier joint from a merely G1 one, from a broken
//    (C0, kinked) one.
//
// Tolerances. The reference computes d1 = 3 (q1 - q0) and d2 = 6 (a2 - 2 a1 + a0) from
// Bezier points of magnitude Mb, each within a few eps Mb of exact: d1 error <= ~40 eps Mb,
// d2 error <= ~80 eps Mb per side. A jump compares two sides, so the bounds below are
// 128 eps Mb (C0, C1) and 256 eps Mb (C2). Natural tangents come from a diagonally dominant
// solve (condition number <= 3), which adds a few eps times the tangent magnitude; Mb covers
// it because the Bezier points contain D/3.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "property_support.hpp"
#include "vkspline/core/basis.hpp"
#include "vkspline/core/continuity.hpp"
#include "vkspline/core/reference.hpp"
#include "vkspline/core/spline.hpp"

namespace vks::test {
namespace {

std::vector<Scenario> scenarios() {
  std::vector<Scenario> out;
  std::uint32_t seed = 4001;
  for (std::size_t want : {3u, 4u, 6u, 11u, 30u}) {
    for (double scale : {1e-3, 1.0, 1e5}) out.push_back({seed++, want, scale, Vec3(0.0)});
  }
  out.push_back({seed++, 9, 1.0, Vec3(-500.0, 250.0, 1000.0)});
  return out;
}

struct Case {
  BasisType basis;
  double tension;
  int order;  // the order the type promises
};

// The types with a promised smoothness; Catmull-Rom at several tensions.
const Case kSmoothCases[] = {
    {BasisType::CatmullRom, 0.5, 1}, {BasisType::CatmullRom, 0.2, 1},
    {BasisType::CatmullRom, 1.5, 1}, {BasisType::Hermite, 0.5, 1},
    {BasisType::Natural, 0.5, 2},    {BasisType::BSpline, 0.5, 2},
};

// Measures each joint (interior, plus closing when closed) and checks the jumps of order
// <= `order` against the derived bounds.
void check_joints(Tally& tally, const vks::Spline& spline, int order, const std::string& what) {
  const vks::ReferenceEvaluator ref(spline);
  const std::size_t segs = ref.segment_count();
  const std::size_t joints = spline.spec().closed ? segs : segs - 1;
  const double mb = reference_magnitude(ref);
  const double tol[3] = {128.0 * kEps * mb, 128.0 * kEps * mb, 256.0 * kEps * mb};
  for (std::size_t j = 0; j < joints; ++j) {
    const vks::CurvePoint a = ref.at(j, 1.0);
    const vks::CurvePoint b = ref.at((j + 1) % segs, 0.0);
    const Vec3 jumps[3] = {a.position - b.position, a.d1 - b.d1, a.d2 - b.d2};
    for (int c = 0; c <= order; ++c) {
      const double jump = max_abs(jumps[c]);
      tally.check(jump <= tol[c], [&] {
        std::ostringstream out;
        out << what << ": C" << c << " jump " << jump << " at joint " << j << "/" << (j + 1) % segs
            << " > tol " << tol[c];
        return out.str();
      });
    }
  }
}

}  // namespace

// GIVEN random points, WHEN a Catmull-Rom, Hermite, natural or B-spline curve is built,
// THEN position and first derivative agree at every joint, the closing one included.
TEST(Continuity, c1_types_have_matching_first_derivatives_at_every_joint) {
  Tally tally;
  for (const Scenario& sc : scenarios()) {
    for (bool closed : {false, true}) {
      for (const Case& c : kSmoothCases) {
        const std::size_t n = valid_count(c.basis, closed, sc.want);
        const vks::Spline spline(random_points(sc.seed, n, sc.scale, sc.offset),
                                 {c.basis, c.tension, closed});
        check_joints(tally, spline, 1, label(c.basis, closed, n, sc.scale, c.tension));
      }
    }
  }
  tally.finish();
}

// GIVEN random points, WHEN a natural spline or a B-spline is built, THEN the second
// derivatives also agree at every joint: the curve is C2 (closed: at the closing joint too).
TEST(Continuity, natural_and_bspline_are_c2_at_every_joint) {
  Tally tally;
  for (const Scenario& sc : scenarios()) {
    for (bool closed : {false, true}) {
      for (BasisType basis : {BasisType::Natural, BasisType::BSpline}) {
        const std::size_t n = valid_count(basis, closed, sc.want);
        const vks::Spline spline(random_points(sc.seed, n, sc.scale, sc.offset),
                                 {basis, 0.5, closed});
        check_joints(tally, spline, 2, label(basis, closed, n, sc.scale, 0.5));
      }
    }
  }
  tally.finish();
}

// GIVEN a closed natural spline, THEN the joint from the last segment back to segment 0 is
// C2 as well: the periodic system, not the open one, was solved.
TEST(Continuity, closed_natural_spline_is_c2_at_the_closing_joint) {
  for (std::size_t n : {3u, 4u, 5u, 8u, 25u}) {
    const auto pts =
        random_points(static_cast<std::uint32_t>(5000 + n), n, 3.0, Vec3(1.0, 2.0, 3.0));
    const vks::Spline spline(pts, {BasisType::Natural, 0.5, true});
    const vks::ReferenceEvaluator ref(spline);
    ASSERT_EQ(ref.segment_count(), n);
    const double mb = reference_magnitude(ref);
    const vks::CurvePoint a = ref.at(n - 1, 1.0), b = ref.at(0, 0.0);
    EXPECT_LE(max_abs(a.position - b.position), 128.0 * kEps * mb) << "n=" << n;
    EXPECT_LE(max_abs(a.d1 - b.d1), 128.0 * kEps * mb)
        << "n=" << n << " d1 " << str(a.d1) << " vs " << str(b.d1);
    EXPECT_LE(max_abs(a.d2 - b.d2), 256.0 * kEps * mb)
        << "n=" << n << " d2 " << str(a.d2) << " vs " << str(b.d2);
  }
}

// GIVEN an open natural spline, THEN p'' = 0 at both ends (the natural end conditions), while
// the interior joints carry a generically non-zero second derivative.
TEST(Continuity, open_natural_spline_has_zero_second_derivative_at_both_ends) {
  Tally tally;
  for (const Scenario& sc : scenarios()) {
    const std::size_t n = valid_count(BasisType::Natural, false, sc.want);
    const vks::Spline spline(random_points(sc.seed, n, sc.scale, sc.offset),
                             {BasisType::Natural, 0.5, false});
    const vks::ReferenceEvaluator ref(spline);
    // d2 = 6 (b0 - 2 b1 + b2): three Bezier points, each within a few eps Mb, plus the solve.
    const double tol = 256.0 * kEps * reference_magnitude(ref);
    const Vec3 start = ref.at(0, 0.0).d2;
    const Vec3 end = ref.at(ref.segment_count() - 1, 1.0).d2;
    const std::string what = label(BasisType::Natural, false, n, sc.scale, 0.0);
    tally.check(max_abs(start) <= tol, [&] { return what + " p''(start) = " + str(start); });
    tally.check(max_abs(end) <= tol, [&] { return what + " p''(end) = " + str(end); });
  }
  tally.finish();
  // Two points: the natural spline is the straight segment, traversed at constant speed.
  const vks::Spline line({{1, 2, 3}, {4, 6, 3}}, {BasisType::Natural, 0.5, false});
  const vks::ReferenceEvaluator ref(line);
  ASSERT_EQ(ref.segment_count(), 1u);
  for (double u : {0.0, 0.25, 0.5, 1.0}) {
    const vks::CurvePoint p = ref.at(0, u);
    EXPECT_LE(max_abs(p.position - Vec3(1 + 3 * u, 2 + 4 * u, 3)), 32.0 * kEps * 6.0) << u;
    EXPECT_LE(max_abs(p.d1 - Vec3(3, 4, 0)), 64.0 * kEps * 6.0) << u;
    EXPECT_LE(max_abs(p.d2), 128.0 * kEps * 6.0) << u;
  }
}

// GIVEN random points, WHEN analyze_continuity runs with its default tolerance, THEN it
// reports the promised order: 2 for natural and B-spline, exactly 1 for Catmull-Rom and
// Hermite (random data has second-derivative jumps of the data's size), every joint
// measured (segments - 1 open, segments closed).
TEST(Continuity, analyze_continuity_reports_the_promised_order) {
  for (const Scenario& sc : scenarios()) {
    for (bool closed : {false, true}) {
      for (const Case& c : kSmoothCases) {
        const std::size_t n = valid_count(c.basis, closed, sc.want);
        const vks::Spline spline(random_points(sc.seed, n, sc.scale, sc.offset),
                                 {c.basis, c.tension, closed});
        const vks::ContinuityReport report = vks::analyze_continuity(spline);
        const std::size_t segs = spline.segment_count();
        const std::string what = label(c.basis, closed, n, sc.scale, c.tension);
        EXPECT_EQ(report.joints.size(), closed ? segs : segs - 1) << what;
        if (report.joints.empty()) continue;  // one open segment: nothing to join
        EXPECT_EQ(report.parametric_order, c.order) << what << ": " << report.summary();
        EXPECT_TRUE(report.g1) << what << ": " << report.summary();
      }
    }
  }
}

// GIVEN a Bezier curve whose every joint is C1 by construction (b_3k+1 = 2 b_3k - b_3k-1),
// THEN analyze_continuity reports C1 and G1; WHEN one joint's outgoing handle is lengthened
// along the same direction, THEN it is C0 but still G1; WHEN that handle is turned instead,
// THEN it is C0 and not G1, and the reported angle at that joint is the angle turned.
TEST(Continuity, analyze_continuity_tells_c1_from_g1_from_a_broken_bezier_joint) {
  for (bool closed : {false, true}) {
    const std::size_t segs = 5;
    const std::size_t n = closed ? 3 * segs : 3 * segs + 1;
    auto pts = random_points(closed ? 6002u : 6001u, n, 10.0, Vec3(0.0));
    // Make every joint C1: the handle after b_3k mirrors the one before it.
    for (std::size_t k = 1; k < segs; ++k) pts[3 * k + 1] = 2.0 * pts[3 * k] - pts[3 * k - 1];
    if (closed) pts[1] = 2.0 * pts[0] - pts[n - 1];
    const vks::Spline smooth(pts, {BasisType::Bezier, 0.5, closed});
    const vks::ContinuityReport c1 = vks::analyze_continuity(smooth);
    ASSERT_EQ(c1.joints.size(), closed ? segs : segs - 1);
    EXPECT_GE(c1.parametric_order, 1) << c1.summary();
    EXPECT_TRUE(c1.g1) << c1.summary();

    // G1, not C1: at joint 2 the outgoing handle is three times as long, same direction.
    const std::size_t j = 2;
    auto g1_pts = pts;
    g1_pts[3 * j + 1] = g1_pts[3 * j] + 3.0 * (g1_pts[3 * j] - g1_pts[3 * j - 1]);
    const vks::ContinuityReport g1 =
        vks::analyze_continuity(vks::Spline(g1_pts, {BasisType::Bezier, 0.5, closed}));
    EXPECT_EQ(g1.parametric_order, 0) << g1.summary();
    EXPECT_TRUE(g1.g1) << g1.summary();
    // The jump is |3 (3h) - 3 h| = 6 |h| with h the incoming handle.
    const double h = glm::length(pts[3 * j] - pts[3 * j - 1]);
    EXPECT_NEAR(g1.joints[j - 1].c1_jump, 6.0 * h, 64.0 * kEps * 10.0 * 6.0) << g1.summary();

    // Kinked: the outgoing handle is turned by 30 degrees about an axis perpendicular to it.
    const Vec3 in = pts[3 * j] - pts[3 * j - 1];
    Vec3 axis = glm::cross(in, Vec3(0.0, 0.0, 1.0));
    if (glm::length(axis) < 1e-6 * glm::length(in)) axis = glm::cross(in, Vec3(1.0, 0.0, 0.0));
    axis = glm::normalize(axis);
    const Vec3 w =
        glm::normalize(glm::cross(axis, in));  // in the turning plane, perpendicular to in
    const double theta = 30.0 * std::numbers::pi / 180.0;
    const Vec3 out = glm::length(in) * (std::cos(theta) * glm::normalize(in) + std::sin(theta) * w);
    auto kink_pts = pts;
    kink_pts[3 * j + 1] = kink_pts[3 * j] + out;
    const vks::ContinuityReport kink =
        vks::analyze_continuity(vks::Spline(kink_pts, {BasisType::Bezier, 0.5, closed}));
    EXPECT_EQ(kink.parametric_order, 0) << kink.summary();
    EXPECT_FALSE(kink.g1) << kink.summary();
    EXPECT_NEAR(kink.joints[j - 1].g1_angle_deg, 30.0, 1e-9) << kink.summary();
    EXPECT_NEAR(kink.worst_g1_deg, 30.0, 1e-9) << kink.summary();
    EXPECT_LE(kink.joints[j - 1].c0_jump, 64.0 * kEps * 10.0 * 4.0) << "the joint is still C0";
    // Only the broken joint is reported kinked.
    for (const vks::JointReport& jr : kink.joints) {
      if (jr.left != j - 1) {
        EXPECT_LT(jr.g1_angle_deg, 1e-6) << "joint " << jr.left;
      }
    }
  }
}

// GIVEN generic random Bezier points (joints share a point but not a handle direction),
// THEN the curve is reported exactly C0 and not G1, the closing joint of a closed curve
// included (it ends at point 0).
TEST(Continuity, generic_bezier_is_reported_c0_and_not_g1) {
  for (bool closed : {false, true}) {
    for (std::size_t segs : {2u, 4u, 9u}) {
      const std::size_t n = closed ? 3 * segs : 3 * segs + 1;
      const vks::Spline spline(
          random_points(static_cast<std::uint32_t>(7000 + n), n, 2.0, Vec3(0.0)),
          {BasisType::Bezier, 0.5, closed});
      const vks::ContinuityReport report = vks::analyze_continuity(spline);
      ASSERT_EQ(report.joints.size(), closed ? segs : segs - 1);
      EXPECT_EQ(report.parametric_order, 0) << report.summary();
      EXPECT_FALSE(report.g1) << report.summary();
      EXPECT_EQ(report.worst_c0, 0.0) << "shared points join exactly";
    }
  }
}

// GIVEN a B-spline with a triple control point, THEN the curve passes through it with a zero
// tangent (a cusp): analyze_continuity reports a zero tangent there and so not G1, although
// the parametric order is still 2.
TEST(Continuity, bspline_with_triple_point_is_c2_but_not_g1) {
  std::vector<Vec3> pts = {{0, 0, 0}, {1, 2, 0}, {2, 0, 1}, {2, 0, 1},
                           {2, 0, 1}, {4, 1, 0}, {5, 3, 2}};
  const vks::Spline spline(pts, {BasisType::BSpline, 0.5, false});
  const vks::ReferenceEvaluator ref(spline);
  // Segment 1 uses p1, p2, p3, p4 = p1, q, q, q: its end is (q + 4q + q) / 6 = q, tangent (q -
  // q)/2.
  EXPECT_LE(max_abs(ref.at(1, 1.0).position - Vec3(2, 0, 1)), 64.0 * kEps * 5.0);
  EXPECT_LE(max_abs(ref.at(1, 1.0).d1), 128.0 * kEps * 5.0);
  const vks::ContinuityReport report = vks::analyze_continuity(spline);
  EXPECT_EQ(report.parametric_order, 2) << report.summary();
  EXPECT_FALSE(report.g1) << report.summary();
  EXPECT_GE(report.zero_tangents, 1u) << report.summary();
}

// GIVEN a natural spline (C2 in exact arithmetic) far from the origin, THEN the analysis
// still reports C2: continuity is a property of the shape, invariant under translation.
// The offset 1e6 with a spread of ~1 leaves ~6 of double's 16 digits for rounding, far more
// than the analysis' default relative tolerance of 1e-9 needs... if it measures jumps against
// a scale that includes the coordinates' magnitude.
TEST(Continuity, analyze_continuity_order_is_invariant_under_translation) {
  for (double offset : {0.0, 1e3, 1e6}) {
    for (BasisType basis : {BasisType::Natural, BasisType::BSpline, BasisType::CatmullRom}) {
      const auto pts = random_points(8001, 12, 1.0, Vec3(offset, -offset, 0.5 * offset));
      const vks::Spline spline(pts, {basis, 0.5, false});
      const vks::ContinuityReport report = vks::analyze_continuity(spline);
      const int expected = basis == BasisType::CatmullRom ? 1 : 2;
      EXPECT_EQ(report.parametric_order, expected)
          << vks::basis_name(basis) << " offset " << offset << ": " << report.summary();
      EXPECT_TRUE(report.g1) << vks::basis_name(basis) << " offset " << offset << ": "
                             << report.summary();
    }
  }
}

// GIVEN curves of known continuity, THEN summary() names it: "C2, G1" for a natural spline,
// "C1 (not C2: ...)" for Catmull-Rom, "C0 (not C1: ...), not G1 (worst tangent angle ...)" for
// a kinked Bezier, and a single open segment has no joints.
TEST(Continuity, summary_names_the_measured_continuity) {
  const auto pts = random_points(9001, 8, 1.0, Vec3(0.0));
  const std::string natural =
      vks::analyze_continuity(vks::Spline(pts, {BasisType::Natural, 0.5, false})).summary();
  EXPECT_EQ(natural, "C2, G1");
  const std::string cr =
      vks::analyze_continuity(vks::Spline(pts, {BasisType::CatmullRom, 0.5, false})).summary();
  EXPECT_EQ(cr.rfind("C1 (not C2: worst second-derivative jump ", 0), 0u) << cr;
  EXPECT_NE(cr.find(", G1"), std::string::npos) << cr;
  const std::vector<Vec3> corner = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0},
                                    {3, 1, 0}, {3, 2, 0}, {3, 3, 0}};
  const vks::ContinuityReport kinked =
      vks::analyze_continuity(vks::Spline(corner, {BasisType::Bezier, 0.5, false}));
  EXPECT_NEAR(kinked.worst_g1_deg, 90.0, 1e-9);
  const std::string k = kinked.summary();
  EXPECT_EQ(k.rfind("C0 (not C1: worst first-derivative jump ", 0), 0u) << k;
  EXPECT_NE(k.find("not G1 (worst tangent angle 90 deg"), std::string::npos) << k;
  const vks::ContinuityReport one = vks::analyze_continuity(
      vks::Spline({{0, 0, 0}, {1, 1, 0}, {2, 1, 0}, {3, 0, 0}}, {BasisType::Bezier, 0.5, false}));
  EXPECT_TRUE(one.joints.empty());
  EXPECT_EQ(one.summary().rfind("one segment", 0), 0u) << one.summary();
}

}  // namespace vks::test
