// Change-of-basis, solver and parameterisation properties.
//
// GIVEN seeded random geometry, THEN
//  - to_bezier / from_bezier and to_power / from_power are inverse to each other;
//  - for every basis the matrix route to_bezier(B, geometry(k)) gives the same Bezier points
//    as the geometric route Spline::bezier(k) (tangents, Boehm blending), and
//    evaluate_matrix_form(B, G) agrees with de Casteljau on those points;
//  - Catmull-Rom at tension 0 has a singular matrix: from_bezier / from_power say nullopt;
//  - the tridiagonal and cyclic solvers satisfy their equations, and the natural tangents
//    satisfy the natural-spline equations;
//  - at_global(k + u) is at(k, u), clamps outside [0, segments], and t = segments is the end.
//
// Tolerances. A product M . G (4 terms of |M_ij| |G_j|) is within ~4 eps sum_j |M_ij| |G_j| of
// exact; a chain of two such products and an inverse (GLM's cofactor inverse, error ~ a few
// eps per entry times the matrix's condition number) stays within a few tens of eps times
// the magnitude |P| |G| (|P| the entry-wise absolute matrix), times the condition number
// kappa(P) for a round trip. The bounds below are 64 eps (or 64 eps kappa) times that
// magnitude. Solver residuals: Thomas on a diagonally dominant matrix is backward stable,
// |r_i| <= ~ 8 eps (|a_i||x_i-1| + |b_i||x_i| + |c_i||x_i+1| + |d_i|); the bound is 32 eps
// (64 for the Sherman-Morrison cyclic solve, which adds one more solve and a rank-1 update).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/matrix.hpp>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/tridiagonal.hpp"
#include "property_support.hpp"
#include "vkspline/core/basis.hpp"
#include "vkspline/core/conversion.hpp"
#include "vkspline/core/reference.hpp"
#include "vkspline/core/spline.hpp"

namespace vks::test {
namespace {

Segment random_segment(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> coord(-1.0, 1.0);
  Segment s{};
  for (Vec3& v : s) {
    const double x = coord(rng);
    const double y = coord(rng);
    const double z = coord(rng);
    v = scale * Vec3(x, y, z);
  }
  return s;
}

// max_i sum_j |M_ij| max|G_j|: the magnitude of the rows of M . G's rounding error.
double product_magnitude(const glm::dmat4& m, const Segment& g) {
  double out = 0.0;
  for (int i = 0; i < 4; ++i) {
    double row = 0.0;
    for (int j = 0; j < 4; ++j) row += std::abs(m[j][i]) * max_abs(g[static_cast<std::size_t>(j)]);
    out = std::max(out, row);
  }
  return out;
}

double inf_norm(const glm::dmat4& m) {
  double out = 0.0;
  for (int i = 0; i < 4; ++i) {
    double row = 0.0;
    for (int j = 0; j < 4; ++j) row += std::abs(m[j][i]);
    out = std::max(out, row);
  }
  return out;
}

double condition(const glm::dmat4& m) {
  return inf_norm(m) * inf_norm(glm::inverse(m));
}

// The exact Bezier-point form of the basis matrix, from its definition (independent of
// conversion.cpp): Mbez^-1 = [[0,0,0,1],[0,0,1/3,1],[0,1/3,2/3,1],[1,1,1,1]] (rows).
glm::dmat4 bezier_inverse_rows() {
  glm::dmat4 m(0.0);
  const double rows[4][4] = {
      {0, 0, 0, 1}, {0, 0, 1.0 / 3.0, 1}, {0, 1.0 / 3.0, 2.0 / 3.0, 1}, {1, 1, 1, 1}};
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) m[j][i] = rows[i][j];
  }
  return m;
}

struct Case {
  BasisType basis;
  double tension;
};
const Case kInvertibleCases[] = {{BasisType::Hermite, 0.5},    {BasisType::Bezier, 0.5},
                                 {BasisType::CatmullRom, 0.5}, {BasisType::CatmullRom, 0.25},
                                 {BasisType::CatmullRom, 1.0}, {BasisType::CatmullRom, 2.0},
                                 {BasisType::BSpline, 0.5},    {BasisType::Natural, 0.5}};

