// Partition-of-unity and convex-hull properties of the blending weights w(u) = U . B.
//
// GIVEN the basis matrices and seeded random control points, THEN
//  - Bezier and B-spline weights are non-negative and sum to 1 on [0, 1], so each segment
//    stays inside the convex hull of its 4 control points;
//  - Catmull-Rom weights sum to 1 for every tension (affine invariance) but go negative,
//    so Catmull-Rom curves can leave the hull;
//  - every position-only basis commutes with affine maps of its points.
//
// Tolerances. A weight w_j = sum_i u^(3-i) B_ij is a sum of 4 products of magnitude <= |B_ij|,
// so its rounding error is <= ~4 eps sum_i |B_ij| and the sum of the 4 weights' error is
// <= ~8 eps sum_ij |B_ij|; the bounds below take a factor 2 on top. A curve point computed
// from data of magnitude M is within ~10 eps M (reference) or ~10 eps sum|B||G| (matrix
// form) of the exact cubic, so hull tests allow 32 eps times that magnitude.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "property_support.hpp"
#include "vkspline/core/basis.hpp"
#include "vkspline/core/conversion.hpp"
#include "vkspline/core/reference.hpp"
#include "vkspline/core/spline.hpp"

namespace vks::test {
namespace {

// The weights U . B at u: w_j = sum_i U_i B_ij (GLM: B_ij is m[j][i]).
std::array<double, 4> weights(const glm::dmat4& b, double u) {
  const double uu[4] = {u * u * u, u * u, u, 1.0};
  std::array<double, 4> w{};
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 4; ++i) w[static_cast<std::size_t>(j)] += uu[i] * b[j][i];
  }
  return w;
}

double abs_sum(const glm::dmat4& b) {
  double s = 0.0;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) s += std::abs(b[j][i]);
  }
  return s;
}

std::vector<Vec3> random_directions(std::uint32_t seed, std::size_t count) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Vec3> out;
  // The 6 axis directions first (the bounding box), then random unit vectors.
  for (int a = 0; a < 3; ++a) {
    Vec3 e(0.0);
    e[a] = 1.0;
    out.push_back(e);
    out.push_back(-e);
  }
  while (out.size() < count) {
    const double x = normal(rng);
    const double y = normal(rng);
    const double z = normal(rng);
    const Vec3 d(x, y, z);
    if (glm::length(d) > 1e-3) out.push_back(d / glm::length(d));
  }
  return out;
}

// Every sample inside the convex hull of ctrl, tested by support functions: for each unit
// direction d, dot(p, d) <= max_j dot(ctrl_j, d) + tol. The axis directions make this the
// bounding-box test; the random ones cut the box down towards the hull.
void check_in_hull(Tally& tally, const Vec3& p, const Segment& ctrl, const std::vector<Vec3>& dirs,
                   double tol, const std::string& what) {
  for (const Vec3& d : dirs) {
    double support = -std::numeric_limits<double>::infinity();
    for (const Vec3& c : ctrl) support = std::max(support, glm::dot(c, d));
    const double h = glm::dot(p, d);
    tally.check(h <= support + tol, [&] {
      std::ostringstream out;
      out << what << ": point " << str(p) << " leaves the hull along " << str(d) << " by "
          << h - support << " > tol " << tol;
      return out.str();
    });
  }
}

constexpr double kTensions[] = {0.0, 0.25, 0.5, 1.0, 2.0, -0.5};

}  // namespace

// GIVEN the Bezier and B-spline matrices, WHEN the weights U . B are taken at 1000+ values of
// u in [0, 1], THEN each weight is >= 0 and they sum to 1 (up to rounding of 4-term sums).
TEST(Partition, bezier_and_bspline_weights_are_nonnegative_and_sum_to_one) {
  Tally tally;
  for (BasisType basis : {BasisType::Bezier, BasisType::BSpline}) {
    const glm::dmat4 b = vks::basis_matrix(basis);
    const double tol = 16.0 * kEps * abs_sum(b);
    for (double u : u_samples(7, 1000, 1000)) {
      const auto w = weights(b, u);
      for (std::size_t j = 0; j < 4; ++j) {
        tally.check(w[j] >= -tol, [&] {
          return std::string(vks::basis_name(basis)) + " weight " + std::to_string(j) +
                 " at u=" + std::to_string(u) + " is " + std::to_string(w[j]);
        });
      }
      const double sum = w[0] + w[1] + w[2] + w[3];
      tally.check(std::abs(sum - 1.0) <= tol, [&] {
        std::ostringstream out;
        out << vks::basis_name(basis) << " weights at u=" << u << " sum to " << sum;
        return out.str();
      });
    }
  }
  tally.finish();
}

