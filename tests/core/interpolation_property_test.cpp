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
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/basis.hpp"
#include "core/conversion.hpp"
#include "core/reference.hpp"
#include "core/spline.hpp"

namespace {

using vks::BasisType;
using vks::Segment;
using vks::Vec3;

constexpr double kEps = std::numeric_limits<double>::epsilon();

std::string str(const Vec3& v) {
  std::ostringstream out;
  out.precision(17);
  out << "(" << v.x << ", " << v.y << ", " << v.z << ")";
  return out.str();
}

double max_abs(const Vec3& v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }
template <typename Range>
double max_abs_of(const Range& r) {
  double m = 0.0;
  for (const Vec3& v : r) m = std::max(m, max_abs(v));
  return m;
}

std::vector<Vec3> random_points(std::uint32_t seed, std::size_t n, double scale, Vec3 offset) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coord(-1.0, 1.0);
  std::vector<Vec3> out(n);
  for (Vec3& p : out) {
    const double x = coord(rng);
    const double y = coord(rng);
    const double z = coord(rng);
    p = offset + scale * Vec3(x, y, z);
  }
  return out;
}

// The point counts the contract allows, written independently of basis.cpp: the smallest
// count >= want that the basis accepts.
std::size_t valid_count(BasisType basis, bool closed, std::size_t want) {
  switch (basis) {
    case BasisType::Bezier: {
      std::size_t m = std::max<std::size_t>(1, (want + 1) / 3);
      return closed ? 3 * m : 3 * m + 1;
    }
    case BasisType::Hermite:
      return std::max<std::size_t>(4, want + (want % 2));
    case BasisType::Natural:
      return std::max<std::size_t>(closed ? 3 : 2, want);
    default:
      return std::max<std::size_t>(closed ? 3 : 4, want);
  }
}

struct Scenario {
  std::uint32_t seed;
  std::size_t want;
  double scale;
  Vec3 offset;
};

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

// Counts failures and reports only the first few in detail (a broken formula would otherwise
// print thousands of lines), then one summary.
class Tally {
 public:
  void check(bool ok, const std::function<std::string()>& describe) {
    ++checks_;
    if (ok) return;
    if (failures_ < 6) ADD_FAILURE() << describe();
    ++failures_;
  }
  void finish() const {
    EXPECT_EQ(failures_, 0u) << failures_ << " of " << checks_ << " checks failed";
    EXPECT_GT(checks_, 0u);
  }

 private:
  std::size_t checks_ = 0;
  std::size_t failures_ = 0;
};

void check_near(Tally& tally, const Vec3& actual, const Vec3& expected, double tol,
                const std::string& what) {
  const double d = max_abs(actual - expected);
  tally.check(d <= tol, [&] {
    std::ostringstream out;
    out << what << ": got " << str(actual) << ", want " << str(expected) << ", |diff|_inf " << d
        << " > tol " << tol;
    return out.str();
  });
}

// sum_ij |B_ij| max|G_j|: the magnitude the matrix-form rounding error scales with.
double matrix_magnitude(const glm::dmat4& b, const Segment& g) {
  double m = 0.0;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) m += std::abs(b[j][i]) * max_abs(g[static_cast<std::size_t>(j)]);
  }
  return m;
}

// The largest magnitude the reference reads for segment k: its Bezier points.
double reference_magnitude(const vks::ReferenceEvaluator& ref) {
  double m = 0.0;
  for (std::size_t k = 0; k < ref.segment_count(); ++k) m = std::max(m, max_abs_of(ref.bezier(k)));
  return m;
}

std::string label(const char* basis, bool closed, std::size_t n, double scale, double s) {
  std::ostringstream out;
  out << basis << (closed ? " closed" : " open") << " n=" << n << " scale=" << scale
      << " tension=" << s;
  return out.str();
}

constexpr double kTensions[] = {0.0, 0.25, 0.5, 1.0, 2.0, -0.5};

}  // namespace

