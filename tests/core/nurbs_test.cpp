// Properties of the NURBS core (core/nurbs.hpp):
//  - the basis functions are non-negative, sum to 1 and equal the Cox-de Boor recursion
//    written out here; de Boor's algorithm equals the explicit sum
//    sum N_i w_i P_i / sum N_i w_i for degrees 1..5, clamped, unclamped and periodic knots
//    with multiplicities and weights from 1e-3 to 1e3;
//  - equal weights give the polynomial B-spline; uniform cubic knots give BasisType::BSpline;
//  - derivatives match central differences (rational ones too), and vanish above the degree
//    of a polynomial curve;
//  - knot insertion and the Bezier split leave the curve unchanged, the pieces are what full
//    knot insertion gives and join C^(p-m) at knots of multiplicity m;
//  - the 9- and 7-point NURBS circles lie on the unit circle within 1e-14;
//  - every invalid input throws SplineError naming the problem.
//
// Tolerances. de Boor, knot insertion, the blossoms and the explicit sum all form
// non-negative combinations of the homogeneous points (w P, w) (on a span the alphas and the
// basis functions lie in [0, 1]); each is within c eps sum N_i w_i |P_i| of the exact A(t),
// and w(t) within c eps w(t), so the projected point is within ~2 c eps max |P_i| whatever
// the weights (sum N_i w_i |P_i| / w(t) <= max |P_i|). c grows with the depth of the
// combination (p levels, plus one per inserted knot); comparisons allow
// kPositionTolerance = 16 (p + 2) eps max |P_i|, and each test reports its worst error in
// those units of eps max |P_i|.
#include "vkspline/core/nurbs.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <glm/geometric.hpp>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "expect_error.hpp"
#include "vkspline/core/error.hpp"
#include "vkspline/core/reference.hpp"
#include "vkspline/core/spline.hpp"
#include "vkspline/core/track.hpp"

namespace {

using vks::BezierPiece;
using vks::NurbsCurve;
using vks::Vec3;
using vks::Vec4;

constexpr double kEps = std::numeric_limits<double>::epsilon();
const std::filesystem::path kBundled = std::filesystem::path(VKS_SOURCE_DIR) / "tracks";

double max_abs(const Vec3& v) {
  return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
}

double magnitude(const NurbsCurve& curve) {
  double m = 0.0;
  for (const Vec3& p : curve.points()) m = std::max(m, max_abs(p));
  return m;
}

double position_tolerance(const NurbsCurve& curve) {
  return 16.0 * (curve.degree() + 2) * kEps * magnitude(curve);
}

std::string str(const Vec3& v) {
  std::ostringstream out;
  out.precision(17);
  out << "(" << v.x << ", " << v.y << ", " << v.z << ")";
  return out.str();
}

// Counts checks, reports the first few failures and the worst error seen.
class Tally {
 public:
  explicit Tally(std::string name) : name_(std::move(name)) {}
  // error and tolerance in the same units; `unit` scales the worst error for the report.
  void check(double error, double tolerance, double unit,
             const std::function<std::string()>& what) {
    ++checks_;
    if (unit > 0.0) worst_ = std::max(worst_, error / unit);
    if (error <= tolerance) return;
    if (failures_ < 6) ADD_FAILURE() << what() << ": error " << error << " > tol " << tolerance;
    ++failures_;
  }
  ~Tally() {
    EXPECT_EQ(failures_, 0u) << failures_ << " of " << checks_ << " checks failed";
    EXPECT_GT(checks_, 0u);
    std::cout << "[ measured ] " << name_ << ": worst " << worst_ << " over " << checks_
              << " checks\n";
  }
  Tally(const Tally&) = delete;
  Tally& operator=(const Tally&) = delete;

 private:
  std::string name_;
  std::size_t checks_ = 0;
  std::size_t failures_ = 0;
  double worst_ = 0.0;
};

// ---- Random curves --------------------------------------------------------------------------

enum class Kind { Clamped, Unclamped, Periodic };
constexpr Kind kKinds[] = {Kind::Clamped, Kind::Unclamped, Kind::Periodic};
const char* kind_name(Kind kind) {
  return kind == Kind::Clamped ? "clamped" : kind == Kind::Unclamped ? "unclamped" : "periodic";
}

struct Random {
  explicit Random(std::uint32_t seed) : rng(seed) {}
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }
  std::mt19937 rng;
};

std::vector<Vec3> random_points(Random& random, std::size_t n) {
  std::vector<Vec3> points(n);
  for (Vec3& p : points) {
    const double x = random.uniform(-10.0, 10.0);
    const double y = random.uniform(-10.0, 10.0);
    const double z = random.uniform(-10.0, 10.0);
    p = Vec3(x, y, z);
  }
  return points;
}

// Weights spanning 1e-3 .. 1e3, log-uniformly.
std::vector<double> random_weights(Random& random, std::size_t n) {
  std::vector<double> weights(n);
  for (double& w : weights) w = std::pow(10.0, random.uniform(-3.0, 3.0));
  return weights;
}

// `count` non-decreasing knots from a random start with random gaps, each value repeated
// 1 .. max_multiplicity times (mostly once).
std::vector<double> random_knot_run(Random& random, std::size_t count, int max_multiplicity) {
  std::vector<double> knots;
  double value = random.uniform(-3.0, 3.0);
  while (knots.size() < count) {
    const int repeat = random.integer(0, 3) == 0 ? random.integer(1, max_multiplicity) : 1;
    for (int r = 0; r < repeat && knots.size() < count; ++r) knots.push_back(value);
    value += random.uniform(0.05, 2.0);
  }
  return knots;
}