std::string label(const Case& c) {
  std::ostringstream out;
  out << vks::basis_name(c.basis) << " tension=" << c.tension;
  return out.str();
}

// 20 random segments G at each of three scales, drawn from rng, go through round_trip
// (G -> the `form` -> G, nullopt where from_<form> refuses): each must come back within
// 64 eps kappa |G|.
template <typename RoundTrip>
void check_round_trips(Tally& tally, std::mt19937& rng, const Case& c, double kappa,
                       const std::string& form, const RoundTrip& round_trip) {
  for (double scale : {1e-4, 1.0, 1e6}) {
    for (int trial = 0; trial < 20; ++trial) {
      const Segment g = random_segment(rng, scale);
      const std::optional<Segment> back = round_trip(g);
      tally.check(back.has_value(),
                  [&] { return label(c) + ": from_" + form + " returned nullopt"; });
      if (!back) continue;
      const double tol = 64.0 * kEps * kappa * max_abs_of(g);
      for (std::size_t r = 0; r < 4; ++r) {
        check_near(tally, (*back)[r], g[r], tol,
                   label(c) + " " + form + " round trip row " + std::to_string(r));
      }
    }
  }
}

}  // namespace

// GIVEN the Bezier matrix, THEN its inverse is the known matrix of Bezier points of the power
// basis: a sanity anchor for every conversion below.
TEST(Conversion, bezier_matrix_inverse_is_the_known_matrix) {
  const glm::dmat4 prod = vks::basis_matrix(BasisType::Bezier) * bezier_inverse_rows();
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r)
      EXPECT_NEAR(prod[c][r], c == r ? 1.0 : 0.0, 16.0 * kEps) << r << "," << c;
  }
}

// GIVEN every invertible basis and random geometry G, WHEN G goes to Bezier points and back,
// THEN it comes back (within kappa eps); and likewise through the power basis.
TEST(Conversion, to_bezier_then_from_bezier_round_trips) {
  Tally tally;
  std::mt19937 rng(11);
  for (const Case& c : kInvertibleCases) {
    const glm::dmat4 b = vks::basis_matrix(c.basis, c.tension);
    const glm::dmat4 p = bezier_inverse_rows() * b;  // G -> Z
    tally.check(std::abs(glm::determinant(b)) > 0.0,
                [&] { return label(c) + " has a zero determinant"; });
    check_round_trips(tally, rng, c, condition(p), "bezier",
                      [&](const Segment& g) { return vks::from_bezier(b, vks::to_bezier(b, g)); });
  }
  tally.finish();
}

TEST(Conversion, to_power_then_from_power_round_trips) {
  Tally tally;
  std::mt19937 rng(12);
  for (const Case& c : kInvertibleCases) {
    const glm::dmat4 b = vks::basis_matrix(c.basis, c.tension);
    check_round_trips(tally, rng, c, condition(b), "power",
                      [&](const Segment& g) { return vks::from_power(b, vks::to_power(b, g)); });
  }
  tally.finish();
}

// GIVEN a curve of any basis, open and closed, WHEN segment k's geometry goes through the
// basis matrix to Bezier points, THEN they equal Spline::bezier(k): the matrix route (what the
// GPU evaluates) and the geometric route (what the reference evaluates) are the same cubic.
TEST(Conversion, matrix_route_and_geometric_route_give_the_same_bezier_points) {
  Tally tally;
  std::uint32_t seed = 9001;
  for (const Case& c : kInvertibleCases) {
    for (bool closed : {false, true}) {
      for (std::size_t want : {3u, 4u, 7u, 13u}) {
        for (double scale : {1e-3, 1.0, 1e4}) {
          const std::size_t n = valid_count(c.basis, closed, want);
          const vks::Spline spline(random_points(seed++, n, scale, Vec3(scale, 0.0, 0.0)),
                                   {c.basis, c.tension, closed});
          const glm::dmat4 b = vks::basis_matrix(c.basis, c.tension);
          const glm::dmat4 p = bezier_inverse_rows() * b;
          for (std::size_t k = 0; k < spline.segment_count(); ++k) {
            const Segment g = spline.geometry(k);
            const Segment via_matrix = vks::to_bezier(b, g);
            const Segment via_geometry = spline.bezier(k);
            const double tol =
                64.0 * kEps * std::max(product_magnitude(p, g), max_abs_of(via_geometry));
            for (std::size_t r = 0; r < 4; ++r) {
              std::ostringstream what;
              what << label(c) << (closed ? " closed" : " open") << " n=" << n << " scale=" << scale
                   << " seg " << k << " bezier point " << r;
              check_near(tally, via_matrix[r], via_geometry[r], tol, what.str());
            }
          }
        }
      }
    }
  }
  tally.finish();
}

