// The reference and the matrix form against independent oracles.
//
// GLM's <glm/gtx/spline.hpp> is an implementation written elsewhere:
//  - glm::catmullRom(v1, v2, v3, v4, s) = ((-s^3 + 2s^2 - s) v1 + (3s^3 - 5s^2 + 2) v2
//      + (-3s^3 + 4s^2 + s) v3 + (s^3 - s^2) v4) / 2: the standard Catmull-Rom through v2..v3
//      with tangents (v3 - v1)/2 and (v4 - v2)/2, i.e. our tension 0.5;
//  - glm::hermite(v1, t1, v2, t2, s): the cubic Hermite from v1 to v2 with end tangents t1, t2;
//  - glm::cubic(a, b, c, d, s) = ((a s + b) s + c) s + d: the power form, which checks to_power.
// Bezier and B-spline have no GLM oracle; they are checked against the Bernstein polynomials
// and the B-spline basis functions written out here. Derivatives are checked against central
// finite differences of the reference.
//
// Tolerances. Every oracle and every route is a sum of a few products of weights of
// magnitude <= ~3 with data of magnitude M: each is within ~10 eps M' of the exact cubic,
// where M' sums |weight| |data|; comparisons allow 64 eps times the larger such magnitude.
#define GLM_ENABLE_EXPERIMENTAL
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/gtx/spline.hpp>
#include <glm/vec4.hpp>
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
  std::uint32_t seed = 12001;
  for (std::size_t want : {4u, 7u, 20u}) {
    for (double scale : {1e-3, 1.0, 1e4}) out.push_back({seed++, want, scale, Vec3(0.0)});
  }
  out.push_back({seed++, 10, 1.0, Vec3(300.0, -100.0, 50.0)});
  return out;
}

// The oracle for any basis' segment k at u, from its definition and GLM where GLM has one.
Vec3 oracle_position(const vks::Spline& spline, std::size_t k, double u) {
  const auto pts = spline.points();
  const std::size_t n = pts.size();
  auto at = [&](std::size_t i) { return pts[i % n]; };
  const double s = spline.spec().tension;
  const double v = 1.0 - u;
  switch (spline.spec().basis) {
    case BasisType::CatmullRom:
      return glm::hermite(at(k + 1), s * (at(k + 2) - at(k)), at(k + 2),
                          s * (at(k + 3) - at(k + 1)), u);
    case BasisType::Hermite:
      return glm::hermite(at(2 * k), at(2 * k + 1), at(2 * k + 2), at(2 * k + 3), u);
    case BasisType::Natural: {
      const auto d = spline.natural_tangents();
      return glm::hermite(pts[k], d[k], pts[(k + 1) % n], d[(k + 1) % n], u);
    }
    case BasisType::Bezier:
      return v * v * v * at(3 * k) + 3.0 * u * v * v * at(3 * k + 1) +
             3.0 * u * u * v * at(3 * k + 2) + u * u * u * at(3 * k + 3);
    case BasisType::BSpline:
      return (v * v * v * at(k) + (3.0 * u * u * u - 6.0 * u * u + 4.0) * at(k + 1) +
              (-3.0 * u * u * u + 3.0 * u * u + 3.0 * u + 1.0) * at(k + 2) +
              u * u * u * at(k + 3)) /
             6.0;
  }
  return Vec3(0.0);
}

// The largest data magnitude the oracle reads for segment k (points, and tangents scaled).
double oracle_magnitude(const vks::Spline& spline) {
  double m = max_abs_of(spline.points()) * std::max(1.0, 3.0 * std::abs(spline.spec().tension));
  if (spline.spec().basis == BasisType::Natural)
    m = std::max(m, max_abs_of(spline.natural_tangents()));
  return m;
}

