// Helpers shared by the core property tests: seeded random data, magnitudes for the derived
// tolerances, and a failure tally that keeps a broken formula's report short.
//
// The random data is part of what a test tests: random_points(seed, ...) draws the same
// values for the same seed in every file, so a seed names one data set.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "vkspline/core/basis.hpp"
#include "vkspline/core/reference.hpp"
#include "vkspline/core/vec.hpp"

namespace vks::test {

inline constexpr double kEps = std::numeric_limits<double>::epsilon();

// A point to 17 significant digits, for failure messages.
inline std::string str(const Vec3& v) {
  std::ostringstream out;
  out.precision(17);
  out << "(" << v.x << ", " << v.y << ", " << v.z << ")";
  return out.str();
}

inline double max_abs(const Vec3& v) {
  return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
}
template <typename Range>
double max_abs_of(const Range& r) {
  double m = 0.0;
  for (const Vec3& v : r) m = std::max(m, max_abs(v));
  return m;
}

// n points offset + scale * (x, y, z), x, y, z uniform in [-1, 1], drawn from mt19937(seed)
// in the order x, y, z.
inline std::vector<Vec3> random_points(std::uint32_t seed, std::size_t n, double scale = 1.0,
                                       Vec3 offset = Vec3(0.0)) {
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

// The point counts the contract allows, written independently of basis.cpp: a count near
// `want` that the basis accepts (the smallest such count >= want, except closed Bezier,
// which rounds to the nearest multiple of 3).
inline std::size_t valid_count(BasisType basis, bool closed, std::size_t want) {
  switch (basis) {
    case BasisType::Bezier: {
      std::size_t m = std::max<std::size_t>(1, (want + 1) / 3);
      return closed ? 3 * m : 3 * m + 1;
    }
    case BasisType::Hermite:
      return std::max<std::size_t>(4, want + (want % 2));
    case BasisType::Natural:
      return std::max<std::size_t>(closed ? 3 : 2, want);
    case BasisType::CatmullRom:
    case BasisType::BSpline:
      return std::max<std::size_t>(closed ? 3 : 4, want);
  }
  return want;  // no default above: a new basis writes its own rule (-Wswitch)
}

// One random data set: random_points(seed, count for want, scale, offset).
struct Scenario {
  std::uint32_t seed;
  std::size_t want;
  double scale;
  Vec3 offset;
};

// u samples in [0, 1]: a uniform grid of grid + 1 values with both ends, then `random`
// values drawn from mt19937(seed).
inline std::vector<double> u_samples(std::uint32_t seed, std::size_t grid = 10,
                                     std::size_t random = 10) {
  std::vector<double> out;
  for (std::size_t i = 0; i <= grid; ++i) {
    out.push_back(static_cast<double>(i) / static_cast<double>(grid));
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> dist(0.0, 1.0);
  for (std::size_t i = 0; i < random; ++i) out.push_back(dist(rng));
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

// |actual - expected|_inf <= tol, as one check of the tally.
inline void check_near(Tally& tally, const Vec3& actual, const Vec3& expected, double tol,
                       const std::string& what) {
  const double d = max_abs(actual - expected);
  tally.check(d <= tol, [&] {
    std::ostringstream out;
    out << what << ": got " << str(actual) << ", want " << str(expected) << ", |diff|_inf " << d
        << " > tol " << tol;
    return out.str();
  });
}

// sum_ij |B_ij| max|G_j|: the magnitude the matrix-form (Horner) rounding error scales with.
inline double matrix_magnitude(const glm::dmat4& b, const Segment& g) {
  double m = 0.0;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) m += std::abs(b[j][i]) * max_abs(g[static_cast<std::size_t>(j)]);
  }
  return m;
}

// The largest magnitude the reference reads: its Bezier points, over all segments.
inline double reference_magnitude(const ReferenceEvaluator& ref) {
  double m = 0.0;
  for (std::size_t k = 0; k < ref.segment_count(); ++k) m = std::max(m, max_abs_of(ref.bezier(k)));
  return m;
}

// "<basis> open|closed n=<n> scale=<scale> tension=<s>": names a case in failure messages.
inline std::string label(BasisType basis, bool closed, std::size_t n, double scale, double s) {
  std::ostringstream out;
  out << basis_name(basis) << (closed ? " closed" : " open") << " n=" << n << " scale=" << scale
      << " tension=" << s;
  return out.str();
}

}  // namespace vks::test
