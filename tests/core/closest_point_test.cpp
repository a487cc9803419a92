// The nearest point of a curve (core/closest_point.hpp), against oracles that do not share its
// method:
//  - closed forms: a polyline (degree-1 NURBS) against the projection onto each straight
//    segment; a NURBS circle against sqrt(dz^2 + (rho - r)^2), in and off its plane;
//  - queries on the curve (distance <= tolerance), far away, at the circle's centre (every
//    point equidistant), equidistant from two segments (either is right), at a cusp and
//    beyond the ends of an open curve;
//  - random NURBS of degree 1..7 with weights against dense sampling: the sampled minimum D_s
//    is an upper bound of the true one, D_s - (h/2) R1 a lower bound (R1 >= sup |C'|), so
//    D_s - h R1 / 2 - tol <= d <= D_s + tol; the reported point lies at the reported
//    distance and is C(u).
#include "vkspline/core/closest_point.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <iostream>
#include <random>
#include <vector>

#include "nurbs_circle.hpp"
#include "vkspline/core/error.hpp"
#include "vkspline/core/nurbs.hpp"
#include "vkspline/core/rational_subdivision.hpp"

namespace vks {
namespace {

NurbsCurve circle(const Vec3& c, double r) {
  return test::nurbs_circle(c, r);
}

// The reported point must be C(u) of its segment and lie at the reported distance.
void expect_consistent(std::span<const BezierPiece> pieces, const Vec3& q, const ClosestPoint& r) {
  ASSERT_LT(r.segment, pieces.size());
  ASSERT_GE(r.u, 0.0);
  ASSERT_LE(r.u, 1.0);
  const Vec3 c = rational_bezier_derivatives(pieces[r.segment].points, r.u, 0)[0];
  EXPECT_LE(glm::length(c - r.point), 1e-13 * (1.0 + glm::length(c)));
  EXPECT_NEAR(glm::length(r.point - q), r.distance, 1e-13 * (1.0 + r.distance));
}

TEST(ClosestPoint, polyline_against_segment_projection) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> coord(-5.0, 5.0);
  std::vector<Vec3> points;
  for (int i = 0; i < 12; ++i) points.emplace_back(coord(rng), coord(rng), coord(rng));
  const NurbsCurve line(1, points, {}, clamped_knots(1, points.size()));
  const std::vector<BezierPiece> pieces = bezier_pieces(line);
  const ClosestPointOptions options{.tolerance = 1e-10};
  double worst = 0.0;
  for (int i = 0; i < 500; ++i) {
    const Vec3 q(2 * coord(rng), 2 * coord(rng), 2 * coord(rng));
    double exact = 1e300;
    for (std::size_t k = 0; k + 1 < points.size(); ++k) {
      exact = std::min(exact, closest_point_on_segment(points[k], points[k + 1], q).distance);
    }
    const ClosestPoint r = closest_point(pieces, q, options);
    expect_consistent(pieces, q, r);
    EXPECT_GE(r.distance, exact - 1e-13);
    EXPECT_LE(r.distance, exact + options.tolerance + 1e-13);
    worst = std::max(worst, (r.distance - exact) / options.tolerance);
  }
  std::cout << "[ measured ] polyline: worst excess " << worst << " of the tolerance\n";
}

TEST(ClosestPoint, circle_against_closed_form_in_and_off_plane) {
  const Vec3 c(1.0, 2.0, -3.0);
  const double r = 4.0;
  const std::vector<BezierPiece> pieces = bezier_pieces(circle(c, r));
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> coord(-10.0, 10.0);
  const ClosestPointOptions options{.tolerance = 1e-9};
  double worst = 0.0;
  for (int i = 0; i < 400; ++i) {
    const double z = i % 2 == 0 ? 0.0 : coord(rng);
    const Vec3 q = c + Vec3(coord(rng), coord(rng), z);
    const ClosestPoint exact = closest_point_on_circle(c, Vec3(0, 0, 1), r, q);
    if (z == 0.0) {
      EXPECT_NEAR(exact.distance, std::abs(r - glm::length(q - c)), 1e-13);
    }
    const ClosestPoint got = closest_point(pieces, q, options);
    expect_consistent(pieces, q, got);
    EXPECT_GE(got.distance, exact.distance - 1e-13);
    EXPECT_LE(got.distance, exact.distance + options.tolerance + 1e-13);
    EXPECT_LE(glm::length(got.point - exact.point), 1e-3) << "unique nearest point";
    worst = std::max(worst, (got.distance - exact.distance) / options.tolerance);
  }
  std::cout << "[ measured ] circle: worst excess " << worst << " of the tolerance\n";
}

TEST(ClosestPoint, circle_centre_every_point_is_nearest) {
  const Vec3 c(0.5, 0.25, 0.0);
  const std::vector<BezierPiece> pieces = bezier_pieces(circle(c, 3.0));
  for (double dz : {0.0, 2.0}) {
    const Vec3 q = c + Vec3(0, 0, dz);
    // Every point is nearest: nothing can be pruned until the bounds are within the
    // tolerance everywhere, so a coarser one.
    const ClosestPoint got = closest_point(pieces, q, {.tolerance = 1e-6});
    expect_consistent(pieces, q, got);
    EXPECT_NEAR(got.distance, std::sqrt(9.0 + dz * dz), 1e-6);
  }
}

TEST(ClosestPoint, on_the_curve_far_away_and_beyond_the_ends) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> coord(-3.0, 3.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Vec3> points;
  for (int i = 0; i < 9; ++i) points.emplace_back(i, coord(rng), coord(rng));
  const NurbsCurve curve(3, points, {}, clamped_knots(3, points.size()));
  const std::vector<BezierPiece> pieces = bezier_pieces(curve);
  const ClosestPointOptions options{.tolerance = 1e-10};
  for (int i = 0; i < 100; ++i) {
    const std::size_t k = rng() % pieces.size();
    const Vec3 q = rational_bezier_derivatives(pieces[k].points, unit(rng), 0)[0];
    const ClosestPoint got = closest_point(pieces, q, options);
    EXPECT_LE(got.distance, options.tolerance);
  }
  // Far away (1e6): the distance is the far point's, to the tolerance.
  const Vec3 far(1e6, -2e6, 5e5);
  const ClosestPoint got = closest_point(pieces, far, options);
  expect_consistent(pieces, far, got);
  double sampled = 1e300;
  for (const BezierPiece& piece : pieces) {
    for (int j = 0; j <= 2000; ++j) {
      sampled = std::min(
          sampled, glm::length(rational_bezier_derivatives(piece.points, j / 2000.0, 0)[0] - far));
    }
  }
  EXPECT_LE(got.distance, sampled + options.tolerance + 1e-9);
  // Beyond the ends along the end tangents: the ends themselves, u = 0 of segment 0 and u = 1
  // of the last segment.
  const CurvePoint start = rational_de_casteljau(pieces.front().points, 0.0);
  const CurvePoint end = rational_de_casteljau(pieces.back().points, 1.0);
  const ClosestPoint a = closest_point(pieces, start.position - 2.0 * start.d1, options);
  EXPECT_EQ(a.segment, 0u);
  EXPECT_EQ(a.u, 0.0);
  EXPECT_EQ(a.point, start.position);
  const ClosestPoint b = closest_point(pieces, end.position + 2.0 * end.d1, options);
  EXPECT_EQ(b.segment, pieces.size() - 1);
  EXPECT_EQ(b.u, 1.0);
  EXPECT_EQ(b.point, end.position);
}

TEST(ClosestPoint, equidistant_from_two_segments) {
  // A V: (-1, 1) - (0, 0) - (1, 1) as two lines; q on the axis at (0, 3) is sqrt(2) * ... away
  // from both arms, nearest on each arm at the same distance: either answer is right.
  const std::vector<Vec3> points{{-1, 1, 0}, {0, 0, 0}, {1, 1, 0}};
  const NurbsCurve v(1, points, {}, clamped_knots(1, 3));
  const std::vector<BezierPiece> pieces = bezier_pieces(v);
  const Vec3 q(0, 1.5, 0);
  const double exact = closest_point_on_segment(points[0], points[1], q).distance;
  ASSERT_NEAR(exact, closest_point_on_segment(points[1], points[2], q).distance, 1e-15);
  const ClosestPoint got = closest_point(pieces, q, {.tolerance = 1e-12});
  expect_consistent(pieces, q, got);
  EXPECT_NEAR(got.distance, exact, 1e-12);
  EXPECT_NEAR(std::abs(got.point.x), 0.75, 1e-6);
}

TEST(ClosestPoint, at_a_cusp) {
  // x = t^2, y = t^3, t in [-1, 1] (Bezier points from the blossoms): a cusp at the origin,
  // u = 1/2. Points left of the cusp are nearest to it.
  const std::vector<BezierPiece> pieces{BezierPiece{
      0.0, 1.0, {{1, -1, 0, 1}, {-1.0 / 3, 1, 0, 1}, {-1.0 / 3, -1, 0, 1}, {1, 1, 0, 1}}}};
  for (double x : {-0.5, -0.01, -3.0}) {
    const Vec3 q(x, 0, 0);
    const ClosestPoint got = closest_point(pieces, q, {.tolerance = 1e-12});
    expect_consistent(pieces, q, got);
    EXPECT_NEAR(got.distance, -x, 1e-12);
    EXPECT_NEAR(got.u, 0.5, 1e-3);
  }
  // On the cusp itself.
  EXPECT_LE(closest_point(pieces, Vec3(0.0), {.tolerance = 1e-12}).distance, 1e-12);
}

TEST(ClosestPoint, random_nurbs_against_dense_sampling) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> coord(-10.0, 10.0);
  std::uniform_real_distribution<double> weight(0.5, 2.0);
  const ClosestPointOptions options{.tolerance = 1e-8};
  double worst = 0.0;
  for (int degree = 1; degree <= kMaxNurbsDegree; ++degree) {
    std::vector<Vec3> points;
    std::vector<double> weights;
    for (int i = 0; i < degree + 4; ++i) {
      points.emplace_back(coord(rng), coord(rng), coord(rng));
      weights.push_back(weight(rng));
    }
    const NurbsCurve curve(degree, points, weights, clamped_knots(degree, points.size()));
    const std::vector<BezierPiece> pieces = bezier_pieces(curve);
    const int n = 2048;
    std::vector<std::vector<Vec3>> samples(pieces.size());
    std::vector<double> r1(pieces.size());
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      r1[k] = rational_bound(pieces[k].points).r1;
      for (int j = 0; j <= n; ++j) {
        samples[k].push_back(rational_bezier_derivatives(pieces[k].points, double(j) / n, 0)[0]);
      }
    }
    for (int i = 0; i < 40; ++i) {
      const Vec3 q(coord(rng), coord(rng), coord(rng));
      double upper = 1e300;
      double lower = 1e300;
      for (std::size_t k = 0; k < pieces.size(); ++k) {
        double piece_min = 1e300;
        for (const Vec3& s : samples[k]) piece_min = std::min(piece_min, glm::length(s - q));
        upper = std::min(upper, piece_min);
        lower = std::min(lower, piece_min - 0.5 * r1[k] / n);
      }
      const ClosestPoint got = closest_point(pieces, q, options);
      expect_consistent(pieces, q, got);
      EXPECT_LE(got.distance, upper + options.tolerance + 1e-12) << "degree " << degree;
      EXPECT_GE(got.distance, lower - 1e-12) << "degree " << degree;
      worst = std::max(worst, (got.distance - upper) / options.tolerance);
    }
  }
  std::cout << "[ measured ] random NURBS: worst excess over the sampled minimum " << worst
            << " of the tolerance (negative: nearer than every sample)\n";
}

TEST(ClosestPoint, bad_input_throws) {
  const std::vector<BezierPiece> none;
  EXPECT_THROW(closest_point(none, Vec3(0.0)), Error);
  const std::vector<BezierPiece> one{BezierPiece{0, 1, {{0, 0, 0, 1}, {1, 0, 0, 1}}}};
  EXPECT_THROW(closest_point(one, Vec3(NAN, 0, 0)), Error);
  EXPECT_THROW(closest_point(one, Vec3(0.0), {.tolerance = 0.0}), Error);
}

}  // namespace
}  // namespace vks
