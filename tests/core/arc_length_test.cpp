// The arc-length reference (core/arc_length.hpp) against closed forms: Gauss-Legendre's
// exactness, a NURBS circle's 2 pi r, a straight line under an uneven parametrization, a
// parabola's closed-form arc length (whole and partial), a cusp against an independent
// composite Simpson sum, and even spacing on the circle and the line, where the point at arc
// length s is known exactly. Every error must lie within the reference's own bound; the
// measured worst case is printed as a fraction of it.
#include "vkspline/core/arc_length.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "nurbs_circle.hpp"
#include "vkspline/core/error.hpp"
#include "vkspline/core/nurbs.hpp"
#include "vkspline/core/spline.hpp"

namespace vks {
namespace {

constexpr double kPi = std::numbers::pi;

// Rounding of the double sums (not part of the truncation bound): 2^-44 relative is far above
// what a few thousand additions can lose.
double rounding(double length) {
  return std::ldexp(std::abs(length), -44);
}

// The 9-point circle of radius r (P&T chapter 7), closed.
std::vector<BezierPiece> circle_pieces(double r) {
  return bezier_pieces(test::nurbs_circle(Vec3(0.0), r));
}

BezierPiece polynomial_piece(std::vector<Vec3> points) {
  BezierPiece piece;
  piece.t1 = 1.0;
  for (const Vec3& p : points) piece.points.emplace_back(p, 1.0);
  return piece;
}

// Arc length of y = x^2 from 0 to x.
double parabola_length(double x) {
  const double q = std::sqrt(1.0 + 4.0 * x * x);
  return 0.5 * x * q + 0.25 * std::asinh(2.0 * x);
}

TEST(PiecesArcLength, gauss_legendre_integrates_degree_2n_minus_1_exactly) {
  for (int n = 1; n <= kMaxGaussPoints; ++n) {
    const GaussRule rule = gauss_legendre(n);
    double weight_sum = 0.0;
    for (double w : rule.weights) {
      EXPECT_GT(w, 0.0);
      weight_sum += w;
    }
    EXPECT_NEAR(weight_sum, 2.0, 1e-14) << n;
    for (int k = 0; k <= 2 * n - 1; ++k) {
      double q = 0.0;
      for (std::size_t i = 0; i < rule.nodes.size(); ++i)
        q += rule.weights[i] * std::pow(rule.nodes[i], k);
      const double exact = (k % 2 == 1) ? 0.0 : 2.0 / (k + 1);
      EXPECT_NEAR(q, exact, 1e-14) << "n " << n << " x^" << k;
    }
    // x^(2n) is not integrated exactly: the rule is no higher than it claims.
    double q = 0.0;
    for (std::size_t i = 0; i < rule.nodes.size(); ++i)
      q += rule.weights[i] * std::pow(rule.nodes[i], 2 * n);
    EXPECT_GT(std::abs(q - 2.0 / (2 * n + 1)), 1e-12) << n;
  }
  EXPECT_THROW(gauss_legendre(0), Error);
  EXPECT_THROW(gauss_legendre(kMaxGaussPoints + 1), Error);
}

TEST(PiecesArcLength, nurbs_circle_is_two_pi_r_within_the_bound) {
  for (double r : {1.0, 3.0, 1000.0}) {
    const auto pieces = circle_pieces(r);
    const PiecesArcLength table(pieces, true);
    const double truth = 2.0 * kPi * r;
    const double error = std::abs(table.length() - truth);
    const double bound = table.bound() + rounding(truth);
    std::printf("circle r %g: length %.17g, error %.3g, bound %.3g (%.3g of it), %zu panels\n", r,
                table.length(), error, bound, error / bound, table.panel_count());
    EXPECT_LE(error, bound);
    EXPECT_LE(table.bound(), 1e-9 * truth);  // the tolerance asked, 1e-10 per piece
    EXPECT_EQ(table.depth_limited(), 0u);
    for (std::size_t k = 0; k < 4; ++k)
      EXPECT_LE(std::abs(table.piece_length(k) - truth / 4),
                table.piece_bound(k) + rounding(truth));
  }
}

TEST(PiecesArcLength, line_with_uneven_parametrization) {
  const std::vector<BezierPiece> pieces = {
      polynomial_piece({Vec3(0, 0, 0), Vec3(0.1, 0, 0), Vec3(0.2, 0, 0), Vec3(3, 0, 0)}),
      polynomial_piece({Vec3(3, 0, 0), Vec3(3, 0, 4)})};
  const PiecesArcLength table(pieces, false);
  EXPECT_LE(std::abs(table.length() - 7.0), table.bound() + rounding(7.0));
  EXPECT_LE(std::abs(table.piece_length(0) - 3.0), table.piece_bound(0) + rounding(3.0));
  // Even spacing: the point at s lies at x = s on the first piece, z = s - 3 on the second.
  const EvenSpacing spacing = even_spacing(table, 0.3);
  ASSERT_EQ(spacing.points.size(), 25u);  // 0, 0.3, .., 6.9 and the end 7
  double worst = 0.0;
  double worst_bound = 0.0;
  for (const SpacedPoint& p : spacing.points) {
    const Vec3 expected = p.s <= 3.0 ? Vec3(p.s, 0, 0) : Vec3(3, 0, p.s - 3.0);
    const double error = glm::length(p.position - expected);
    EXPECT_LE(error, p.error + rounding(7.0)) << p.index;
    worst = std::max(worst, error);
    worst_bound = std::max(worst_bound, p.error + rounding(7.0));
  }
  EXPECT_EQ(spacing.points.back().s, table.length());
  EXPECT_EQ(spacing.points.back().u, 1.0);
  std::printf("line: worst position error %.3g, bound %.3g\n", worst, worst_bound);
}

TEST(PiecesArcLength, parabola_matches_its_closed_form_whole_and_partial) {
  // y = x^2 for x in [0, X]: quadratic Bezier (0, 0), (X/2, 0), (X, X^2), x(u) = X u.
  for (double x_end : {0.5, 2.0, 20.0}) {
    const std::vector<BezierPiece> pieces = {
        polynomial_piece({Vec3(0, 0, 0), Vec3(x_end / 2, 0, 0), Vec3(x_end, x_end * x_end, 0)})};
    for (int n : {4, 8, 16}) {
      ArcLengthOptions options;
      options.gauss_points = n;
      const PiecesArcLength table(pieces, false, options);
      const double truth = parabola_length(x_end);
      const double error = std::abs(table.length() - truth);
      const double bound = table.bound() + rounding(truth);
      std::printf("parabola X %g n %d: error %.3g, bound %.3g (%.3g of it), %zu panels\n", x_end, n,
                  error, bound, error / bound, table.panel_count());
      EXPECT_LE(error, bound);
      EXPECT_LE(table.bound(), 1e-10 * table.length() * 1.0000001);
      for (double u : {0.0, 0.1, 0.37, 0.5, 0.81, 1.0}) {
        double e = 0.0;
        const double s = table.arc_length_at(0, u, &e);
        EXPECT_LE(std::abs(s - parabola_length(x_end * u)), e + rounding(truth)) << u;
      }
    }
  }
}

TEST(PiecesArcLength, a_single_panel_bound_holds_for_few_points) {
  // One panel, no refinement (max_depth 0): the bound must still cover the error, and for a
  // certified panel be within a few orders of it.
  const std::vector<BezierPiece> pieces = {
      polynomial_piece({Vec3(0, 0, 0), Vec3(0.5, 0, 0), Vec3(1, 1, 0)})};
  for (int n = 1; n <= 6; ++n) {
    ArcLengthOptions options;
    options.gauss_points = n;
    options.max_depth = 0;
    const PiecesArcLength table(pieces, false, options);
    const double error = std::abs(table.length() - parabola_length(1.0));
    std::printf("one panel n %d: error %.3g, bound %.3g (%s)\n", n, error, table.bound(),
                table.panels(0)[0].certified ? "disk" : "R1");
    EXPECT_LE(error, table.bound() + rounding(1.0));
  }
}

// A helix (r cos t, r sin t, c t) has length 2 pi sqrt(r^2 + c^2) a turn. Cubic Hermite
// segments through N points of a turn with the exact tangents approximate it to O(h^4), so
// their length (the reference, whose own bound is far below) closes on the helix's by about
// 16x each time N doubles.
TEST(PiecesArcLength, hermite_helix_converges_to_the_helix_length) {
  const double r = 2.0;
  const double c = 0.5;
  const double exact = 2.0 * std::numbers::pi * std::sqrt(r * r + c * c);
  double previous = 0.0;
  for (int n : {8, 16, 32, 64}) {
    std::vector<Vec3> list;  // Hermite: p0, t0, p1, t1, ... (tangents in the segment's u)
    const double dt = 2.0 * std::numbers::pi / n;
    for (int i = 0; i <= n; ++i) {
      const double t = i * dt;
      list.emplace_back(r * std::cos(t), r * std::sin(t), c * t);
      list.push_back(dt * Vec3(-r * std::sin(t), r * std::cos(t), c));
    }
    const Spline spline(list, CurveSpec{BasisType::Hermite, kDefaultTension, false});
    std::vector<Segment> segments;
    for (std::size_t k = 0; k < spline.segment_count(); ++k) segments.push_back(spline.bezier(k));
    const std::vector<BezierPiece> pieces = polynomial_pieces(segments);
    const PiecesArcLength table(pieces, false);
    const double error = std::abs(table.length() - exact);
    std::printf(
        "[ measured ] Hermite helix, %2d points a turn: length error %.3e (%.2e "
        "relative), the reference's bound %.1e\n",
        n, error, error / exact, table.bound());
    EXPECT_LT(table.bound(), 1e-3 * error) << "the quadrature must not be what is measured";
    if (previous > 0.0) {
      EXPECT_GT(previous / error, 12.0) << n << " points a turn";
    }
    previous = error;
  }
  EXPECT_LT(previous / exact, 1e-6);
}

TEST(PiecesArcLength, cusp_against_composite_simpson) {
  // C'(1/2) = 0: no disk certificate near u = 1/2, the R1 fallback takes over there.
  const std::vector<BezierPiece> pieces = {
      polynomial_piece({Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(1, 0, 0)})};
  const PiecesArcLength table(pieces, false);
  // Independent truth: composite Simpson on each smooth half, |C'| of the cubic directly.
  auto speed = [](double u) {
    const double s = 1.0 - u;
    const Vec3 d =
        3.0 * (s * s * Vec3(1, 1, 0) + 2.0 * u * s * Vec3(-1, 0, 0) + u * u * Vec3(1, -1, 0));
    return glm::length(d);
  };
  double truth = 0.0;
  const int m = 200000;
  for (double a : {0.0, 0.5}) {
    const double h = 0.5 / m;
    double sum = speed(a) + speed(a + 0.5);
    for (int i = 1; i < m; ++i) sum += (i % 2 == 1 ? 4.0 : 2.0) * speed(a + i * h);
    truth += sum * h / 3.0;
  }
  const double simpson = 1e-12;  // h^4 sup |f''''| / 180 with h = 2.5e-6: far below
  const double error = std::abs(table.length() - truth);
  std::printf("cusp: length %.15g, error %.3g, bound %.3g, %zu panels (%zu R1, %zu at depth)\n",
              table.length(), error, table.bound(), table.panel_count(), table.uncertified(),
              table.depth_limited());
  EXPECT_GT(table.uncertified(), 0u);
  EXPECT_LE(error, table.bound() + simpson + rounding(truth));
}

TEST(PiecesArcLength, even_spacing_on_the_circle_lands_on_the_angle) {
  const double r = 2.0;
  const auto pieces = circle_pieces(r);
  const PiecesArcLength table(pieces, true);
  const double spacing = 0.37;
  const EvenSpacing even = even_spacing(table, spacing);
  ASSERT_EQ(even.points.size(), even_spacing_count(table.length(), spacing, true));
  EXPECT_EQ(even.points.size(), static_cast<std::size_t>(std::ceil(4.0 * kPi / spacing)));
  double worst = 0.0;
  double worst_fraction = 0.0;
  for (const SpacedPoint& p : even.points) {
    EXPECT_EQ(p.s, static_cast<double>(p.index) * spacing);
    // Arc length parametrization of a circle: angle s / r. Position error <= arc error.
    const double angle = p.s / r;
    const Vec3 expected(r * std::cos(angle), r * std::sin(angle), 0.0);
    const double error = glm::length(p.position - expected);
    const double bound = p.error + rounding(4.0 * kPi);
    EXPECT_LE(error, bound) << p.index;
    worst = std::max(worst, error);
    worst_fraction = std::max(worst_fraction, error / bound);
  }
  std::printf(
      "circle spacing: %zu points, worst error %.3g, worst bound %.3g, worst fraction %.3g\n",
      even.points.size(), worst, even.worst_error, worst_fraction);
}

TEST(PiecesArcLength, spacing_counts_and_ties) {
  EXPECT_EQ(even_spacing_count(1.0, 0.25, false), 5u);  // 0, .25, .5, .75 and the end 1
  EXPECT_EQ(even_spacing_count(1.0, 0.25, true), 4u);   // the end is the start again
  EXPECT_EQ(even_spacing_count(1.0, 0.3, false), 5u);   // 0, .3, .6, .9 and 1
  EXPECT_EQ(even_spacing_count(1.0, 2.0, false), 2u);
  EXPECT_EQ(even_spacing_count(0.0, 1.0, true), 1u);
  EXPECT_THROW(even_spacing_count(1.0, 0.0, false), Error);
  EXPECT_THROW(even_spacing_count(1.0, NAN, false), Error);
  // A point exactly at a piece boundary belongs to the later piece at u = 0.
  const std::vector<BezierPiece> pieces = {polynomial_piece({Vec3(0, 0, 0), Vec3(1, 0, 0)}),
                                           polynomial_piece({Vec3(1, 0, 0), Vec3(2, 0, 0)})};
  const PiecesArcLength table(pieces, false);
  const ArcLocation at = table.locate(1.0);
  EXPECT_EQ(at.piece, 1u);
  EXPECT_EQ(at.u, 0.0);
  const ArcLocation end = table.locate(2.0);
  EXPECT_EQ(end.piece, 1u);
  EXPECT_EQ(end.u, 1.0);
}

TEST(PiecesArcLength, refusals) {
  EXPECT_THROW(PiecesArcLength({}, false), SplineError);
  std::vector<BezierPiece> bad = {polynomial_piece({Vec3(0, 0, 0), Vec3(NAN, 0, 0)})};
  EXPECT_THROW(PiecesArcLength(bad, false), SplineError);
  bad = {polynomial_piece({Vec3(0, 0, 0), Vec3(1, 0, 0)})};
  bad[0].points[1].w = 0.0;
  EXPECT_THROW(PiecesArcLength(bad, false), SplineError);
  const std::vector<BezierPiece> ok = {polynomial_piece({Vec3(0, 0, 0), Vec3(1, 0, 0)})};
  ArcLengthOptions options;
  options.tolerance = 0.0;
  EXPECT_THROW(PiecesArcLength(ok, false, options), Error);
  const PiecesArcLength table(ok, false);
  EXPECT_THROW(even_spacing(table, 1e-9, 1000), Error);
  EXPECT_THROW(table.arc_length_at(1, 0.0), Error);
}

}  // namespace
}  // namespace vks