// Segment by segment, the reference and the matrix form U . B . G of `spline` against
// oracle_position at the u samples of u_seed. `what` names the curve.
void check_against_oracle(Tally& tally, const vks::Spline& spline, const glm::dmat4& b,
                          const std::string& what, std::uint32_t u_seed) {
  const vks::ReferenceEvaluator ref(spline);
  for (std::size_t k = 0; k < ref.segment_count(); ++k) {
    const Segment g = spline.geometry(k);
    const double tol =
        64.0 * kEps *
        std::max({reference_magnitude(ref), matrix_magnitude(b, g), oracle_magnitude(spline)});
    const std::string seg = what + " seg " + std::to_string(k);
    for (double u : u_samples(u_seed)) {
      const Vec3 want = oracle_position(spline, k, u);
      check_near(tally, ref.at(k, u).position, want, tol, seg + " ref u=" + std::to_string(u));
      check_near(tally, vks::evaluate_matrix_form(b, g, u).position, want, tol,
                 seg + " matrix u=" + std::to_string(u));
    }
  }
}

constexpr double kTensions[] = {0.25, 0.5, 1.0, 2.0, -0.5};

}  // namespace

// GIVEN random points, WHEN a Catmull-Rom curve of the default tension 0.5 is evaluated by
// the reference, THEN it equals glm::catmullRom(p_k, p_k+1, p_k+2, p_k+3, u).
TEST(Oracle, reference_catmull_rom_matches_glm_catmull_rom) {
  Tally tally;
  for (const Scenario& sc : scenarios()) {
    for (bool closed : {false, true}) {
      const std::size_t n = valid_count(BasisType::CatmullRom, closed, sc.want);
      const auto pts = random_points(sc.seed, n, sc.scale, sc.offset);
      const vks::Spline spline(pts, {BasisType::CatmullRom, 0.5, closed});
      const vks::ReferenceEvaluator ref(spline);
      const double tol = 64.0 * kEps * std::max(reference_magnitude(ref), 2.0 * max_abs_of(pts));
      for (std::size_t k = 0; k < ref.segment_count(); ++k) {
        for (double u : u_samples(sc.seed + static_cast<std::uint32_t>(k))) {
          const Vec3 want =
              glm::catmullRom(pts[k % n], pts[(k + 1) % n], pts[(k + 2) % n], pts[(k + 3) % n], u);
          check_near(tally, ref.at(k, u).position, want, tol,
                     label(BasisType::CatmullRom, closed, n, sc.scale, 0.5) + " seg " +
                         std::to_string(k) + " u=" + std::to_string(u));
        }
      }
    }
  }
  tally.finish();
}

// GIVEN random points, WHEN a Catmull-Rom curve of tension 0.5 is evaluated in the matrix
// form U . B . G (the GPU's formula), THEN it also equals glm::catmullRom.
TEST(Oracle, matrix_form_catmull_rom_matches_glm_catmull_rom) {
  Tally tally;
  const glm::dmat4 b = vks::basis_matrix(BasisType::CatmullRom, 0.5);
  for (const Scenario& sc : scenarios()) {
    for (bool closed : {false, true}) {
      const std::size_t n = valid_count(BasisType::CatmullRom, closed, sc.want);
      const auto pts = random_points(sc.seed, n, sc.scale, sc.offset);
      const vks::Spline spline(pts, {BasisType::CatmullRom, 0.5, closed});
      for (std::size_t k = 0; k < spline.segment_count(); ++k) {
        const Segment g = spline.geometry(k);
        const double tol = 64.0 * kEps * std::max(matrix_magnitude(b, g), 2.0 * max_abs_of(pts));
        for (double u : u_samples(sc.seed + static_cast<std::uint32_t>(k))) {
          const Vec3 want = glm::catmullRom(g[0], g[1], g[2], g[3], u);
          check_near(tally, vks::evaluate_matrix_form(b, g, u).position, want, tol,
                     label(BasisType::CatmullRom, closed, n, sc.scale, 0.5) + " seg " +
                         std::to_string(k) + " u=" + std::to_string(u));
        }
      }
    }
  }
  tally.finish();
}

