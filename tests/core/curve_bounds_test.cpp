// The tight and hull boxes of pieces (core/curve_bounds.hpp):
//  - a NURBS circle's tight box is its centre +- r (closed form), its hull box the square
//    of its control points;
//  - a cubic with known extrema (power form) has exactly those as box faces;
//  - for random NURBS of degree 1..7 with weights 0.5..2: tight box inside the hull box,
//    every dense sample inside the tight box (to rounding), each face reached by the densest
//    sampling within h^2/8 R2 (R2 >= sup |C''|, rational_bound; h the sample spacing): the
//    box is neither too small nor loose.
#include "vkspline/core/curve_bounds.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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

NurbsCurve random_nurbs(std::mt19937_64& rng, int degree, std::size_t n) {
  std::uniform_real_distribution<double> coord(-10.0, 10.0);
  std::uniform_real_distribution<double> weight(0.5, 2.0);
  std::vector<Vec3> points;
  std::vector<double> weights;
  for (std::size_t i = 0; i < n; ++i) {
    points.emplace_back(coord(rng), coord(rng), coord(rng));
    weights.push_back(weight(rng));
  }
  return NurbsCurve(degree, points, weights, clamped_knots(degree, n));
}

TEST(CurveBounds, circle_tight_box_is_centre_plus_minus_radius) {
  const Vec3 c(3.0, -2.0, 7.5);
  const double r = 2.5;
  const CurveBounds b = curve_bounds(bezier_pieces(circle(c, r)));
  ASSERT_EQ(b.segment_tight.size(), 4u);
  const double tol = 1e-14 * 10.0;
  for (int axis = 0; axis < 2; ++axis) {
    EXPECT_NEAR(b.tight.lo[axis], c[axis] - r, tol);
    EXPECT_NEAR(b.tight.hi[axis], c[axis] + r, tol);
    EXPECT_NEAR(b.hull.lo[axis], c[axis] - r, tol);  // the control square touches the circle
    EXPECT_NEAR(b.hull.hi[axis], c[axis] + r, tol);
  }
  EXPECT_NEAR(b.tight.lo.z, c.z, tol);  // w (z) / w: one rounding
  EXPECT_NEAR(b.tight.hi.z, c.z, tol);
  // A quarter: its own tight box is the quarter square [c, c + r] (first quadrant).
  EXPECT_NEAR(b.segment_tight[0].lo.x, c.x, tol);
  EXPECT_NEAR(b.segment_tight[0].hi.y, c.y + r, tol);
}

TEST(CurveBounds, rotated_circle_box_is_not_the_hull) {
  // The circle rotated 45 degrees about z: its control square is rotated too, and its hull
  // box (the square's corners at r sqrt 2) exceeds the tight box c +- r.
  const double r = 1.0;
  const double s = std::sqrt(0.5);
  NurbsCurve base = circle(Vec3(0.0), r);
  std::vector<Vec3> points;
  for (const Vec3& p : base.points()) points.emplace_back(s * (p.x - p.y), s * (p.x + p.y), 0.0);
  NurbsCurve rotated(2, points, std::vector<double>(base.weights().begin(), base.weights().end()),
                     std::vector<double>(base.knots().begin(), base.knots().end()));
  const CurveBounds b = curve_bounds(bezier_pieces(rotated));
  EXPECT_NEAR(b.tight.hi.x, 1.0, 1e-14);
  EXPECT_NEAR(b.tight.lo.y, -1.0, 1e-14);
  EXPECT_NEAR(b.hull.hi.x, std::sqrt(2.0), 1e-14);
}