// GIVEN a curve of any basis, WHEN a segment is evaluated by the matrix form U . B . G and by
// de Casteljau on its Bezier points, THEN position, first and second derivative agree to
// within 1e-12 of the data's magnitude (the derived bound is ~1e-14).
TEST(Conversion, evaluate_matrix_form_equals_de_casteljau_on_the_bezier_form) {
  Tally tally;
  std::uint32_t seed = 9501;
  std::mt19937 urng(5);
  std::uniform_real_distribution<double> udist(0.0, 1.0);
  for (const Case& c : kInvertibleCases) {
    for (bool closed : {false, true}) {
      for (double scale : {1e-3, 1.0, 1e4}) {
        const std::size_t n = valid_count(c.basis, closed, 10);
        const vks::Spline spline(random_points(seed++, n, scale, Vec3(0.0)),
                                 {c.basis, c.tension, closed});
        const glm::dmat4 b = vks::basis_matrix(c.basis, c.tension);
        for (std::size_t k = 0; k < spline.segment_count(); ++k) {
          const Segment g = spline.geometry(k);
          const Segment z = spline.bezier(k);
          const double mag = std::max(matrix_magnitude(b, g), max_abs_of(z));
          const double tol = std::min(1e-12, 256.0 * kEps) * mag;
          for (int i = 0; i <= 8; ++i) {
            const double u = i < 8 ? static_cast<double>(i) / 7.0 : udist(urng);
            const vks::CurvePoint m = vks::evaluate_matrix_form(b, g, u);
            const vks::CurvePoint d = vks::de_casteljau(z, u);
            std::ostringstream what;
            what << label(c) << (closed ? " closed" : " open") << " scale=" << scale << " seg " << k
                 << " u=" << u;
            check_near(tally, m.position, d.position, tol, what.str() + " position");
            check_near(tally, m.d1, d.d1, 3.0 * tol, what.str() + " d1");
            check_near(tally, m.d2, d.d2, 6.0 * tol, what.str() + " d2");
          }
        }
      }
    }
  }
  tally.finish();
}

// GIVEN Catmull-Rom at tension 0 (every tangent zero), THEN its matrix is singular (it only
// reaches cubics with zero end tangents), so from_bezier and from_power answer nullopt.
TEST(Conversion, catmull_rom_with_zero_tension_is_singular_so_from_bezier_is_nullopt) {
  const glm::dmat4 b0 = vks::basis_matrix(BasisType::CatmullRom, 0.0);
  EXPECT_EQ(glm::determinant(b0), 0.0);
  std::mt19937 rng(13);
  const Segment z = random_segment(rng, 1.0);
  EXPECT_FALSE(vks::from_bezier(b0, z).has_value());
  EXPECT_FALSE(vks::from_power(b0, z).has_value());
  // The singular matrix still converts forwards: the cubic from p1 to p2 with zero end
  // tangents has Bezier points (p1, p1, p2, p2).
  const Segment g = random_segment(rng, 1.0);
  const Segment bz = vks::to_bezier(b0, g);
  EXPECT_LE(max_abs(bz[0] - g[1]), 16.0 * kEps);
  EXPECT_LE(max_abs(bz[1] - g[1]), 16.0 * kEps);
  EXPECT_LE(max_abs(bz[2] - g[2]), 16.0 * kEps);
  EXPECT_LE(max_abs(bz[3] - g[2]), 16.0 * kEps);
}