// GIVEN the Catmull-Rom matrix at tension 0.5, THEN its weights U . B are GLM's: feeding
// glm::catmullRom the unit vectors e0..e3 of R^4 returns exactly the weight vector.
// This pins a wrong matrix entry down to its row and column.
TEST(Oracle, catmull_rom_weights_match_glm_weights) {
  const glm::dmat4 b = vks::basis_matrix(BasisType::CatmullRom, 0.5);
  const glm::dvec4 e0(1, 0, 0, 0), e1(0, 1, 0, 0), e2(0, 0, 1, 0), e3(0, 0, 0, 1);
  for (double u : u_samples(77)) {
    const glm::dvec4 want = glm::catmullRom(e0, e1, e2, e3, u);
    const glm::dvec4 uu(u * u * u, u * u, u, 1.0);
    for (int j = 0; j < 4; ++j) {
      double w = 0.0;
      for (int i = 0; i < 4; ++i) w += uu[i] * b[j][i];
      EXPECT_NEAR(w, want[j], 32.0 * kEps) << "weight " << j << " at u=" << u;
    }
  }
  // The matrix itself: column j holds the power coefficients (u^3, u^2, u, 1) of GLM's
  // weight f_j+1 / 2: (-1, 2, -1, 0), (3, -5, 0, 2), (-3, 4, 1, 0), (1, -1, 0, 0), halved.
  const double rows[4][4] = {
      {-0.5, 1.5, -1.5, 0.5}, {1.0, -2.5, 2.0, -0.5}, {-0.5, 0.0, 0.5, 0.0}, {0.0, 1.0, 0.0, 0.0}};
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j)
      EXPECT_NEAR(b[j][i], rows[i][j], 4.0 * kEps) << "B(0.5) row " << i << " column " << j;
  }
}

// GIVEN any tension s, THEN the Catmull-Rom matrix is B(s) = B_H . T(s) with T(s) mapping
// (p0, p1, p2, p3) to the Hermite data (p1, p2, s (p2 - p0), s (p3 - p1)): its definition.
TEST(Oracle, catmull_rom_matrix_is_hermite_matrix_times_tangent_map) {
  const glm::dmat4 h = vks::basis_matrix(BasisType::Hermite);
  for (double s : {0.0, 0.25, 0.5, 1.0, 2.0, -0.5}) {
    glm::dmat4 t(0.0);          // t[col][row]
    t[1][0] = 1.0;              // row 0: p1
    t[2][1] = 1.0;              // row 1: p2
    t[0][2] = -s, t[2][2] = s;  // row 2: s (p2 - p0)
    t[1][3] = -s, t[3][3] = s;  // row 3: s (p3 - p1)
    const glm::dmat4 want = h * t;
    const glm::dmat4 got = vks::basis_matrix(BasisType::CatmullRom, s);
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) {
        EXPECT_NEAR(got[j][i], want[j][i], 16.0 * kEps * std::max(1.0, std::abs(s)))
            << "tension " << s << " row " << i << " column " << j;
      }
    }
  }
}

// GIVEN random points and any tension s, THEN the reference and the matrix form equal
// glm::hermite(p_k+1, s (p_k+2 - p_k), p_k+2, s (p_k+3 - p_k+1), u).
TEST(Oracle, catmull_rom_of_any_tension_matches_glm_hermite) {
  Tally tally;
  for (const Scenario& sc : scenarios()) {
    for (bool closed : {false, true}) {
      for (double s : kTensions) {
        const std::size_t n = valid_count(BasisType::CatmullRom, closed, sc.want);
        const vks::Spline spline(random_points(sc.seed, n, sc.scale, sc.offset),
                                 {BasisType::CatmullRom, s, closed});
        check_against_oracle(tally, spline, vks::basis_matrix(BasisType::CatmullRom, s),
                             label(BasisType::CatmullRom, closed, n, sc.scale, s), sc.seed + 3);
      }
    }
  }
  tally.finish();
}