// GIVEN the B-spline matrix, THEN its weights are the known uniform cubic B-spline basis
// functions: ((1-u)^3, 3u^3 - 6u^2 + 4, -3u^3 + 3u^2 + 3u + 1, u^3) / 6, and the Bezier ones
// the Bernstein polynomials; in particular a weight vanishes only at the segment ends.
TEST(Partition, bezier_and_bspline_weights_are_the_bernstein_and_bspline_functions) {
  Tally tally;
  const glm::dmat4 bez = vks::basis_matrix(BasisType::Bezier);
  const glm::dmat4 bsp = vks::basis_matrix(BasisType::BSpline);
  for (double u : u_samples(8, 200, 200)) {
    const double v = 1.0 - u;
    const std::array<double, 4> bern = {v * v * v, 3.0 * u * v * v, 3.0 * u * u * v, u * u * u};
    const std::array<double, 4> bspl = {
        v * v * v / 6.0, (3.0 * u * u * u - 6.0 * u * u + 4.0) / 6.0,
        (-3.0 * u * u * u + 3.0 * u * u + 3.0 * u + 1.0) / 6.0, u * u * u / 6.0};
    const auto wz = weights(bez, u);
    const auto ws = weights(bsp, u);
    for (std::size_t j = 0; j < 4; ++j) {
      tally.check(std::abs(wz[j] - bern[j]) <= 16.0 * kEps * abs_sum(bez), [&] {
        return "bezier weight " + std::to_string(j) + " at u=" + std::to_string(u);
      });
      tally.check(std::abs(ws[j] - bspl[j]) <= 16.0 * kEps * abs_sum(bsp), [&] {
        return "bspline weight " + std::to_string(j) + " at u=" + std::to_string(u);
      });
    }
  }
  tally.finish();
}

// GIVEN random Bezier / B-spline control points, open and closed, WHEN each segment is sampled
// by the reference and by the matrix form, THEN every sample lies in the convex hull of the
// segment's 4 control points (bounding box plus 40 random support directions).
TEST(Partition, bezier_and_bspline_segments_stay_in_their_control_hull) {
  Tally tally;
  const auto dirs = random_directions(99, 46);
  std::uint32_t seed = 2001;
  for (BasisType basis : {BasisType::Bezier, BasisType::BSpline}) {
    for (bool closed : {false, true}) {
      for (std::size_t want : {3u, 4u, 7u, 16u}) {
        for (double scale : {1e-3, 1.0, 1e4}) {
          const std::size_t n = valid_count(basis, closed, want);
          const auto pts = random_points(seed++, n, scale, Vec3(0.3 * scale, 0.0, -2.0 * scale));
          const vks::Spline spline(pts, {basis, 0.5, closed});
          const vks::ReferenceEvaluator ref(spline);
          const glm::dmat4 b = vks::basis_matrix(basis);
          for (std::size_t k = 0; k < spline.segment_count(); ++k) {
            const Segment ctrl = spline.geometry(k);  // the segment's 4 control points
            const double tol_ref =
                32.0 * kEps * std::max(max_abs_of(ref.bezier(k)), max_abs_of(ctrl));
            const double tol_mat = 32.0 * kEps * matrix_magnitude(b, ctrl);
            std::ostringstream what;
            what << vks::basis_name(basis) << (closed ? " closed" : " open") << " n=" << n
                 << " scale=" << scale << " seg " << k;
            for (double u : u_samples(seed + 17, 64, 64)) {
              check_in_hull(tally, ref.at(k, u).position, ctrl, dirs, tol_ref,
                            what.str() + " ref u=" + std::to_string(u));
              check_in_hull(tally, vks::evaluate_matrix_form(b, ctrl, u).position, ctrl, dirs,
                            tol_mat, what.str() + " matrix u=" + std::to_string(u));
            }
          }
        }
      }
    }
  }
  tally.finish();
}

// GIVEN the Catmull-Rom matrix for several tensions, THEN its weights sum to 1 at every u
// (so the curve is affine invariant) ...
TEST(Partition, catmull_rom_weights_sum_to_one_for_every_tension) {
  Tally tally;
  for (double s : kTensions) {
    const glm::dmat4 b = vks::basis_matrix(BasisType::CatmullRom, s);
    const double tol = 16.0 * kEps * abs_sum(b);
    for (double u : u_samples(9, 500, 500)) {
      const auto w = weights(b, u);
      const double sum = w[0] + w[1] + w[2] + w[3];
      tally.check(std::abs(sum - 1.0) <= tol, [&] {
        std::ostringstream out;
        out << "catmull-rom s=" << s << " weights at u=" << u << " sum to " << sum;
        return out.str();
      });
    }
  }
  tally.finish();
}