// GIVEN Catmull-Rom with a non-zero tension s, THEN its matrix is invertible with
// det B(s) = s^2: B(s) = B_H . T(s) with T(s) the map (p0..p3) -> (p1, p2, s(p2-p0),
// s(p3-p1)), det B_H = -1 and det T(s) = -s^2. Small tensions are ill-conditioned but
// invertible, so from_bezier answers.
TEST(Conversion, catmull_rom_with_nonzero_tension_is_invertible_with_determinant_tension_squared) {
  std::mt19937 rng(14);
  const Segment z = random_segment(rng, 1.0);
  for (double s : {1e-3, 0.1, 0.25, 0.5, 1.0, 2.0, -0.5}) {
    const glm::dmat4 b = vks::basis_matrix(BasisType::CatmullRom, s);
    // GLM's cofactor determinant: sums of products of entries of magnitude <= 3 max(1, |s|).
    EXPECT_NEAR(glm::determinant(b), s * s,
                64.0 * kEps * std::pow(3.0 * std::max(1.0, std::abs(s)), 4.0))
        << "tension " << s;
    EXPECT_TRUE(vks::from_bezier(b, z).has_value()) << "tension " << s;
    EXPECT_TRUE(vks::from_power(b, z).has_value()) << "tension " << s;
  }
}

// GIVEN Catmull-Rom with a tiny but non-zero tension (1e-6, 1e-7), THEN B is not singular: its
// condition number is only ~36/s (<= 4e8, leaving 8 of double's 16 digits), so from_bezier
// and from_power must answer, and the round trip holds within 64 eps kappa. (A threshold on
// det B = s^2, which shrinks quadratically while kappa grows only linearly, misjudges this.)
TEST(Conversion, from_bezier_answers_for_every_nonsingular_catmull_rom) {
  std::mt19937 rng(15);
  for (double s : {1e-6, 1e-7}) {
    const glm::dmat4 b = vks::basis_matrix(BasisType::CatmullRom, s);
    const double kappa = condition(bezier_inverse_rows() * b);
    EXPECT_LT(condition(b), 100.0 / s) << "tension " << s;
    const Segment g = random_segment(rng, 1.0);
    const std::optional<Segment> back = vks::from_bezier(b, vks::to_bezier(b, g));
    EXPECT_TRUE(back.has_value()) << "tension " << s << " (det " << glm::determinant(b)
                                  << ", kappa " << condition(b) << ") was called singular";
    if (!back) continue;
    for (std::size_t r = 0; r < 4; ++r) {
      EXPECT_LE(max_abs((*back)[r] - g[r]), 64.0 * kEps * kappa * max_abs_of(g))
          << "tension " << s << " row " << r;
    }
    EXPECT_TRUE(vks::from_power(b, vks::to_power(b, g)).has_value()) << "tension " << s;
  }
}

// GIVEN random strictly diagonally dominant systems (random signs, sizes 1..200), WHEN
// solve_tridiagonal runs, THEN every equation a_i x_i-1 + b_i x_i + c_i x_i+1 = d_i holds.
TEST(Conversion, tridiagonal_solver_satisfies_its_equations) {
  Tally tally;
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> off(-1.0, 1.0), margin(0.05, 2.0), coin(0.0, 1.0);
  for (std::size_t n : {1u, 2u, 3u, 4u, 7u, 50u, 200u}) {
    for (double scale : {1e-6, 1.0, 1e8}) {
      std::vector<double> a(n), b(n), c(n);
      for (std::size_t i = 0; i < n; ++i) {
        a[i] = i > 0 ? off(rng) : 0.0;
        c[i] = i + 1 < n ? off(rng) : 0.0;
        const double diag = std::abs(a[i]) + std::abs(c[i]) + margin(rng);
        b[i] = coin(rng) < 0.3 ? -diag : diag;
      }
      const auto d = random_points(static_cast<std::uint32_t>(n * 7 + 1), n, scale, Vec3(0.0));
      const auto x = vks::solve_tridiagonal(a, b, c, d);
      ASSERT_EQ(x.size(), n);
      for (std::size_t i = 0; i < n; ++i) {
        Vec3 lhs = b[i] * x[i];
        double mag = std::abs(b[i]) * max_abs(x[i]) + max_abs(d[i]);
        if (i > 0) {
          lhs += a[i] * x[i - 1];
          mag += std::abs(a[i]) * max_abs(x[i - 1]);
        }
        if (i + 1 < n) {
          lhs += c[i] * x[i + 1];
          mag += std::abs(c[i]) * max_abs(x[i + 1]);
        }
        check_near(tally, lhs, d[i], 32.0 * kEps * mag,
                   "tridiagonal n=" + std::to_string(n) + " row " + std::to_string(i));
      }
    }
  }
  tally.finish();
}