// GIVEN random positions and tangents, THEN the Hermite reference and matrix form equal
// glm::hermite(p_k, t_k, p_k+1, t_k+1, u); the natural spline equals glm::hermite on its
// solved tangents; Bezier equals the Bernstein form; B-spline the B-spline basis functions.
TEST(Oracle, every_basis_matches_its_independent_oracle) {
  Tally tally;
  for (BasisType basis :
       {BasisType::Hermite, BasisType::Natural, BasisType::Bezier, BasisType::BSpline}) {
    for (const Scenario& sc : scenarios()) {
      for (bool closed : {false, true}) {
        const std::size_t n = valid_count(basis, closed, sc.want);
        const vks::Spline spline(random_points(sc.seed, n, sc.scale, sc.offset),
                                 {basis, 0.5, closed});
        check_against_oracle(tally, spline, vks::basis_matrix(basis),
                             label(basis, closed, n, sc.scale, 0.0), sc.seed + 5);
      }
    }
  }
  tally.finish();
}

// GIVEN any basis' segment, WHEN to_power gives (a, b, c, d), THEN glm::cubic(a, b, c, d, u)
// is the reference point, and glm::cubic(0, 3a, 2b, c, u) its first derivative.
TEST(Oracle, to_power_coefficients_evaluate_to_the_reference_via_glm_cubic) {
  Tally tally;
  struct Case {
    BasisType basis;
    double tension;
  };
  const Case cases[] = {{BasisType::Hermite, 0.5},    {BasisType::Natural, 0.5},
                        {BasisType::Bezier, 0.5},     {BasisType::BSpline, 0.5},
                        {BasisType::CatmullRom, 0.5}, {BasisType::CatmullRom, 1.0},
                        {BasisType::CatmullRom, 0.0}};
  for (const Case& c : cases) {
    for (const Scenario& sc : scenarios()) {
      for (bool closed : {false, true}) {
        const std::size_t n = valid_count(c.basis, closed, sc.want);
        const vks::Spline spline(random_points(sc.seed, n, sc.scale, sc.offset),
                                 {c.basis, c.tension, closed});
        const vks::ReferenceEvaluator ref(spline);
        const glm::dmat4 b = vks::basis_matrix(c.basis, c.tension);
        for (std::size_t k = 0; k < ref.segment_count(); ++k) {
          const Segment g = spline.geometry(k);
          const Segment pw = vks::to_power(b, g);
          const double mag = std::max(matrix_magnitude(b, g), reference_magnitude(ref));
          const std::string what =
              label(c.basis, closed, n, sc.scale, c.tension) + " seg " + std::to_string(k);
          for (double u : u_samples(sc.seed + 9)) {
            const vks::CurvePoint r = ref.at(k, u);
            check_near(tally, glm::cubic(pw[0], pw[1], pw[2], pw[3], u), r.position,
                       64.0 * kEps * mag, what + " position u=" + std::to_string(u));
            check_near(tally, glm::cubic(Vec3(0.0), 3.0 * pw[0], 2.0 * pw[1], pw[2], u), r.d1,
                       192.0 * kEps * mag, what + " d1 u=" + std::to_string(u));
          }
        }
      }
    }
  }
  tally.finish();
}