NurbsCurve random_curve(Random& random, int p, Kind kind, bool rational) {
  const std::size_t n = static_cast<std::size_t>(p + 1 + random.integer(0, 7));
  const std::size_t ps = static_cast<std::size_t>(p);
  const auto weights_for = [&](std::size_t count) {
    return rational ? random_weights(random, count) : std::vector<double>{};
  };
  switch (kind) {
    case Kind::Clamped: {
      // p + 1 copies of each end, n - p - 1 interior knots with multiplicities up to p.
      const std::vector<double> inner = random_knot_run(random, n - ps + 1, p);
      const double lo = inner.front() - random.uniform(0.1, 1.0);
      const double hi = inner.back() + random.uniform(0.1, 1.0);
      std::vector<double> knots(ps + 1, lo);
      knots.insert(knots.end(), inner.begin() + 1, inner.end() - 1);
      knots.insert(knots.end(), ps + 1, hi);
      return NurbsCurve(p, random_points(random, n), weights_for(n), std::move(knots));
    }
    case Kind::Unclamped: {
      // Multiplicities up to p anywhere; drawn again when the range [u_p, u_n] is empty.
      std::vector<double> knots;
      do {
        knots = random_knot_run(random, n + ps + 1, p);
      } while (!(knots[ps] < knots[n]));
      return NurbsCurve(p, random_points(random, n), weights_for(n), std::move(knots));
    }
    case Kind::Periodic: {
      const std::size_t m = std::max<std::size_t>(3, n - ps);
      // Distinct knots keep the seam's multiplicity (first run + last run - 1) at 1.
      return vks::make_periodic_nurbs(p, random_points(random, m), weights_for(m),
                                      random_knot_run(random, m + 1, 1));
    }
  }
  throw std::logic_error("unknown kind");
}

// ---- The independent route: Cox-de Boor written out recursively ------------------------------

// The span the explicit sum uses: the non-empty [u_k, u_k+1) holding t, and at the range's end
// the last non-empty one (a linear scan, not find_span's search).
std::size_t scan_span(const NurbsCurve& curve, double t) {
  const auto u = curve.knots();
  const std::size_t p = static_cast<std::size_t>(curve.degree());
  std::size_t found = p;
  for (std::size_t k = p; k < curve.point_count(); ++k) {
    if (u[k] < u[k + 1] && u[k] <= t) found = k;
  }
  return found;
}

// N_i,q(t) by the recursion (P&T eq. 2.5) with 0/0 = 0, degree 0 being the indicator of the
// chosen span.
double cox_de_boor(std::span<const double> u, std::size_t i, int q, double t, std::size_t span) {
  if (q == 0) return i == span ? 1.0 : 0.0;
  const std::size_t qs = static_cast<std::size_t>(q);
  double value = 0.0;
  const double left = u[i + qs] - u[i];
  if (left > 0.0) value += (t - u[i]) / left * cox_de_boor(u, i, q - 1, t, span);
  const double right = u[i + qs + 1] - u[i + 1];
  if (right > 0.0) value += (u[i + qs + 1] - t) / right * cox_de_boor(u, i + 1, q - 1, t, span);
  return value;
}

Vec3 explicit_sum(const NurbsCurve& curve, double t) {
  const std::size_t span = scan_span(curve, t);
  Vec3 numerator(0.0);
  double denominator = 0.0;
  for (std::size_t i = 0; i < curve.point_count(); ++i) {
    const double n = cox_de_boor(curve.knots(), i, curve.degree(), t, span);
    numerator += n * curve.weights()[i] * curve.points()[i];
    denominator += n * curve.weights()[i];
  }
  return numerator / denominator;
}

std::vector<double> sample_parameters(const NurbsCurve& curve, int per_span) {
  std::vector<double> ts;
  const auto u = curve.knots();
  for (std::size_t k = static_cast<std::size_t>(curve.degree()); k < curve.point_count(); ++k) {
    if (!(u[k] < u[k + 1])) continue;
    for (int j = 0; j < per_span; ++j) ts.push_back(u[k] + (u[k + 1] - u[k]) * j / per_span);
  }
  ts.push_back(curve.t_max());
  return ts;
}

// The position of the piece holding t, by rational de Casteljau.
Vec3 piece_position(const std::vector<BezierPiece>& pieces, double t) {
  for (const BezierPiece& piece : pieces) {
    if (t <= piece.t1 || &piece == &pieces.back()) {
      return vks::rational_de_casteljau(piece.points, (t - piece.t0) / (piece.t1 - piece.t0))
          .position;
    }
  }
  return Vec3(0.0);
}

}  // namespace

// ---- Basis functions --------------------------------------------------------------------------

// GIVEN random knot vectors of degrees 1..7 WHEN the basis functions of a span are evaluated
// THEN each is >= 0 and they sum to 1 within (p + 1) eps, and they equal the recursion.
TEST(Nurbs, basis_functions_are_non_negative_partition_unity_and_match_cox_de_boor) {
  Random random(601);
  Tally sum("basis sum - 1 (eps)");
  Tally match("basis vs recursion (eps)");
  for (int p = 1; p <= vks::kMaxNurbsDegree; ++p) {
    for (Kind kind : kKinds) {
      for (int trial = 0; trial < 20; ++trial) {
        const NurbsCurve curve = random_curve(random, p, kind, false);
        for (double t : sample_parameters(curve, 7)) {
          const std::size_t k = vks::find_span(p, curve.knots(), t);
          EXPECT_EQ(k, scan_span(curve, t));
          const std::vector<double> n = vks::basis_functions(p, curve.knots(), k, t);
          ASSERT_EQ(n.size(), static_cast<std::size_t>(p + 1));
          double total = 0.0;
          for (std::size_t j = 0; j < n.size(); ++j) {
            EXPECT_GE(n[j], 0.0);
            total += n[j];
            const double expected =
                cox_de_boor(curve.knots(), k - static_cast<std::size_t>(p) + j, p, t, k);
            match.check(std::abs(n[j] - expected), 8.0 * (p + 1) * kEps, kEps, [&] {
              return "N_" + std::to_string(j) + " degree " + std::to_string(p) + " t " +
                     std::to_string(t);
            });
          }
          sum.check(std::abs(total - 1.0), 2.0 * (p + 1) * kEps, kEps,
                    [&] { return "sum, degree " + std::to_string(p); });
        }
      }
    }
  }
}

// ---- de Boor against the explicit sum --------------------------------------------------------

// GIVEN random rational curves of degrees 1..5 (clamped, unclamped, periodic knots with
// multiplicities; weights 1e-3..1e3) THEN de Boor's point equals the explicit basis sum.
TEST(Nurbs, de_boor_equals_the_explicit_basis_sum_for_every_knot_kind) {
  Random random(602);
  Tally tally("de Boor vs explicit sum (eps max|P|)");
  for (int p = 1; p <= 5; ++p) {
    for (Kind kind : kKinds) {
      for (bool rational : {false, true}) {
        for (int trial = 0; trial < 25; ++trial) {
          const NurbsCurve curve = random_curve(random, p, kind, rational);
          const double unit = kEps * magnitude(curve);
          for (double t : sample_parameters(curve, 9)) {
            const Vec3 a = curve.position(t);
            const Vec3 b = explicit_sum(curve, t);
            tally.check(max_abs(a - b), position_tolerance(curve), unit, [&] {
              return std::string(kind_name(kind)) + " degree " + std::to_string(p) + " t " +
                     std::to_string(t) + ": " + str(a) + " vs " + str(b);
            });
            // The derivative route's order 0 is the same de Boor point.
            EXPECT_EQ(curve.derivatives(t, 0)[0], a);
          }
        }
      }
    }
  }
}