// GIVEN random strictly diagonally dominant cyclic systems (a_0 couples x_0 to x_n-1, c_n-1
// couples x_n-1 to x_0; n >= 3; diagonals of either sign), WHEN solve_cyclic_tridiagonal
// runs, THEN every equation holds, the wrapped ones included.
TEST(Conversion, cyclic_tridiagonal_solver_satisfies_its_equations) {
  Tally tally;
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> off(-1.0, 1.0), margin(0.05, 2.0), coin(0.0, 1.0);
  for (std::size_t n : {3u, 4u, 5u, 8u, 50u, 200u}) {
    for (double scale : {1e-6, 1.0, 1e8}) {
      for (int trial = 0; trial < 4; ++trial) {
        std::vector<double> a(n), b(n), c(n);
        for (std::size_t i = 0; i < n; ++i) {
          a[i] = off(rng);
          c[i] = off(rng);
          const double diag = std::abs(a[i]) + std::abs(c[i]) + margin(rng);
          b[i] = coin(rng) < 0.3 ? -diag : diag;
        }
        const auto d =
            random_points(static_cast<std::uint32_t>(n * 13 + static_cast<std::size_t>(trial)), n,
                          scale, Vec3(0.0));
        const auto x = vks::solve_cyclic_tridiagonal(a, b, c, d);
        ASSERT_EQ(x.size(), n);
        for (std::size_t i = 0; i < n; ++i) {
          const std::size_t prev = (i + n - 1) % n, next = (i + 1) % n;
          const Vec3 lhs = a[i] * x[prev] + b[i] * x[i] + c[i] * x[next];
          const double mag = std::abs(a[i]) * max_abs(x[prev]) + std::abs(b[i]) * max_abs(x[i]) +
                             std::abs(c[i]) * max_abs(x[next]) + max_abs(d[i]);
          check_near(tally, lhs, d[i], 64.0 * kEps * mag,
                     "cyclic n=" + std::to_string(n) + " trial " + std::to_string(trial) + " row " +
                         std::to_string(i) + " b0=" + std::to_string(b[0]));
        }
      }
    }
  }
  tally.finish();
}

// GIVEN random points, THEN the natural tangents satisfy the natural-spline equations: open
// 2D_0 + D_1 = 3(p_1 - p_0), D_i-1 + 4D_i + D_i+1 = 3(p_i+1 - p_i-1), D_n-2 + 2D_n-1 =
// 3(p_n-1 - p_n-2); closed the periodic rows D_i-1 + 4D_i + D_i+1 = 3(p_i+1 - p_i-1) mod n.
TEST(Conversion, natural_tangents_satisfy_the_natural_spline_equations) {
  Tally tally;
  for (bool closed : {false, true}) {
    for (std::size_t n : {2u, 3u, 4u, 5u, 9u, 64u}) {
      if (closed && n < 3) continue;
      for (double scale : {1e-3, 1.0, 1e5}) {
        const auto p =
            random_points(static_cast<std::uint32_t>(n * 31), n, scale, Vec3(0.5 * scale));
        const auto dd = vks::natural_tangents(p, closed);
        ASSERT_EQ(dd.size(), n);
        const double mag = 6.0 * max_abs_of(dd) + 6.0 * max_abs_of(p);
        for (std::size_t i = 0; i < n; ++i) {
          Vec3 lhs, rhs;
          if (closed) {
            const std::size_t prev = (i + n - 1) % n, next = (i + 1) % n;
            lhs = dd[prev] + 4.0 * dd[i] + dd[next];
            rhs = 3.0 * (p[next] - p[prev]);
          } else if (i == 0) {
            lhs = 2.0 * dd[0] + dd[1];
            rhs = 3.0 * (p[1] - p[0]);
          } else if (i == n - 1) {
            lhs = dd[n - 2] + 2.0 * dd[n - 1];
            rhs = 3.0 * (p[n - 1] - p[n - 2]);
          } else {
            lhs = dd[i - 1] + 4.0 * dd[i] + dd[i + 1];
            rhs = 3.0 * (p[i + 1] - p[i - 1]);
          }
          check_near(tally, lhs, rhs, 32.0 * kEps * mag,
                     std::string(closed ? "closed" : "open") + " n=" + std::to_string(n) + " row " +
                         std::to_string(i));
        }
      }
    }
  }
  tally.finish();
}