// GIVEN any basis, WHEN the reference's derivatives are compared with central finite
// differences of its own positions, THEN they agree.
//
// Step and tolerance. On a cubic the central difference is exact up to its one Taylor term:
// (p(u+h) - p(u-h)) / 2h = p'(u) + h^2/6 p''' and (p(u+h) - 2p(u) + p(u-h)) / h^2 = p''(u)
// (p'''' = 0), with p''' = 6 (b3 - 3b2 + 3b1 - b0) constant. Each position carries a
// rounding error e <= ~10 eps Mb, so the differences carry e/h and 4e/h^2. With
// h1 = 1e-5 for p' the rounding term (~2e-11 Mb relative) and the truncation term
// (1.7e-11 |p'''|) are balanced; p'' has no truncation, so h2 = 1e-2 keeps its rounding at
// 4e/h2^2 ~ 1e-11 Mb. The tolerances are those terms with e = 32 eps Mb.
TEST(Oracle, reference_derivatives_match_central_finite_differences) {
  Tally tally;
  const double h1 = 1e-5, h2 = 1e-2;
  for (BasisType basis : vks::kAllBases) {
    for (const Scenario& sc : scenarios()) {
      for (bool closed : {false, true}) {
        const std::size_t n = valid_count(basis, closed, sc.want);
        const vks::Spline spline(random_points(sc.seed, n, sc.scale, sc.offset),
                                 {basis, 0.5, closed});
        const vks::ReferenceEvaluator ref(spline);
        for (std::size_t k = 0; k < ref.segment_count(); ++k) {
          const Segment& z = ref.bezier(k);
          const double e = 32.0 * kEps * max_abs_of(z);
          const double third = max_abs(6.0 * (z[3] - 3.0 * z[2] + 3.0 * z[1] - z[0]));
          const double tol1 = h1 * h1 / 6.0 * third * (1.0 + 1e-6) + e / h1;
          const double tol2 = 4.0 * e / (h2 * h2);
          const std::string what =
              label(basis, closed, n, sc.scale, 0.5) + " seg " + std::to_string(k);
          for (double u : {0.02, 0.1, 0.25, 0.5, 0.6, 0.9, 0.98}) {
            const vks::CurvePoint c = ref.at(k, u);
            const Vec3 fd1 = (ref.at(k, u + h1).position - ref.at(k, u - h1).position) / (2.0 * h1);
            const Vec3 fd2 =
                (ref.at(k, u + h2).position - 2.0 * c.position + ref.at(k, u - h2).position) /
                (h2 * h2);
            check_near(tally, c.d1, fd1, tol1, what + " d1 u=" + std::to_string(u));
            check_near(tally, c.d2, fd2, tol2, what + " d2 u=" + std::to_string(u));
          }
        }
      }
    }
  }
  tally.finish();
}

// GIVEN the matrix form, WHEN its derivatives are compared with central finite differences of
// its own positions, THEN they agree (same step and tolerance argument as above, with the
// matrix form's magnitude sum |B| |G|).
TEST(Oracle, matrix_form_derivatives_match_central_finite_differences) {
  Tally tally;
  const double h1 = 1e-5, h2 = 1e-2;
  for (BasisType basis : vks::kAllBases) {
    for (const Scenario& sc : scenarios()) {
      const std::size_t n = valid_count(basis, false, sc.want);
      const vks::Spline spline(random_points(sc.seed, n, sc.scale, sc.offset), {basis, 0.5, false});
      const glm::dmat4 b = vks::basis_matrix(basis);
      for (std::size_t k = 0; k < spline.segment_count(); ++k) {
        const Segment g = spline.geometry(k);
        const Segment pw = vks::to_power(b, g);
        const double e = 32.0 * kEps * matrix_magnitude(b, g);
        const double tol1 = h1 * h1 / 6.0 * max_abs(6.0 * pw[0]) * (1.0 + 1e-6) + e / h1;
        const double tol2 = 4.0 * e / (h2 * h2);
        for (double u : {0.02, 0.3, 0.5, 0.97}) {
          const vks::CurvePoint c = vks::evaluate_matrix_form(b, g, u);
          const Vec3 fd1 = (vks::evaluate_matrix_form(b, g, u + h1).position -
                            vks::evaluate_matrix_form(b, g, u - h1).position) /
                           (2.0 * h1);
          const Vec3 fd2 = (vks::evaluate_matrix_form(b, g, u + h2).position - 2.0 * c.position +
                            vks::evaluate_matrix_form(b, g, u - h2).position) /
                           (h2 * h2);
          const std::string what =
              label(basis, false, n, sc.scale, 0.5) + " seg " + std::to_string(k);
          check_near(tally, c.d1, fd1, tol1, what + " d1 u=" + std::to_string(u));
          check_near(tally, c.d2, fd2, tol2, what + " d2 u=" + std::to_string(u));
        }
      }
    }
  }
  tally.finish();
}