TEST(Nurbs, equal_weights_give_the_polynomial_b_spline) {
  Random random(603);
  Tally tally("equal weights vs none (eps max|P|)");
  for (int p = 1; p <= 5; ++p) {
    for (Kind kind : {Kind::Clamped, Kind::Unclamped}) {
      const NurbsCurve plain = random_curve(random, p, kind, false);
      const std::vector<double> knots(plain.knots().begin(), plain.knots().end());
      const std::vector<Vec3> points(plain.points().begin(), plain.points().end());
      const NurbsCurve weighted(p, points, std::vector<double>(points.size(), 37.25), knots);
      EXPECT_FALSE(weighted.rational());
      EXPECT_FALSE(plain.rational());
      for (double t : sample_parameters(plain, 11)) {
        const std::vector<Vec3> a = plain.derivatives(t, 2);
        const std::vector<Vec3> b = weighted.derivatives(t, 2);
        tally.check(max_abs(a[0] - b[0]), position_tolerance(plain), kEps * magnitude(plain),
                    [&] { return "degree " + std::to_string(p); });
        // w' = 0 exactly for equal weights, so the derivatives agree to rounding as well.
        const double scale = max_abs(a[1]) + max_abs(a[2]) + magnitude(plain);
        tally.check(max_abs(a[1] - b[1]) + max_abs(a[2] - b[2]), 1e-12 * scale, 0.0,
                    [&] { return "derivatives, degree " + std::to_string(p); });
      }
    }
  }
}

// GIVEN n points WHEN read as a cubic NURBS with uniform knots u_i = i - 3 (open) or as the
// uniform periodic cubic (closed) THEN span k equals BasisType::BSpline's segment k.
TEST(Nurbs, uniform_cubic_knots_equal_the_bspline_basis_segments) {
  Random random(604);
  Tally tally("uniform cubic vs Spline BSpline (eps max|P|)");
  for (bool closed : {false, true}) {
    for (std::size_t n : {4u, 5u, 9u, 16u}) {
      const std::vector<Vec3> points = random_points(random, n);
      const vks::Spline spline(points, {vks::BasisType::BSpline, vks::kDefaultTension, closed});
      const NurbsCurve curve = closed ? vks::make_periodic_nurbs(3, points)
                                      : NurbsCurve(3, points, {}, vks::uniform_knots(3, n));
      ASSERT_EQ(curve.span_count(), spline.segment_count());
      EXPECT_EQ(curve.t_min(), 0.0);
      EXPECT_EQ(curve.t_max(), static_cast<double>(spline.segment_count()));
      const std::vector<BezierPiece> pieces = vks::bezier_pieces(curve);
      for (std::size_t k = 0; k < spline.segment_count(); ++k) {
        const vks::Segment bezier = spline.bezier(k);
        const vks::Segment piece = vks::cubic_segment(pieces[k]);
        for (std::size_t j = 0; j < 4; ++j) {
          tally.check(max_abs(bezier[j] - piece[j]), position_tolerance(curve),
                      kEps * magnitude(curve), [&] {
                        return "Bezier point " + std::to_string(j) + " of segment " +
                               std::to_string(k);
                      });
        }
        for (int j = 0; j <= 8; ++j) {
          const double u = j / 8.0;
          const vks::CurvePoint a = vks::de_casteljau(bezier, u);
          const vks::CurvePoint b = curve.at(static_cast<double>(k) + u);
          tally.check(max_abs(a.position - b.position), position_tolerance(curve),
                      kEps * magnitude(curve),
                      [&] { return "segment " + std::to_string(k) + " u " + std::to_string(u); });
          // dt = du: the derivatives agree too (magnitudes ~ max|P|).
          tally.check(max_abs(a.d1 - b.d1) + max_abs(a.d2 - b.d2), 64.0 * kEps * magnitude(curve),
                      0.0, [&] { return "derivatives, segment " + std::to_string(k); });
        }
      }
    }
  }
}

TEST(Nurbs, clamped_knots_interpolate_the_end_points_and_default_weights_are_one) {
  Random random(605);
  for (int p = 1; p <= vks::kMaxNurbsDegree; ++p) {
    const std::vector<Vec3> points = random_points(random, static_cast<std::size_t>(p + 3));
    const NurbsCurve curve(p, points, {}, vks::clamped_knots(p, points.size()));
    EXPECT_EQ(curve.t_min(), 0.0);
    EXPECT_EQ(curve.t_max(), 3.0);
    EXPECT_EQ(curve.span_count(), 3u);
    EXPECT_EQ(curve.position(0.0), points.front());
    EXPECT_EQ(curve.position(3.0), points.back());
    EXPECT_EQ(std::vector<double>(curve.weights().begin(), curve.weights().end()),
              std::vector<double>(points.size(), 1.0));
  }
}

// ---- Derivatives ------------------------------------------------------------------------------

