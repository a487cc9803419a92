// Global Lagrange interpolation, the counter-example to the piecewise cubics.
//
// GIVEN point sets at the uniform nodes t = 0..n-1, THEN
//  - the Lagrange polynomial hits every node exactly and reproduces polynomial data of degree
//    <= n-1 (it is the interpolating polynomial);
//  - on Runge's function it overshoots far outside the points' bounding box near the ends,
//    while Catmull-Rom and natural curves through the same points stay within a small margin
//    of it;
//  - it is global (moving one point moves the whole curve) where Catmull-Rom, B-spline and
//    Bezier are local.
//
// Tolerances. The barycentric formula's forward error is bounded by about
// (3n + 4) eps Lambda_n max|f| (Higham 2004), with Lambda_n the Lebesgue constant, which for
// equispaced nodes is below 2^n; the polynomial-reproduction check uses that bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "property_support.hpp"
#include "vkspline/core/basis.hpp"
#include "vkspline/core/lagrange.hpp"
#include "vkspline/core/reference.hpp"
#include "vkspline/core/spline.hpp"

namespace vks::test {
namespace {

// Runge's function 1 / (1 + 25 x^2) sampled at n equispaced x in [-1, 1], as the curve
// (scale x, scale f(x), 0) + offset.
std::vector<Vec3> runge_points(std::size_t n, double scale, Vec3 offset) {
  std::vector<Vec3> out;
  for (std::size_t j = 0; j < n; ++j) {
    const double x = -1.0 + 2.0 * static_cast<double>(j) / static_cast<double>(n - 1);
    out.push_back(offset + scale * Vec3(x, 1.0 / (1.0 + 25.0 * x * x), 0.0));
  }
  return out;
}

struct Range1 {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  double t_lo = 0.0, t_hi = 0.0;
  void add(double y, double t) {
    if (y < lo) lo = y, t_lo = t;
    if (y > hi) hi = y, t_hi = t;
  }
};

}  // namespace

// GIVEN random points (n = 1..24, several scales), WHEN the Lagrange polynomial is evaluated
// at a node, THEN it returns that point exactly (bit for bit).
TEST(Lagrange, lagrange_hits_every_node_exactly) {
  std::uint32_t seed = 13001;
  for (std::size_t n = 1; n <= 24; ++n) {
    for (double scale : {1e-3, 1.0, 1e6}) {
      const auto pts = random_points(seed++, n, scale, Vec3(0.0));
      for (std::size_t j = 0; j < n; ++j) {
        const Vec3 got = vks::lagrange_interpolate(pts, static_cast<double>(j));
        EXPECT_EQ(got, pts[j]) << "n=" << n << " node " << j;
      }
    }
  }
}

// GIVEN data sampled from a random polynomial of degree n-1 (n <= 10), WHEN the Lagrange
// polynomial is evaluated between the nodes (and slightly past the ends), THEN it equals that
// polynomial: it is the unique interpolant of degree <= n-1.
TEST(Lagrange, lagrange_reproduces_polynomials_of_degree_below_n) {
  std::mt19937 rng(13101);
  std::uniform_real_distribution<double> coef(-1.0, 1.0), tdist(0.0, 1.0);
  for (std::size_t n = 1; n <= 10; ++n) {
    std::vector<Vec3> c(n);  // p(t) = sum c_i (t / (n-1))^i, so the terms stay O(1)
    for (Vec3& v : c) {
      const double x = coef(rng);
      const double y = coef(rng);
      const double z = coef(rng);
      v = Vec3(x, y, z);
    }
    const double span = n > 1 ? static_cast<double>(n - 1) : 1.0;
    auto poly = [&](double t) {
      Vec3 acc(0.0);
      for (std::size_t i = n; i-- > 0;) acc = acc * (t / span) + c[i];
      return acc;
    };
    std::vector<Vec3> pts(n);
    for (std::size_t j = 0; j < n; ++j) pts[j] = poly(static_cast<double>(j));
    const double lebesgue_bound = std::ldexp(1.0, static_cast<int>(n));
    const double tol = (3.0 * static_cast<double>(n) + 4.0) * kEps * lebesgue_bound *
                       std::max(max_abs_of(pts), max_abs_of(c) * static_cast<double>(n));
    for (int i = 0; i < 50; ++i) {
      const double t = tdist(rng) * span;
      const Vec3 got = vks::lagrange_interpolate(pts, t);
      EXPECT_LE(max_abs(got - poly(t)), tol) << "n=" << n << " t=" << t;
    }
  }
}

// GIVEN 15 samples of Runge's function (scaled, offset), WHEN the Lagrange polynomial of
// degree 14 is drawn through them, THEN near the ends it overshoots the points' bounding box
// by several times the box's height (above) and dips well below it; its x coordinate, linear
// data, is reproduced exactly. WHEN Catmull-Rom and natural curves go through the same points,
// THEN they stay within 2% of the box's height of it.
TEST(Lagrange, lagrange_overshoots_runge_data_where_catmull_rom_and_natural_stay_in_the_box) {
  for (double scale : {1.0, 250.0}) {
    const Vec3 offset(10.0, -3.0, 1.0);
    const auto pts = runge_points(15, scale, offset);
    double y_lo = std::numeric_limits<double>::infinity(), y_hi = -y_lo;
    for (const Vec3& p : pts) {
      y_lo = std::min(y_lo, p.y);
      y_hi = std::max(y_hi, p.y);
    }
    const double height = y_hi - y_lo;
    ASSERT_GT(height, 0.9 * scale);

    // Lagrange, sampled finely over [0, 14].
    Range1 lag;
    double worst_x = 0.0;
    const int samples = 14000;
    for (int i = 0; i <= samples; ++i) {
      const double t = 14.0 * i / samples;
      const Vec3 p = vks::lagrange_interpolate(pts, t);
      lag.add(p.y, t);
      const double want_x = offset.x + scale * (-1.0 + 2.0 * t / 14.0);
      worst_x = std::max(worst_x, std::abs(p.x - want_x));
    }
    EXPECT_GT(lag.hi, y_hi + 3.0 * height)
        << "scale " << scale << ": Lagrange max " << lag.hi << " at t=" << lag.t_hi;
    EXPECT_LT(lag.lo, y_lo - 0.5 * height)
        << "scale " << scale << ": Lagrange min " << lag.lo << " at t=" << lag.t_lo;
    // The oscillation lives near the ends, in the first or last interval.
    EXPECT_TRUE(lag.t_hi < 1.0 || lag.t_hi > 13.0) << "max at t=" << lag.t_hi;
    EXPECT_TRUE(lag.t_lo < 2.0 || lag.t_lo > 12.0) << "min at t=" << lag.t_lo;
    // Linear data is reproduced: (3n + 4) eps 2^n times the data magnitude, n = 15.
    EXPECT_LE(worst_x, 49.0 * kEps * std::ldexp(1.0, 15) * (std::abs(offset.x) + scale));

    for (BasisType basis : {BasisType::CatmullRom, BasisType::Natural}) {
      const vks::Spline spline(pts, {basis, 0.5, false});
      const vks::ReferenceEvaluator ref(spline);
      Range1 cubic;
      const int per_segment = 1000;
      for (std::size_t k = 0; k < ref.segment_count(); ++k) {
        for (int i = 0; i <= per_segment; ++i) {
          const double u = static_cast<double>(i) / per_segment;
          cubic.add(ref.at(k, u).position.y, static_cast<double>(k) + u);
        }
      }
      EXPECT_LE(cubic.hi, y_hi + 0.02 * height) << vks::basis_name(basis) << " scale " << scale
                                                << ": max " << cubic.hi << " at t=" << cubic.t_hi;
      EXPECT_GE(cubic.lo, y_lo - 0.02 * height) << vks::basis_name(basis) << " scale " << scale
                                                << ": min " << cubic.lo << " at t=" << cubic.t_lo;
    }
  }
}

// GIVEN random points, WHEN one interior point is moved, THEN the Lagrange polynomial changes
// everywhere (every other node's interval moves), while a Catmull-Rom or B-spline curve
// changes only on the 4 segments that use the point, and a Bezier curve only on the segments
// containing it; the natural spline changes everywhere too, but decays away from the point.
TEST(Lagrange, lagrange_is_global_where_catmull_rom_bspline_and_bezier_are_local) {
  const std::size_t n = 16, moved = 8;
  const auto pts = random_points(13201, n, 1.0, Vec3(0.0));
  auto bumped = pts;
  bumped[moved] += Vec3(0.5, -0.25, 0.75);

  // Lagrange: away from the nodes every interval moves.
  for (std::size_t j = 0; j + 1 < n; ++j) {
    const double t = static_cast<double>(j) + 0.5;
    const double d =
        max_abs(vks::lagrange_interpolate(bumped, t) - vks::lagrange_interpolate(pts, t));
    EXPECT_GT(d, 1e-6) << "Lagrange interval " << j << " did not move";
  }

  for (BasisType basis : {BasisType::CatmullRom, BasisType::BSpline, BasisType::Bezier}) {
    const std::size_t count = basis == BasisType::Bezier ? 16 : n;  // 16 = 3*5 + 1
    const vks::ReferenceEvaluator a(vks::Spline(pts, {basis, 0.5, false}));
    const vks::ReferenceEvaluator b(vks::Spline(bumped, {basis, 0.5, false}));
    ASSERT_EQ(count, n);
    for (std::size_t k = 0; k < a.segment_count(); ++k) {
      const bool uses = basis == BasisType::Bezier ? (3 * k <= moved && moved <= 3 * k + 3)
                                                   : (k <= moved && moved <= k + 3);
      double d = 0.0;
      for (double u : {0.1, 0.5, 0.9})
        d = std::max(d, max_abs(a.at(k, u).position - b.at(k, u).position));
      if (uses) {
        EXPECT_GT(d, 1e-6) << vks::basis_name(basis) << " segment " << k
                           << " uses the point but did not move";
      } else {
        EXPECT_EQ(d, 0.0) << vks::basis_name(basis) << " segment " << k
                          << " does not use the point but moved";
      }
    }
  }

  // Natural: global, but the influence decays geometrically (ratio 2 - sqrt 3 ~ 0.27 per
  // segment) away from the moved point.
  const vks::ReferenceEvaluator a(vks::Spline(pts, {BasisType::Natural, 0.5, false}));
  const vks::ReferenceEvaluator b(vks::Spline(bumped, {BasisType::Natural, 0.5, false}));
  const double near_d = max_abs(a.at(moved, 0.5).position - b.at(moved, 0.5).position);
  const double far_d = max_abs(a.at(0, 0.5).position - b.at(0, 0.5).position);
  EXPECT_GT(far_d, 0.0) << "the natural spline is global";
  EXPECT_LT(far_d, 1e-3 * near_d) << "the influence 8 segments away should have decayed";
}

}  // namespace vks::test