// GIVEN random points, WHEN a Catmull-Rom curve of any tension is evaluated by the
// reference, THEN segment k starts at p_k+1 and ends at p_k+2 (indices mod n when closed).
TEST(Interpolation, catmull_rom_reference_passes_through_its_points) {
  Tally tally;
  for (const Scenario& sc : scenarios()) {
    for (bool closed : {false, true}) {
      for (double s : kTensions) {
        const std::size_t n = valid_count(BasisType::CatmullRom, closed, sc.want);
        const auto pts = random_points(sc.seed, n, sc.scale, sc.offset);
        const vks::Spline spline(pts, {BasisType::CatmullRom, s, closed});
        const vks::ReferenceEvaluator ref(spline);
        ASSERT_EQ(ref.segment_count(), closed ? n : n - 3);
        const double tol = 32.0 * kEps * reference_magnitude(ref);
        const std::string what = label("catmull-rom", closed, n, sc.scale, s);
        for (std::size_t k = 0; k < ref.segment_count(); ++k) {
          check_near(tally, ref.at(k, 0.0).position, pts[(k + 1) % n], tol,
                     what + " seg " + std::to_string(k) + " u=0");
          check_near(tally, ref.at(k, 1.0).position, pts[(k + 2) % n], tol,
                     what + " seg " + std::to_string(k) + " u=1");
        }
      }
    }
  }
  tally.finish();
}

// GIVEN random points, WHEN a Catmull-Rom curve is evaluated in its basis-matrix form
// U . B(s) . G (what the GPU runs), THEN it too starts at p_k+1 and ends at p_k+2.
TEST(Interpolation, catmull_rom_matrix_form_passes_through_its_points) {
  Tally tally;
  for (const Scenario& sc : scenarios()) {
    for (bool closed : {false, true}) {
      for (double s : kTensions) {
        const std::size_t n = valid_count(BasisType::CatmullRom, closed, sc.want);
        const auto pts = random_points(sc.seed, n, sc.scale, sc.offset);
        const vks::Spline spline(pts, {BasisType::CatmullRom, s, closed});
        const glm::dmat4 b = vks::basis_matrix(BasisType::CatmullRom, s);
        const std::string what = label("catmull-rom", closed, n, sc.scale, s);
        for (std::size_t k = 0; k < spline.segment_count(); ++k) {
          const Segment g = spline.geometry(k);
          const double tol = 32.0 * kEps * matrix_magnitude(b, g);
          check_near(tally, vks::evaluate_matrix_form(b, g, 0.0).position, pts[(k + 1) % n], tol,
                     what + " seg " + std::to_string(k) + " u=0");
          check_near(tally, vks::evaluate_matrix_form(b, g, 1.0).position, pts[(k + 2) % n], tol,
                     what + " seg " + std::to_string(k) + " u=1");
        }
      }
    }
  }
  tally.finish();
}

// GIVEN random points, WHEN a Catmull-Rom curve with tension s is evaluated, THEN its
// tangent at p_i is s (p_i+1 - p_i-1): at both ends of every segment, in both routes.
TEST(Interpolation, catmull_rom_tangent_is_tension_times_neighbour_chord) {
  Tally tally;
  for (const Scenario& sc : scenarios()) {
    for (bool closed : {false, true}) {
      for (double s : kTensions) {
        const std::size_t n = valid_count(BasisType::CatmullRom, closed, sc.want);
        const auto pts = random_points(sc.seed, n, sc.scale, sc.offset);
        const vks::Spline spline(pts, {BasisType::CatmullRom, s, closed});
        const vks::ReferenceEvaluator ref(spline);
        const glm::dmat4 b = vks::basis_matrix(BasisType::CatmullRom, s);
        const std::string what = label("catmull-rom", closed, n, sc.scale, s);
        for (std::size_t k = 0; k < ref.segment_count(); ++k) {
          const Vec3& p0 = pts[k % n];
          const Vec3& p1 = pts[(k + 1) % n];
          const Vec3& p2 = pts[(k + 2) % n];
          const Vec3& p3 = pts[(k + 3) % n];
          const Vec3 t1 = s * (p2 - p0);
          const Vec3 t2 = s * (p3 - p1);
          // d1 = 3 (b1 - b0): cancellation of Bezier points of magnitude Mb.
          const double tol_ref = 64.0 * kEps * std::max(reference_magnitude(ref), max_abs(t1));
          check_near(tally, ref.at(k, 0.0).d1, t1, tol_ref, what + " ref d1 u=0 seg " + std::to_string(k));
          check_near(tally, ref.at(k, 1.0).d1, t2, tol_ref, what + " ref d1 u=1 seg " + std::to_string(k));
          const Segment g = spline.geometry(k);
          const double tol_mat = 64.0 * kEps * matrix_magnitude(b, g);
          check_near(tally, vks::evaluate_matrix_form(b, g, 0.0).d1, t1, tol_mat,
                     what + " matrix d1 u=0 seg " + std::to_string(k));
          check_near(tally, vks::evaluate_matrix_form(b, g, 1.0).d1, t2, tol_mat,
                     what + " matrix d1 u=1 seg " + std::to_string(k));
        }
      }
    }
  }
  tally.finish();
}