// GIVEN random curves of degrees 1..5, polynomial and rational WHEN C^(k) (k = 1 .. p + 1) is
// compared with the central difference (C^(k-1)(t + h) - C^(k-1)(t - h)) / 2h at t inside a
// span (t +- h stays in it) THEN they agree within the difference's own error:
// truncation h^2 / 6 |C^(k+2)| (taken as the largest at t, t +- h, with a factor 4 for its
// variation) plus rounding 64 eps M / h, M the size of the values de Boor combines for
// C^(k-1). h = 2^-12 of the span L balances the two for the values seen here.
TEST(Nurbs, derivatives_match_central_differences) {
  Random random(606);
  Tally tally("derivative vs central difference (error / tolerance)");
  for (int p = 1; p <= 5; ++p) {
    for (Kind kind : kKinds) {
      for (bool rational : {false, true}) {
        for (int trial = 0; trial < 6; ++trial) {
          const NurbsCurve curve = random_curve(random, p, kind, rational);
          const auto u = curve.knots();
          for (std::size_t s = static_cast<std::size_t>(p); s < curve.point_count(); ++s) {
            if (!(u[s] < u[s + 1])) continue;
            const double length = u[s + 1] - u[s];
            const double h = std::ldexp(length, -12);
            const double t = u[s] + length * random.uniform(0.2, 0.8);
            const int top = p + 1;
            const std::vector<Vec3> at = curve.derivatives(t, top + 2);
            const std::vector<Vec3> ahead = curve.derivatives(t + h, top + 2);
            const std::vector<Vec3> behind = curve.derivatives(t - h, top + 2);
            for (int k = 1; k <= top; ++k) {
              const std::size_t ks = static_cast<std::size_t>(k);
              const Vec3 difference = (ahead[ks - 1] - behind[ks - 1]) / (2.0 * h);
              const double third =
                  std::max({max_abs(at[ks + 2]), max_abs(ahead[ks + 2]), max_abs(behind[ks + 2])});
              // The (k-1)-th derivative's local control points are up to 2 (p - r + 1) / L
              // times larger per order r (differences over knot spans that contain the span):
              // de Boor rounds relative to them, not to the (possibly cancelled) value.
              double size = magnitude(curve);
              for (int r = 1; r < k && r <= p; ++r) size *= 2.0 * (p - r + 1) / length;
              size = std::max({size, max_abs(ahead[ks - 1]), max_abs(behind[ks - 1])});
              const double tolerance = 4.0 * h * h / 6.0 * third + 64.0 * kEps * size / h;
              tally.check(max_abs(at[ks] - difference), tolerance, tolerance, [&] {
                return std::string(kind_name(kind)) + (rational ? " rational" : "") + " degree " +
                       std::to_string(p) + " order " + std::to_string(k) + ": " + str(at[ks]) +
                       " vs " + str(difference);
              });
            }
          }
        }
      }
    }
  }
}

TEST(Nurbs, derivatives_above_the_degree_vanish_for_polynomial_curves_only) {
  Random random(607);
  for (int p = 1; p <= 5; ++p) {
    const NurbsCurve plain = random_curve(random, p, Kind::Unclamped, false);
    const double t = 0.37 * plain.t_min() + 0.63 * plain.t_max();
    const std::vector<Vec3> d = plain.derivatives(t, p + 3);
    ASSERT_EQ(d.size(), static_cast<std::size_t>(p + 4));
    for (int k = p + 1; k <= p + 3; ++k) EXPECT_EQ(d[static_cast<std::size_t>(k)], Vec3(0.0)) << k;
    EXPECT_NE(d[static_cast<std::size_t>(p)], Vec3(0.0));
    // A rational curve's derivatives carry on past the degree (the quotient rule).
    const NurbsCurve rational = random_curve(random, p, Kind::Unclamped, true);
    const double s = 0.37 * rational.t_min() + 0.63 * rational.t_max();
    EXPECT_GT(max_abs(rational.derivatives(s, p + 1)[static_cast<std::size_t>(p + 1)]), 0.0);
  }
  // CurvePoint gives position, d1, d2; d2 of a degree-1 curve is 0.
  const NurbsCurve line(1, {Vec3(0.0), Vec3(2.0, 0.0, 0.0)}, {}, {0.0, 0.0, 1.0, 1.0});
  const vks::CurvePoint point = line.at(0.25);
  EXPECT_EQ(point.position, Vec3(0.5, 0.0, 0.0));
  EXPECT_EQ(point.d1, Vec3(2.0, 0.0, 0.0));
  EXPECT_EQ(point.d2, Vec3(0.0));
}

// ---- Knot insertion and the Bezier split ------------------------------------------------------

// GIVEN random curves WHEN a random parameter (inside a span, at an existing knot or at the
// range's ends) is inserted up to multiplicity p THEN the curve is unchanged at dense samples.
TEST(Nurbs, knot_insertion_leaves_the_curve_unchanged) {
  Random random(608);
  Tally tally("knot insertion (eps max|P|)");
  for (int p = 1; p <= 5; ++p) {
    for (Kind kind : kKinds) {
      for (bool rational : {false, true}) {
        for (int trial = 0; trial < 12; ++trial) {
          const NurbsCurve curve = random_curve(random, p, kind, rational);
          const auto u = curve.knots();
          double t = 0.0;
          switch (trial % 4) {
            case 0:
              t = random.uniform(curve.t_min(), curve.t_max());
              break;
            case 1:  // an existing knot inside the range (or any value when there is none)
              t = u[static_cast<std::size_t>(
                  random.integer(p, static_cast<int>(curve.point_count())))];
              break;
            case 2:
              t = curve.t_min();
              break;
            default:
              t = curve.t_max();
          }
          const int s = static_cast<int>(std::count(u.begin(), u.end(), t));
          if (s >= p) continue;  // clamped ends: nothing to insert
          const int times = random.integer(1, p - s);
          const NurbsCurve refined = vks::insert_knot(curve, t, times);
          EXPECT_EQ(refined.point_count(), curve.point_count() + static_cast<std::size_t>(times));
          EXPECT_EQ(refined.t_min(), curve.t_min());
          EXPECT_EQ(refined.t_max(), curve.t_max());
          EXPECT_EQ(refined.rational(), curve.rational());
          for (double x : sample_parameters(curve, 23)) {
            tally.check(max_abs(refined.position(x) - curve.position(x)), position_tolerance(curve),
                        kEps * magnitude(curve), [&] {
                          return std::string(kind_name(kind)) + " degree " + std::to_string(p) +
                                 " insert " + std::to_string(t) + " x" + std::to_string(times);
                        });
          }
        }
      }
    }
  }
}