// ... but, for any positive tension, the outer weights are negative inside the segment: the
// exact outer weights are w_0 = -s u (1-u)^2 and w_3 = -s u^2 (1-u), so at u = 1/2 both are
// -s/8. A Catmull-Rom curve is therefore not confined to its control hull.
TEST(Partition, catmull_rom_weights_go_negative_so_the_curve_can_leave_the_hull) {
  for (double s : {0.25, 0.5, 1.0, 2.0}) {
    const glm::dmat4 b = vks::basis_matrix(BasisType::CatmullRom, s);
    const double tol = 16.0 * kEps * abs_sum(b);
    bool some_negative = false;
    for (double u : u_samples(10, 100, 0)) {
      const auto w = weights(b, u);
      const double v = 1.0 - u;
      EXPECT_NEAR(w[0], -s * u * v * v, tol) << "s=" << s << " u=" << u;
      EXPECT_NEAR(w[3], -s * u * u * v, tol) << "s=" << s << " u=" << u;
      some_negative = some_negative || w[0] < -tol || w[3] < -tol;
    }
    EXPECT_TRUE(some_negative) << "s=" << s;
    const auto mid = weights(b, 0.5);
    EXPECT_NEAR(mid[0], -s / 8.0, tol);
    EXPECT_NEAR(mid[3], -s / 8.0, tol);
  }
  // And a concrete curve that leaves its hull: points on a zig-zag, the curve between p1 and
  // p2 bulges beyond the hull of p0..p3 along the zig-zag's axis.
  const vks::Spline zig({{0, 1, 0}, {1, 0, 0}, {2, 0, 0}, {3, 1, 0}},
                        {BasisType::CatmullRom, 0.5, false});
  const vks::ReferenceEvaluator ref(zig);
  EXPECT_LT(ref.at(0, 0.5).position.y, 0.0)
      << "expected the midpoint below y = 0, the hull's floor";
}

// GIVEN random points and a random affine map A x + v, WHEN a position-only basis (Bezier,
// B-spline, Catmull-Rom, natural) is built on the mapped points, THEN its curve is the mapped
// curve (the weights sum to 1 and the natural tangents are linear in the points); for Hermite
// the tangents map by A alone.
TEST(Partition, curves_commute_with_affine_maps_of_their_points) {
  Tally tally;
  std::mt19937 rng(31337);
  std::uniform_real_distribution<double> coef(-2.0, 2.0);
  std::uint32_t seed = 3001;
  for (BasisType basis : vks::kAllBases) {
    for (bool closed : {false, true}) {
      for (std::size_t want : {4u, 10u}) {
        glm::dmat3 a;
        for (int c = 0; c < 3; ++c) {
          for (int r = 0; r < 3; ++r) a[c][r] = coef(rng);
        }
        const double vx = coef(rng), vy = coef(rng), vz = coef(rng);
        const Vec3 v = 10.0 * Vec3(vx, vy, vz);
        const std::size_t n = valid_count(basis, closed, want);
        const auto pts = random_points(seed++, n, 1.0, Vec3(0.0));
        std::vector<Vec3> mapped(n);
        for (std::size_t i = 0; i < n; ++i) {
          const bool is_tangent = basis == BasisType::Hermite && i % 2 == 1;
          mapped[i] = a * pts[i] + (is_tangent ? Vec3(0.0) : v);
        }
        const vks::Spline s0(pts, {basis, 0.5, closed});
        const vks::Spline s1(mapped, {basis, 0.5, closed});
        const vks::ReferenceEvaluator r0(s0), r1(s1);
        // |A| <= 2 per entry, so |A x + v| <= 6 max|x| + |v|; both curves' rounding scales so.
        double mag = 0.0;
        for (std::size_t k = 0; k < r0.segment_count(); ++k) {
          mag = std::max({mag, max_abs_of(r0.bezier(k)), max_abs_of(r1.bezier(k))});
        }
        // The natural curve adds the tangent solve (condition number <= 3 for these diagonally
        // dominant matrices): a further factor of a few.
        const double tol = 256.0 * kEps * (6.0 * mag + max_abs(v));
        for (std::size_t k = 0; k < r0.segment_count(); ++k) {
          for (double u : {0.0, 0.125, 0.3, 0.5, 0.77, 1.0}) {
            const Vec3 want_p = a * r0.at(k, u).position + v;
            const Vec3 got = r1.at(k, u).position;
            tally.check(max_abs(got - want_p) <= tol, [&] {
              std::ostringstream out;
              out << vks::basis_name(basis) << (closed ? " closed" : " open") << " n=" << n
                  << " seg " << k << " u=" << u << ": got " << str(got) << " want " << str(want_p);
              return out.str();
            });
          }
        }
      }
    }
  }
  tally.finish();
}

}  // namespace vks::test