TEST(CurveBounds, cubic_extrema_from_the_power_form) {
  // x(t) = t^3 - t on [-1.5, 1.5] (u = (t + 1.5) / 3): extrema at t = +-1/sqrt 3,
  // x = -+2/(3 sqrt 3), but the ends reach +-1.875, so x's box is the ends'; y(t) = 1 - t^2
  // peaks inside at t = 0 (y = 1), ends -1.25. Points by interpolating at 4 parameters.
  auto x = [](double t) { return t * t * t - t; };
  auto y = [](double t) { return 1.0 - t * t; };
  // Bezier points from the blossoms of the power form over [a, b] = [-1.5, 1.5].
  const double a = -1.5;
  const double bb = 1.5;
  auto blossom_x = [](double t1, double t2, double t3) {
    return t1 * t2 * t3 - (t1 + t2 + t3) / 3.0;
  };
  auto blossom_y = [](double t1, double t2, double t3) {
    return 1.0 - (t1 * t2 + t1 * t3 + t2 * t3) / 3.0;
  };
  std::vector<Vec4> q;
  for (int j = 0; j <= 3; ++j) {
    const double t1 = j >= 1 ? bb : a;
    const double t2 = j >= 2 ? bb : a;
    const double t3 = j >= 3 ? bb : a;
    q.emplace_back(blossom_x(t1, t2, t3), blossom_y(t1, t2, t3), 0.0, 1.0);
  }
  const AxisBox box = tight_box(q);
  EXPECT_NEAR(box.lo.x, x(a), 1e-14);
  EXPECT_NEAR(box.hi.x, x(bb), 1e-14);
  EXPECT_NEAR(box.hi.y, y(0.0), 1e-14);
  EXPECT_NEAR(box.lo.y, y(a), 1e-14);
  // Inside [-0.9, 0.9] the x extrema are interior.
  std::vector<Vec4> inner;
  for (int j = 0; j <= 3; ++j) {
    const double t1 = j >= 1 ? 0.9 : -0.9;
    const double t2 = j >= 2 ? 0.9 : -0.9;
    const double t3 = j >= 3 ? 0.9 : -0.9;
    inner.emplace_back(blossom_x(t1, t2, t3), 0.0, 0.0, 1.0);
  }
  const AxisBox ib = tight_box(inner);
  const double e = 2.0 / (3.0 * std::sqrt(3.0));
  EXPECT_NEAR(ib.hi.x, e, 1e-14);
  EXPECT_NEAR(ib.lo.x, -e, 1e-14);
}

TEST(CurveBounds, random_nurbs_boxes_are_tight_and_contain_the_curve) {
  std::mt19937_64 rng(15);
  double worst_face = 0.0;  // the densest sampling's shortfall from a face / its bound
  for (int degree = 1; degree <= kMaxNurbsDegree; ++degree) {
    for (int trial = 0; trial < 6; ++trial) {
      const NurbsCurve curve = random_nurbs(rng, degree, static_cast<std::size_t>(degree) + 3);
      const std::vector<BezierPiece> pieces = bezier_pieces(curve);
      const CurveBounds b = curve_bounds(pieces);
      EXPECT_TRUE(b.hull.contains(b.tight));
      for (std::size_t k = 0; k < pieces.size(); ++k) {
        const AxisBox& tight = b.segment_tight[k];
        ASSERT_TRUE(b.segment_hull[k].contains(tight)) << degree << " piece " << k;
        const RationalBound rb = rational_bound(pieces[k].points);
        ASSERT_TRUE(rb.valid);
        const int n = 4096;
        const double h = 1.0 / n;
        AxisBox sampled = AxisBox::empty();
        for (int j = 0; j <= n; ++j) {
          const Vec3 p = rational_bezier_derivatives(pieces[k].points, j * h, 0)[0];
          sampled.include(p);
        }
        // Inside, to the rounding of the evaluations (1e-13 of coordinates of size 10..).
        const double round = 1e-12;
        for (int axis = 0; axis < 3; ++axis) {
          EXPECT_GE(sampled.lo[axis], tight.lo[axis] - round);
          EXPECT_LE(sampled.hi[axis], tight.hi[axis] + round);
          // Touched: an extremum at u* lies within h/2 of a sample, where the coordinate
          // differs by at most (h/2)^2 / 2 R2 = h^2 R2 / 8 (its derivative is 0 there, or
          // the extremum is an end, which is sampled).
          const double bound = h * h * rb.r2 / 8.0 + round;
          const double short_lo = sampled.lo[axis] - tight.lo[axis];
          const double short_hi = tight.hi[axis] - sampled.hi[axis];
          EXPECT_LE(short_lo, bound) << "degree " << degree << " axis " << axis;
          EXPECT_LE(short_hi, bound) << "degree " << degree << " axis " << axis;
          worst_face = std::max({worst_face, short_lo / bound, short_hi / bound});
        }
      }
    }
  }
  std::cout << "[ measured ] tight box: worst face shortfall of the densest sampling " << worst_face
            << " of its bound h^2 R2 / 8\n";
}

TEST(CurveBounds, straight_line_along_an_axis_and_a_point) {
  // N identically 0 on y and z (constant coordinates): the ends make the box.
  const std::vector<Vec4> line{{0, 2, 3, 1}, {1, 2, 3, 1}, {2, 2, 3, 1}, {4, 2, 3, 1}};
  const AxisBox box = tight_box(line);
  EXPECT_EQ(box.lo, Vec3(0, 2, 3));
  EXPECT_EQ(box.hi, Vec3(4, 2, 3));
  const std::vector<Vec4> point{{2, 2, 2, 2}};
  EXPECT_EQ(tight_box(point).lo, Vec3(1, 1, 1));
  EXPECT_THROW(tight_box(std::vector<Vec4>{}), Error);
}

}  // namespace
}  // namespace vks