// GIVEN random positions and tangents p0, t0, p1, t1, ..., WHEN a Hermite curve is built,
// THEN segment k runs from p_k to p_k+1 with p'(0) = t_k and p'(1) = t_k+1; a closed curve's
// last segment ends at p_0 with tangent t_0. Both routes.
TEST(Interpolation, hermite_passes_through_positions_with_given_tangents) {
  Tally tally;
  for (const Scenario& sc : scenarios()) {
    for (bool closed : {false, true}) {
      const std::size_t n = valid_count(BasisType::Hermite, closed, sc.want);
      const std::size_t m = n / 2;
      const auto pts = random_points(sc.seed, n, sc.scale, sc.offset);
      const vks::Spline spline(pts, {BasisType::Hermite, 0.5, closed});
      const vks::ReferenceEvaluator ref(spline);
      ASSERT_EQ(ref.segment_count(), closed ? m : m - 1);
      const glm::dmat4 b = vks::basis_matrix(BasisType::Hermite);
      const double tol_ref = 64.0 * kEps * std::max(reference_magnitude(ref), max_abs_of(pts));
      const std::string what = label("hermite", closed, n, sc.scale, 0.0);
      auto pos = [&](std::size_t i) { return pts[(2 * i) % n]; };
      auto tan = [&](std::size_t i) { return pts[(2 * i + 1) % n]; };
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
  }
  tally.finish();
}

// GIVEN random points, WHEN a natural spline is built, THEN segment k starts at p_k and ends
// at p_k+1; the open curve's last segment ends at p_n-1, the closed one's at p_0. Both routes.
TEST(Interpolation, natural_spline_passes_through_every_point) {
  Tally tally;
  for (const Scenario& sc : scenarios()) {
    for (bool closed : {false, true}) {
      const std::size_t n = valid_count(BasisType::Natural, closed, sc.want);
      const auto pts = random_points(sc.seed, n, sc.scale, sc.offset);
      const vks::Spline spline(pts, {BasisType::Natural, 0.5, closed});
      const vks::ReferenceEvaluator ref(spline);
      ASSERT_EQ(ref.segment_count(), closed ? n : n - 1);
      ASSERT_EQ(spline.natural_tangents().size(), n);
      const glm::dmat4 b = vks::basis_matrix(BasisType::Natural);
      const double tol_ref = 32.0 * kEps * reference_magnitude(ref);
      const std::string what = label("natural", closed, n, sc.scale, 0.0);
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
  }
  tally.finish();
}

// GIVEN random Bezier control points, THEN segment k starts at point 3k and ends at 3k+3
// (a closed curve's last segment ends at point 0): the Bezier end points are interpolated.
TEST(Interpolation, bezier_passes_through_its_end_points) {
  Tally tally;
  for (const Scenario& sc : scenarios()) {
    for (bool closed : {false, true}) {
      const std::size_t n = valid_count(BasisType::Bezier, closed, sc.want);
      const auto pts = random_points(sc.seed, n, sc.scale, sc.offset);
      const vks::Spline spline(pts, {BasisType::Bezier, 0.5, closed});
      const vks::ReferenceEvaluator ref(spline);
      ASSERT_EQ(ref.segment_count(), closed ? n / 3 : (n - 1) / 3);
      const glm::dmat4 b = vks::basis_matrix(BasisType::Bezier);
      const double tol_ref = 32.0 * kEps * max_abs_of(pts);
      const std::string what = label("bezier", closed, n, sc.scale, 0.0);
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
  }
  tally.finish();
}