TEST(Nurbs, knot_insertion_rejects_what_would_break_the_curve) {
  const NurbsCurve curve(3, {Vec3(0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(0, 2, 0)},
                         {}, {0, 0, 0, 0, 0.5, 1, 1, 1, 1});
  const auto message = [&](double t, int times) {
    try {
      (void)vks::insert_knot(curve, t, times);
    } catch (const vks::SplineError& error) {
      return std::string(error.what());
    }
    return std::string("nothing thrown");
  };
  EXPECT_NE(message(1.5, 1).find("outside the curve's range [0, 1]"), std::string::npos);
  EXPECT_NE(message(0.5, 3).find("multiplicity from 1 to 4; a degree-3 curve allows at most 3"),
            std::string::npos);
  EXPECT_NE(message(0.0, 1).find("from 4 to 5"), std::string::npos);  // clamped end
  EXPECT_NE(message(std::nan(""), 1).find("not finite"), std::string::npos);
  EXPECT_NE(message(0.5, -1).find("-1 times"), std::string::npos);
  EXPECT_EQ(vks::insert_knot(curve, 0.25, 0).point_count(), curve.point_count());
  EXPECT_EQ(vks::insert_knot(curve, 0.5, 2).point_count(), curve.point_count() + 2);
}

// GIVEN random curves THEN every Bezier piece evaluates to the curve over its interval, with
// the derivatives (per unit u, so divided by (t1 - t0)^k) as well, and the pieces cover the
// range in order.
TEST(Nurbs, bezier_pieces_reproduce_the_curve) {
  Random random(609);
  Tally tally("Bezier split (error / tolerance)");
  Tally ends("Bezier split at piece ends (eps max|P|)");
  Tally slopes("Bezier split derivatives (relative)");
  for (int p = 1; p <= 5; ++p) {
    for (Kind kind : kKinds) {
      for (bool rational : {false, true}) {
        for (int trial = 0; trial < 12; ++trial) {
          const NurbsCurve curve = random_curve(random, p, kind, rational);
          const std::vector<BezierPiece> pieces = vks::bezier_pieces(curve);
          ASSERT_EQ(pieces.size(), curve.span_count());
          EXPECT_EQ(pieces.front().t0, curve.t_min());
          EXPECT_EQ(pieces.back().t1, curve.t_max());
          for (std::size_t i = 0; i < pieces.size(); ++i) {
            const BezierPiece& piece = pieces[i];
            ASSERT_EQ(piece.points.size(), static_cast<std::size_t>(p + 1));
            if (i > 0) {
              EXPECT_EQ(piece.t0, pieces[i - 1].t1);
            }
            for (const Vec4& point : piece.points) {
              EXPECT_GT(point.w, 0.0);
              if (!rational) {
                EXPECT_EQ(point.w, 1.0);
              }
            }
            const double length = piece.t1 - piece.t0;
            for (int j = 0; j <= 16; ++j) {
              const double x = j / 16.0;
              // t rounds: the curve moves |C'| |dt| for the |dt| <= 2 eps (|t0| + |t1|) it may
              // be off from t0 + (t1 - t0) x; the ends are exact.
              const double t = j == 16 ? piece.t1 : piece.t0 + length * x;
              const std::vector<Vec3> a = vks::rational_bezier_derivatives(piece.points, x, 2);
              const std::vector<Vec3> b = curve.derivatives(t, 2);
              const double dt =
                  j == 0 || j == 16 ? 0.0 : 2.0 * kEps * (std::abs(piece.t0) + std::abs(piece.t1));
              const double tolerance = position_tolerance(curve) + max_abs(b[1]) * dt;
              tally.check(max_abs(a[0] - b[0]), tolerance, tolerance, [&] {
                return std::string(kind_name(kind)) + " degree " + std::to_string(p);
              });
              if (dt == 0.0) {
                ends.check(max_abs(a[0] - b[0]), tolerance, kEps * magnitude(curve),
                           [] { return std::string("at the end of a piece"); });
              }
              // At t1 the curve's derivatives are the next span's (right-sided); the piece's
              // are left-sided, so they only meet where the knot leaves C^k.
              if (j == 16 && i + 1 < pieces.size()) continue;
              for (std::size_t k = 1; k <= 2; ++k) {
                const Vec3 per_t = a[k] / std::pow(length, static_cast<double>(k));
                const double scale =
                    max_abs(b[k]) + magnitude(curve) / std::pow(length, static_cast<double>(k));
                slopes.check(max_abs(per_t - b[k]) / scale, 1e-11, 1.0, [&] {
                  return std::string(kind_name(kind)) + " degree " + std::to_string(p) + " order " +
                         std::to_string(k) + ": " + str(per_t) + " vs " + str(b[k]);
                });
              }
            }
          }
        }
      }
    }
  }
}

// With integer knots t0 + (t1 - t0) j / 16 is exact, so the split's own error shows alone.
TEST(Nurbs, bezier_pieces_reproduce_the_curve_with_integer_knots) {
  Random random(614);
  Tally tally("Bezier split, integer knots (eps max|P|)");
  for (int p = 1; p <= vks::kMaxNurbsDegree; ++p) {
    for (bool clamped : {true, false}) {
      const std::size_t n = static_cast<std::size_t>(p + 1 + random.integer(0, 6));
      const NurbsCurve curve(p, random_points(random, n), random_weights(random, n),
                             clamped ? vks::clamped_knots(p, n) : vks::uniform_knots(p, n));
      for (const BezierPiece& piece : vks::bezier_pieces(curve)) {
        for (int j = 0; j <= 16; ++j) {
          const double x = j / 16.0;
          const Vec3 a = vks::rational_de_casteljau(piece.points, x).position;
          const Vec3 b = curve.position(piece.t0 + (piece.t1 - piece.t0) * x);
          tally.check(max_abs(a - b), position_tolerance(curve), kEps * magnitude(curve),
                      [&] { return "degree " + std::to_string(p) + " x " + std::to_string(x); });
        }
      }
    }
  }
}

// The blossom route and the knot-insertion route give the same Bezier points: insert every
// knot of the range up to multiplicity p, and span k's points are the refined P_k-p .. P_k.
TEST(Nurbs, bezier_pieces_are_the_points_of_full_knot_insertion) {
  Random random(610);
  Tally tally("blossoms vs full insertion (eps max|P|)");
  for (int p = 1; p <= 5; ++p) {
    for (Kind kind : kKinds) {
      const NurbsCurve curve = random_curve(random, p, kind, true);
      NurbsCurve refined = curve;
      std::vector<double> values(curve.knots().begin(), curve.knots().end());
      values.erase(std::unique(values.begin(), values.end()), values.end());
      for (double v : values) {
        if (v < curve.t_min() || v > curve.t_max()) continue;
        const auto u = refined.knots();
        const int s = static_cast<int>(std::count(u.begin(), u.end(), v));
        if (s < p) refined = vks::insert_knot(refined, v, p - s);
      }
      const std::vector<BezierPiece> pieces = vks::bezier_pieces(curve);
      std::size_t piece = 0;
      const auto u = refined.knots();
      const std::size_t ps = static_cast<std::size_t>(p);
      for (std::size_t k = ps; k < refined.point_count(); ++k) {
        if (!(u[k] < u[k + 1])) continue;
        ASSERT_LT(piece, pieces.size());
        EXPECT_EQ(pieces[piece].t0, u[k]);
        for (std::size_t j = 0; j <= ps; ++j) {
          const Vec3 a = Vec3(pieces[piece].points[j]) / pieces[piece].points[j].w;
          const Vec3 b = refined.points()[k - ps + j];
          tally.check(max_abs(a - b), position_tolerance(curve), kEps * magnitude(curve), [&] {
            return std::string(kind_name(kind)) + " degree " + std::to_string(p);
          });
        }
        ++piece;
      }
      EXPECT_EQ(piece, pieces.size());
    }
  }
}

// GIVEN curves whose interior knots have multiplicity m THEN neighbouring pieces agree at
// their common end in derivatives 0 .. p - m (with respect to t): C^(p-1) at simple knots.
TEST(Nurbs, bezier_pieces_join_with_continuity_p_minus_multiplicity) {
  Random random(611);
  Tally tally("piece joins (relative)");
  for (int p = 1; p <= 5; ++p) {
    for (bool rational : {false, true}) {
      for (int trial = 0; trial < 8; ++trial) {
        const NurbsCurve curve =
            random_curve(random, p, trial % 2 ? Kind::Clamped : Kind::Periodic, rational);
        const std::vector<BezierPiece> pieces = vks::bezier_pieces(curve);
        for (std::size_t i = 1; i < pieces.size(); ++i) {
          const BezierPiece& a = pieces[i - 1];
          const BezierPiece& b = pieces[i];
          const auto u = curve.knots();
          const int m = static_cast<int>(std::count(u.begin(), u.end(), b.t0));
          const std::vector<Vec3> left = vks::rational_bezier_derivatives(a.points, 1.0, p);
          const std::vector<Vec3> right = vks::rational_bezier_derivatives(b.points, 0.0, p);
          for (int k = 0; k <= p - m; ++k) {
            const double kd = static_cast<double>(k);
            const Vec3 l = left[static_cast<std::size_t>(k)] / std::pow(a.t1 - a.t0, kd);
            const Vec3 r = right[static_cast<std::size_t>(k)] / std::pow(b.t1 - b.t0, kd);
            // The k-th derivative sums differences of k + 1 control points with factors up to
            // p! / (p - k)! / L^k: its rounding is relative to that size, not to its value.
            double size = magnitude(curve);
            for (int order = 0; order < k; ++order) {
              size *= 2.0 * (p - order) / std::min(a.t1 - a.t0, b.t1 - b.t0);
            }
            const double scale = max_abs(l) + max_abs(r) + size;
            tally.check(max_abs(l - r) / scale, 1e-12, 1.0, [&] {
              return "degree " + std::to_string(p) + " multiplicity " + std::to_string(m) +
                     " order " + std::to_string(k) + ": " + str(l) + " vs " + str(r);
            });
          }
        }
      }
    }
  }
}

TEST(Nurbs, periodic_curves_are_smooth_at_the_seam) {
  Random random(612);
  Tally tally("seam continuity (relative)");
  for (int p = 1; p <= 5; ++p) {
    for (bool rational : {false, true}) {
      for (bool uniform : {true, false}) {
        const std::size_t n = static_cast<std::size_t>(3 + random.integer(0, 6));
        std::vector<double> breaks;
        if (!uniform) breaks = random_knot_run(random, n + 1, 1);
        const NurbsCurve curve = vks::make_periodic_nurbs(
            p, random_points(random, n),
            rational ? random_weights(random, n) : std::vector<double>{}, breaks);
        EXPECT_EQ(curve.point_count(), n + static_cast<std::size_t>(p));
        EXPECT_EQ(curve.span_count(), n);
        const std::vector<Vec3> start = curve.derivatives(curve.t_min(), p);
        const std::vector<Vec3> end = curve.derivatives(curve.t_max(), p);
        for (int k = 0; k < p; ++k) {
          const std::size_t ks = static_cast<std::size_t>(k);
          const double scale = max_abs(start[ks]) + max_abs(end[ks]) + magnitude(curve);
          tally.check(max_abs(start[ks] - end[ks]) / scale, 1e-12, 1.0, [&] {
            return "degree " + std::to_string(p) + " order " + std::to_string(k) + ": " +
                   str(start[ks]) + " vs " + str(end[ks]);
          });
        }
      }
    }
  }
}

TEST(Nurbs, cubic_polynomial_pieces_are_segments_for_de_casteljau) {
  Random random(613);
  Tally tally("cubic_segment + de_casteljau (eps max|P|)");
  const NurbsCurve curve = random_curve(random, 3, Kind::Clamped, false);
  for (const BezierPiece& piece : vks::bezier_pieces(curve)) {
    const vks::Segment segment = vks::cubic_segment(piece);
    for (int j = 0; j <= 10; ++j) {
      const double u = j / 10.0;
      const Vec3 a = vks::de_casteljau(segment, u).position;
      const Vec3 b = curve.position(piece.t0 + (piece.t1 - piece.t0) * u);
      tally.check(max_abs(a - b), position_tolerance(curve), kEps * magnitude(curve),
                  [&] { return "u " + std::to_string(u); });
    }
  }
  const auto message = [](const BezierPiece& piece) {
    try {
      (void)vks::cubic_segment(piece);
    } catch (const vks::SplineError& error) {
      return std::string(error.what());
    }
    return std::string("nothing thrown");
  };
  const NurbsCurve rational = random_curve(random, 3, Kind::Clamped, true);
  EXPECT_NE(message(vks::bezier_pieces(rational).front()).find("rational"), std::string::npos);
  const NurbsCurve quartic = random_curve(random, 4, Kind::Clamped, false);
  EXPECT_NE(message(vks::bezier_pieces(quartic).front()).find("degree 4"), std::string::npos);
}

// ---- The circle -------------------------------------------------------------------------------

namespace {

const double kHalfSqrt2 = std::sqrt(0.5);

// The standard 9-point circle: degree 2, four quarter arcs (P&T chapter 7).
NurbsCurve circle9() {
  return NurbsCurve(2,
                    {Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(-1, 1, 0), Vec3(-1, 0, 0),
                     Vec3(-1, -1, 0), Vec3(0, -1, 0), Vec3(1, -1, 0), Vec3(1, 0, 0)},
                    {1, kHalfSqrt2, 1, kHalfSqrt2, 1, kHalfSqrt2, 1, kHalfSqrt2, 1},
                    {0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1});
}

// The 7-point circle: three 120-degree arcs on the circumscribed triangle, middle weights
// cos 60 = 1/2 (P&T chapter 7).
NurbsCurve circle7() {
  const double r3 = std::sqrt(3.0);
  return NurbsCurve(2,
                    {Vec3(1, 0, 0), Vec3(1, r3, 0), Vec3(-0.5, r3 / 2, 0), Vec3(-2, 0, 0),
                     Vec3(-0.5, -r3 / 2, 0), Vec3(1, -r3, 0), Vec3(1, 0, 0)},
                    {1, 0.5, 1, 0.5, 1, 0.5, 1},
                    {0, 0, 0, 1.0 / 3, 1.0 / 3, 2.0 / 3, 2.0 / 3, 1, 1, 1});
}

void check_on_unit_circle(const NurbsCurve& curve, const std::string& name) {
  Tally tally(name + ": | |C| - 1 | (absolute)");
  const std::vector<BezierPiece> pieces = vks::bezier_pieces(curve);
  constexpr int kSamples = 20000;
  for (int i = 0; i <= kSamples; ++i) {
    const double t = curve.t_min() + (curve.t_max() - curve.t_min()) * i / kSamples;
    const Vec3 a = curve.position(t);
    const Vec3 b = piece_position(pieces, t);
    tally.check(std::abs(glm::length(a) - 1.0) + std::abs(a.z), 1e-14, 1.0,
                [&] { return "de Boor at t " + std::to_string(t) + ": " + str(a); });
    tally.check(std::abs(glm::length(b) - 1.0) + std::abs(b.z), 1e-14, 1.0,
                [&] { return "piece at t " + std::to_string(t) + ": " + str(b); });
    // The curvature of a unit circle is 1 wherever the speed is not zero.
    const vks::CurvePoint point = curve.at(t);
    tally.check(std::abs(vks::curvature(point) - 1.0), 1e-12, 0.0,
                [&] { return "curvature at t " + std::to_string(t); });
  }
}

}  // namespace

TEST(Nurbs, nine_point_circle_lies_on_the_unit_circle) {
  check_on_unit_circle(circle9(), "circle9");
}

TEST(Nurbs, seven_point_circle_lies_on_the_unit_circle) {
  check_on_unit_circle(circle7(), "circle7");
}

TEST(Nurbs, circle_tracks_load_as_the_exact_circles) {
  for (const char* name : {"nurbs_circle.json", "nurbs_circle_7.json"}) {
    SCOPED_TRACE(name);
    const vks::Track track = vks::load_track(kBundled / name);
    EXPECT_TRUE(track.warnings.empty());
    ASSERT_EQ(track.curves.size(), 1u);
    const vks::Curve& curve = track.curves[0];
    ASSERT_NE(curve.as<vks::NurbsParams>(), nullptr);
    EXPECT_EQ(curve.as<vks::NurbsParams>()->degree, 2);
    const NurbsCurve loaded = vks::make_nurbs(curve);
    const NurbsCurve expected = std::string(name) == "nurbs_circle.json" ? circle9() : circle7();
    ASSERT_EQ(loaded.point_count(), expected.point_count());
    for (std::size_t i = 0; i < loaded.point_count(); ++i) {
      EXPECT_EQ(loaded.points()[i], expected.points()[i]) << i;
      EXPECT_EQ(loaded.weights()[i], expected.weights()[i]) << i;
    }
    EXPECT_EQ(std::vector<double>(loaded.knots().begin(), loaded.knots().end()),
              std::vector<double>(expected.knots().begin(), expected.knots().end()));
    check_on_unit_circle(loaded, name);
  }
}

// ---- Validation -------------------------------------------------------------------------------

namespace {

void expect_spline_error(const std::function<void()>& action,
                         const std::vector<std::string>& parts) {
  try {
    action();
  } catch (const vks::SplineError& error) {
    const std::string message = error.what();
    for (const std::string& part : parts) {
      EXPECT_NE(message.find(part), std::string::npos)
          << "message: " << message << "\nexpected to contain: " << part;
    }
    return;
  } catch (const std::exception& other) {
    ADD_FAILURE() << "expected a SplineError, got: " << other.what();
    return;
  }
  ADD_FAILURE() << "expected a SplineError, nothing was thrown";
}

#define EXPECT_SPLINE_ERROR(statement, ...)                         \
  do {                                                              \
    SCOPED_TRACE(#statement);                                       \
    expect_spline_error([&] { (void)(statement); }, {__VA_ARGS__}); \
  } while (0)

std::vector<Vec3> line_points(std::size_t n) {
  std::vector<Vec3> points;
  for (std::size_t i = 0; i < n; ++i) points.emplace_back(static_cast<double>(i), 0.0, 0.0);
  return points;
}

}  // namespace

TEST(Nurbs, invalid_input_throws_spline_error_naming_the_problem) {
  const std::vector<Vec3> five = line_points(5);
  const std::vector<double> good = {0, 0, 0, 0, 0.5, 1, 1, 1, 1};
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NO_THROW(NurbsCurve(3, five, {}, good));
  // Knots.
  EXPECT_SPLINE_ERROR(NurbsCurve(3, five, {}, {0, 0, 0, 0, 0.7, 0.5, 1, 1, 1}),
                      "knots[5] = 0.5 is smaller than knots[4] = 0.7", "must not decrease");
  EXPECT_SPLINE_ERROR(NurbsCurve(3, five, {}, {0, 0, 0, 0, 1, 1, 1, 1}),
                      "needs 9 knots (n + p + 1), got 8");
  EXPECT_SPLINE_ERROR(NurbsCurve(3, five, {}, {0, 0, 0, 0, nan, 1, 1, 1, 1}),
                      "knots[4] is not finite");
  EXPECT_SPLINE_ERROR(NurbsCurve(3, five, {}, {0, 0, 0, 0, 0.5, 1, 1, 1, inf}),
                      "knots[8] is not finite");
  EXPECT_SPLINE_ERROR(NurbsCurve(3, five, {}, {0, 0, 0, 0, 0, 0.5, 1, 1, 1}),
                      "knot 0 appears 5 times", "at most 4 (p + 1)");
  EXPECT_SPLINE_ERROR(
      NurbsCurve(3, line_points(8), {}, {0, 0, 0, 0, 0.5, 0.5, 0.5, 0.5, 1, 1, 1, 1}),
      "knot 0.5 appears 4 times", "inside the range (0, 1)", "at most 3 there",
      "breaks the curve apart");
  EXPECT_SPLINE_ERROR(NurbsCurve(3, line_points(4), {}, {0, 0, 0, 1, 1, 1, 1, 2}),
                      "parameter range [knots[3], knots[4]] = [1, 1] is empty");
  // Weights.
  EXPECT_SPLINE_ERROR(NurbsCurve(3, five, {1, 1, 0, 1, 1}, good),
                      "weights[2] = 0 must be positive");
  EXPECT_SPLINE_ERROR(NurbsCurve(3, five, {1, 1, 1, -2, 1}, good),
                      "weights[3] = -2 must be positive");
  EXPECT_SPLINE_ERROR(NurbsCurve(3, five, {nan, 1, 1, 1, 1}, good),
                      "weights[0] is not finite (nan)");
  EXPECT_SPLINE_ERROR(NurbsCurve(3, five, {1, 1, 1, 1, inf}, good),
                      "weights[4] is not finite (inf)");
  EXPECT_SPLINE_ERROR(NurbsCurve(3, five, {1, 1}, good), "one weight per control point (5), got 2");
  // Degree and points.
  EXPECT_SPLINE_ERROR(NurbsCurve(0, five, {}, {0, 0, 1, 1, 1}), "degree must be at least 1, got 0");
  EXPECT_SPLINE_ERROR(NurbsCurve(-2, five, {}, {}), "at least 1, got -2");
  EXPECT_SPLINE_ERROR(NurbsCurve(8, line_points(9), {}, std::vector<double>(18, 0.0)),
                      "at most 7, got 8");
  EXPECT_SPLINE_ERROR(NurbsCurve(4, line_points(3), {}, {0, 0, 0, 0, 0, 1, 1, 1}),
                      "degree 4 needs at least 5 control points, got 3");
  EXPECT_SPLINE_ERROR(NurbsCurve(4, line_points(4), {}, {}),
                      "degree 4 needs at least 5 control points");
  std::vector<Vec3> bad = five;
  bad[2].y = nan;
  EXPECT_SPLINE_ERROR(NurbsCurve(3, bad, {}, good), "points[2] has a non-finite coordinate");
  // Closed curves.
  EXPECT_SPLINE_ERROR(vks::make_periodic_nurbs(3, line_points(2)),
                      "at least 3 control points, got 2");
  EXPECT_SPLINE_ERROR(vks::make_periodic_nurbs(3, five, {}, {0, 1, 2}),
                      "closed curve with 5 control points needs 6 knots");
  EXPECT_SPLINE_ERROR(vks::make_periodic_nurbs(3, five, {}, {1, 1, 1, 1, 1, 1}), "span no period");
  EXPECT_SPLINE_ERROR(vks::make_periodic_nurbs(2, five, {}, {0, 0, 1, 2, 3, 3}),
                      "knot 0 appears 3 times around the loop (at the seam", "at most 2");
  EXPECT_SPLINE_ERROR(vks::make_periodic_nurbs(2, five, {}, {0, 1, 1, 1, 2, 3}),
                      "knot 1 appears 3 times");
  EXPECT_SPLINE_ERROR(vks::make_periodic_nurbs(2, five, {}, {0, 2, 1, 3, 4, 5}),
                      "knots[2] = 1 is smaller");
  EXPECT_SPLINE_ERROR(vks::make_periodic_nurbs(0, five), "degree must be at least 1");
  EXPECT_SPLINE_ERROR(vks::make_periodic_nurbs(2, five, {1, 1, 1, 1, 0}),
                      "weights[4] = 0 must be positive");
  EXPECT_NO_THROW(vks::make_periodic_nurbs(2, five, {}, {0, 0, 1, 2, 3, 4}));  // seam 2 = p
}

// Found by the nurbs fuzz target (tests/fuzz/regressions/nurbs): finite knots whose difference
// overflows were accepted, and every ratio of de Boor's algorithm, (t - u_i) / (u_j - u_i), was
// then 0 or NaN: the curve was NaN at its end.
TEST(Nurbs, knots_whose_differences_overflow_are_refused) {
  const std::vector<Vec3> three = line_points(3);
  EXPECT_SPLINE_ERROR(NurbsCurve(2, three, {}, {-1e308, -1e308, -1e308, 1e308, 1e308, 1e308}),
                      "knots[0] = -1e+308 and knots[5] = 1e+308 differ by more than the largest "
                      "double");
  EXPECT_SPLINE_ERROR(NurbsCurve(2, three, {}, {-1e308, -1e308, 0, 1e308, 1e308, 1e308}),
                      "differ by more than the largest double");
  // A closed curve's own knots reach a period or more beyond the loop's: those overflow here,
  // though tau_n - tau_0 = 1.5e308 does not.
  EXPECT_SPLINE_ERROR(vks::make_periodic_nurbs(2, three, {}, {0, 0.5e308, 1e308, 1.5e308}),
                      "the period knots[3] - knots[0] = 1.5e+308 is too large");
  // Wide but representable ranges still make finite curves.
  const NurbsCurve wide(2, three, {}, {0, 0, 0, 1e308, 1e308, 1e308});
  const NurbsCurve closed = vks::make_periodic_nurbs(2, three, {}, {0, 1e307, 2e307, 3e307});
  for (const NurbsCurve* curve : {&wide, &closed}) {
    for (const double t : {curve->t_min(), 0.5 * curve->t_max(), curve->t_max()}) {
      const Vec3 p = curve->position(t);
      EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) << t;
    }
  }
}

TEST(Nurbs, evaluation_clamps_to_the_range_and_rejects_nan) {
  const NurbsCurve curve = circle9();
  EXPECT_EQ(curve.position(-1.0), curve.position(0.0));
  EXPECT_EQ(curve.position(2.0), curve.position(1.0));
  EXPECT_EQ(curve.position(1.0), Vec3(1, 0, 0));
  EXPECT_ERROR((void)curve.position(std::nan("")), vks::ErrorCode::BadInput);
  EXPECT_ERROR((void)curve.derivatives(std::nan(""), 1), vks::ErrorCode::BadInput);
  EXPECT_ERROR((void)curve.derivatives(0.5, -1), vks::ErrorCode::BadInput);
}