// GIVEN a cubic Bezier, THEN de_casteljau's derivatives are the Bernstein derivatives
// p'(u) = 3 sum B^2_i(u) (b_i+1 - b_i) and p''(u) = 6 sum B^1_i(u) (b_i+2 - 2 b_i+1 + b_i),
// and curvature() is |p' x p''| / |p'|^3 (checked on random segments, on the quarter-circle
// Bezier against its closed form, and 0 at a cusp).
TEST(Oracle, de_casteljau_derivatives_and_curvature_match_their_formulas) {
  Tally tally;
  for (int trial = 0; trial < 50; ++trial) {
    const auto z = random_points(static_cast<std::uint32_t>(trial + 100), 4, 3.0, Vec3(0.0));
    const Segment seg = {z[0], z[1], z[2], z[3]};
    const double e = 64.0 * kEps * max_abs_of(seg);
    for (double u : u_samples(static_cast<std::uint32_t>(trial))) {
      const double v = 1.0 - u;
      const Vec3 d1 =
          3.0 * (v * v * (z[1] - z[0]) + 2.0 * u * v * (z[2] - z[1]) + u * u * (z[3] - z[2]));
      const Vec3 d2 = 6.0 * (v * (z[2] - 2.0 * z[1] + z[0]) + u * (z[3] - 2.0 * z[2] + z[1]));
      const vks::CurvePoint c = vks::de_casteljau(seg, u);
      check_near(tally, c.d1, d1, 4.0 * e, "d1 trial " + std::to_string(trial));
      check_near(tally, c.d2, d2, 8.0 * e, "d2 trial " + std::to_string(trial));
      const double speed = glm::length(c.d1);
      if (speed > 1e-3) {
        const double want = glm::length(glm::cross(c.d1, c.d2)) / (speed * speed * speed);
        tally.check(std::abs(vks::curvature(c) - want) <= 16.0 * kEps * want,
                    [&] { return "curvature"; });
      }
    }
  }
  // The standard quarter-circle Bezier of radius r, (r,0), (r,kr), (kr,r), (0,r) with
  // k = 4/3 (sqrt 2 - 1): at u = 1/2, p' = 3/4 (b3 + b2 - b1 - b0) = 3r/4 (k-2, 2-k) and
  // p'' = 3 (b3 - b2 - b1 + b0) = -3kr (1, 1), so the curvature is exactly
  // 16 k / (3 sqrt 2 (2-k)^2) / r (= 0.99375 / r: the arc is not quite a circle).
  const double r = 7.0, kappa = 4.0 / 3.0 * (std::sqrt(2.0) - 1.0);
  const Segment arc = {Vec3(r, 0, 0), Vec3(r, kappa * r, 0), Vec3(kappa * r, r, 0), Vec3(0, r, 0)};
  const double want_curvature =
      16.0 * kappa / (3.0 * std::sqrt(2.0) * (2.0 - kappa) * (2.0 - kappa)) / r;
  EXPECT_NEAR(vks::curvature(vks::de_casteljau(arc, 0.5)), want_curvature, 64.0 * kEps / r);
  // And it is within 1% of the circle's 1/r.
  EXPECT_NEAR(vks::curvature(vks::de_casteljau(arc, 0.5)), 1.0 / r, 0.01 / r);
  // A cusp (p' = 0) reports curvature 0.
  const Segment cusp = {Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(1, 0, 0)};
  // This control polygon crosses itself symmetrically: p'(1/2) = 3/4 (b3 + b2 - b1 - b0) = 0.
  EXPECT_EQ(vks::curvature(vks::de_casteljau(cusp, 0.5)), 0.0);
}

}  // namespace vks::test