// GIVEN a curve, WHEN evaluated at the global parameter t = k + u, THEN at_global(t) is
// at(k, u): exactly for dyadic u (k + u is then exact), within the rounding of t - k times
// the speed otherwise; t = segments gives the last point, and t outside is clamped.
TEST(Conversion, at_global_agrees_with_at_and_clamps) {
  Tally tally;
  std::mt19937 urng(41);
  std::uniform_real_distribution<double> udist(0.0, 1.0);
  std::uint32_t seed = 9901;
  for (BasisType basis : vks::kAllBases) {
    for (bool closed : {false, true}) {
      const std::size_t n = valid_count(basis, closed, 14);
      const vks::Spline spline(random_points(seed++, n, 5.0, Vec3(0.0)), {basis, 0.5, closed});
      const vks::ReferenceEvaluator ref(spline);
      const std::size_t segs = ref.segment_count();
      const double count = static_cast<double>(segs);
      const std::string what = std::string(vks::basis_name(basis)) + (closed ? " closed" : " open");
      double speed = 0.0, mag = 0.0;
      for (std::size_t k = 0; k < segs; ++k) {
        mag = std::max(mag, max_abs_of(ref.bezier(k)));
        for (double u : {0.0, 0.5, 1.0}) speed = std::max(speed, max_abs(ref.at(k, u).d1));
      }
      // |p'| over a cubic segment is bounded by 3 * (largest Bezier point difference) <= 6 mag.
      speed = std::max(speed, 6.0 * mag);
      for (std::size_t k = 0; k < segs; ++k) {
        for (int i = 0; i < 64; ++i) {
          const double u = static_cast<double>(i) / 64.0;
          const double t = static_cast<double>(k) + u;
          const vks::CurvePoint g = ref.at_global(t);
          const vks::CurvePoint l = ref.at(k, u);
          tally.check(g.position == l.position && g.d1 == l.d1 && g.d2 == l.d2, [&] {
            return what + " at_global(" + std::to_string(t) + ") differs from at(" +
                   std::to_string(k) + ", " + std::to_string(u) + ")";
          });
        }
        for (int i = 0; i < 8; ++i) {
          const double u = udist(urng);
          const double t = static_cast<double>(k) + u;
          if (t >= count) continue;
          // t - k rounds by at most eps * (k + 1); the position moves by speed times that.
          const double tol = speed * kEps * (count + 1.0) + 32.0 * kEps * mag;
          const std::size_t kk = static_cast<std::size_t>(std::floor(t));
          check_near(tally, ref.at_global(t).position,
                     ref.at(kk, t - static_cast<double>(kk)).position, 32.0 * kEps * mag,
                     what + " at_global vs at(floor t, t - floor t)");
          check_near(tally, ref.at_global(t).position, ref.at(k, u).position, tol,
                     what + " at_global(k + u)");
        }
      }
      const Vec3 end = ref.at(segs - 1, 1.0).position;
      const Vec3 start = ref.at(0, 0.0).position;
      tally.check(ref.at_global(count).position == end,
                  [&] { return what + " t = segments is not the last point"; });
      tally.check(ref.at_global(count + 0.5).position == end,
                  [&] { return what + " t > segments not clamped"; });
      tally.check(ref.at_global(1e9).position == end,
                  [&] { return what + " t = 1e9 not clamped"; });
      tally.check(ref.at_global(-0.25).position == start,
                  [&] { return what + " t < 0 not clamped"; });
      tally.check(ref.at_global(-1e9).position == start,
                  [&] { return what + " t = -1e9 not clamped"; });
      tally.check(ref.at_global(0.0).position == start,
                  [&] { return what + " t = 0 is not the first point"; });
    }
  }
  tally.finish();
}

}  // namespace vks::test
