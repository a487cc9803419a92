// Validation properties: which curves Spline accepts, what it says about the others, the
// command-line names, and the gather rule the GPU indexes with.
//
// GIVEN point counts, coordinates and tensions, THEN Spline throws vks::SplineError for
//  - too few points (the message names the minimum),
//  - Bezier counts other than 3m+1 (open) / 3m (closed), odd Hermite counts,
//  - a non-finite coordinate anywhere or a non-finite tension,
// and accepts every other count with the segment count of the contract; parse_basis takes the
// five names (any case) and nothing else; the enum values are the GPU's; geometry(k) is what
// gather_rule indexes in gather_source().
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "property_support.hpp"
#include "vkspline/core/basis.hpp"
#include "vkspline/core/error.hpp"
#include "vkspline/core/spline.hpp"

namespace vks::test {
namespace {

// The contract, written out independently of basis.cpp.
std::size_t expected_min(BasisType basis, bool closed) {
  switch (basis) {
    case BasisType::Hermite:
      return 4;  // two (position, tangent) pairs
    case BasisType::Natural:
      return closed ? 3 : 2;
    case BasisType::Bezier:
    case BasisType::CatmullRom:
    case BasisType::BSpline:
      return closed ? 3 : 4;
  }
  return 0;  // no default above: a new basis writes its own minimum (-Wswitch)
}

bool expected_valid(BasisType basis, std::size_t n, bool closed) {
  if (n < expected_min(basis, closed)) return false;
  if (basis == BasisType::Bezier) return closed ? n % 3 == 0 : (n - 1) % 3 == 0;
  if (basis == BasisType::Hermite) return n % 2 == 0;
  return true;
}

std::size_t expected_segments(BasisType basis, std::size_t n, bool closed) {
  switch (basis) {
    case BasisType::CatmullRom:
    case BasisType::BSpline:
      return closed ? n : n - 3;
    case BasisType::Bezier:
      return closed ? n / 3 : (n - 1) / 3;
    case BasisType::Hermite:
      return closed ? n / 2 : n / 2 - 1;
    case BasisType::Natural:
      return closed ? n : n - 1;
  }
  return 0;
}

// The SplineError message of building the curve, or nullopt when it builds. Any other
// exception type fails the test.
std::optional<std::string> build_error(std::vector<Vec3> pts, vks::CurveSpec spec) {
  try {
    const vks::Spline spline(std::move(pts), spec);
    return std::nullopt;
  } catch (const vks::SplineError& e) {
    return std::string(e.what());
  }
}

}  // namespace

// GIVEN n = 0 .. min-1 points for any basis, open or closed, THEN Spline throws SplineError
// whose message contains the minimum; n = min builds.
TEST(Validation, too_few_points_throw_spline_error_naming_the_minimum) {
  for (BasisType basis : vks::kAllBases) {
    for (bool closed : {false, true}) {
      const std::size_t min = expected_min(basis, closed);
      EXPECT_EQ(vks::min_points(basis, closed), min)
          << vks::basis_name(basis) << (closed ? " closed" : " open");
      for (std::size_t n = 0; n < min; ++n) {
        const auto err = build_error(random_points(1, n), {basis, 0.5, closed});
        ASSERT_TRUE(err.has_value()) << vks::basis_name(basis) << " n=" << n << " built";
        EXPECT_NE(err->find(std::to_string(min)), std::string::npos)
            << vks::basis_name(basis) << " n=" << n << ": \"" << *err
            << "\" does not name the minimum " << min;
      }
      // The smallest valid count at or above min builds.
      std::size_t n = min;
      while (!expected_valid(basis, n, closed)) ++n;
      EXPECT_FALSE(build_error(random_points(2, n), {basis, 0.5, closed}).has_value())
          << vks::basis_name(basis) << " n=" << n;
    }
  }
}

// GIVEN every count 0..40 for every basis, open and closed, THEN Spline builds exactly when
// the contract allows it (Bezier 3m+1 / 3m, Hermite even, minimums), with the contract's
// segment count, and point_count_error agrees.
TEST(Validation, spline_accepts_exactly_the_contract_counts_with_the_contract_segments) {
  for (BasisType basis : vks::kAllBases) {
    for (bool closed : {false, true}) {
      for (std::size_t n = 0; n <= 40; ++n) {
        const bool valid = expected_valid(basis, n, closed);
        const auto err =
            build_error(random_points(static_cast<std::uint32_t>(n + 7), n), {basis, 0.5, closed});
        EXPECT_EQ(!err.has_value(), valid)
            << vks::basis_name(basis) << (closed ? " closed" : " open") << " n=" << n
            << (err ? ": " + *err : std::string(" built"));
        EXPECT_EQ(!vks::point_count_error(basis, n, closed).has_value(), valid)
            << vks::basis_name(basis) << " n=" << n;
        if (valid && !err) {
          const vks::Spline spline(random_points(3, n), {basis, 0.5, closed});
          EXPECT_EQ(spline.segment_count(), expected_segments(basis, n, closed))
              << vks::basis_name(basis) << (closed ? " closed" : " open") << " n=" << n;
          EXPECT_EQ(vks::segment_count(basis, n, closed), expected_segments(basis, n, closed));
        }
      }
    }
  }
}

// GIVEN Bezier counts that are not 3m+1 (open) / 3m (closed), THEN the message states the
// required form; odd Hermite counts are refused with a message about pairs.
TEST(Validation, bezier_and_hermite_bad_counts_say_the_required_form) {
  for (std::size_t n : {5u, 6u, 8u, 9u, 11u}) {
    const auto err = build_error(random_points(4, n), {BasisType::Bezier, 0.5, false});
    ASSERT_TRUE(err.has_value()) << "open bezier n=" << n;
    EXPECT_NE(err->find("3m+1"), std::string::npos) << *err;
  }
  for (std::size_t n : {4u, 5u, 7u, 8u, 10u}) {
    const auto err = build_error(random_points(5, n), {BasisType::Bezier, 0.5, true});
    ASSERT_TRUE(err.has_value()) << "closed bezier n=" << n;
    EXPECT_NE(err->find("3m"), std::string::npos) << *err;
  }
  for (bool closed : {false, true}) {
    for (std::size_t n : {5u, 7u, 9u, 21u}) {
      const auto err = build_error(random_points(6, n), {BasisType::Hermite, 0.5, closed});
      ASSERT_TRUE(err.has_value()) << "hermite n=" << n;
      EXPECT_NE(err->find("even"), std::string::npos) << *err;
    }
  }
}

// GIVEN a valid point set with one coordinate replaced by NaN, +inf or -inf (first, middle or
// last point; x, y or z), THEN every basis throws SplineError naming the point.
TEST(Validation, non_finite_coordinates_throw_spline_error) {
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (BasisType basis : vks::kAllBases) {
    for (bool closed : {false, true}) {
      std::size_t n = 10;
      while (!expected_valid(basis, n, closed)) ++n;
      for (std::size_t where : {std::size_t{0}, n / 2, n - 1}) {
        for (int axis = 0; axis < 3; ++axis) {
          for (double value : bad) {
            auto pts = random_points(8, n);
            pts[where][axis] = value;
            const auto err = build_error(pts, {basis, 0.5, closed});
            ASSERT_TRUE(err.has_value()) << vks::basis_name(basis) << " point " << where << " axis "
                                         << axis << " value " << value << " built";
            EXPECT_NE(err->find(std::to_string(where)), std::string::npos) << *err;
          }
        }
      }
    }
  }
}

// GIVEN a Catmull-Rom curve with a NaN or infinite tension, THEN Spline throws SplineError;
// any finite tension (0 and negative included) builds.
TEST(Validation, non_finite_tension_throws_spline_error) {
  for (bool closed : {false, true}) {
    for (double s :
         {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity()}) {
      EXPECT_TRUE(build_error(random_points(9, 6), {BasisType::CatmullRom, s, closed}).has_value())
          << s;
    }
    for (double s : {0.0, -1.0, 0.5, 1e3}) {
      EXPECT_FALSE(build_error(random_points(9, 6), {BasisType::CatmullRom, s, closed}).has_value())
          << s;
    }
  }
}

// GIVEN the five command-line names in any case, THEN parse_basis returns their basis and
// basis_name gives the name back; anything else (near misses, padding, empty) is nullopt.
TEST(Validation, parse_basis_accepts_the_five_names_and_rejects_others) {
  const struct {
    const char* name;
    BasisType basis;
  } names[] = {{"hermite", BasisType::Hermite},
               {"bezier", BasisType::Bezier},
               {"catmull-rom", BasisType::CatmullRom},
               {"bspline", BasisType::BSpline},
               {"natural", BasisType::Natural}};
  const std::string list = vks::basis_name_list();
  for (const auto& entry : names) {
    EXPECT_EQ(vks::parse_basis(entry.name), entry.basis) << entry.name;
    EXPECT_EQ(vks::basis_name(entry.basis), entry.name);
    std::string upper(entry.name);
    for (char& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    EXPECT_EQ(vks::parse_basis(upper), entry.basis) << upper;
    std::string mixed(entry.name);
    mixed[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(mixed[0])));
    EXPECT_EQ(vks::parse_basis(mixed), entry.basis) << mixed;
    EXPECT_NE(list.find(entry.name), std::string::npos) << list;
  }
  for (const char* bad :
       {"", " ", "catmull", "catmullrom", "catmull_rom", "b-spline", "b_spline", "bezier ",
        " hermite", "linear", "naturals", "natura", "cubic", "lagrange", "hermite,bezier"}) {
    EXPECT_FALSE(vks::parse_basis(bad).has_value()) << "\"" << bad << "\"";
  }
  EXPECT_FALSE(vks::parse_basis(std::string_view("hermite\0", 8)).has_value()) << "embedded NUL";
}

// GIVEN the enum, THEN its numeric values are the GPU interface's (shaders/shared).
TEST(Validation, basis_enum_values_match_the_gpu_interface) {
  EXPECT_EQ(static_cast<std::uint32_t>(BasisType::Hermite), 0u);
  EXPECT_EQ(static_cast<std::uint32_t>(BasisType::Bezier), 1u);
  EXPECT_EQ(static_cast<std::uint32_t>(BasisType::CatmullRom), 2u);
  EXPECT_EQ(static_cast<std::uint32_t>(BasisType::BSpline), 3u);
  EXPECT_EQ(static_cast<std::uint32_t>(BasisType::Natural), 4u);
}

// GIVEN any curve, open or closed, THEN row r of geometry(k) is element
// (stride k + offsets[r]) mod size of gather_source(): the rule the GPU gathers by gives the
// CPU's geometry, and for Hermite / natural it is (p_k, p_k+1, t_k, t_k+1).
TEST(Validation, gather_rule_reproduces_geometry_from_the_gather_source) {
  for (BasisType basis : vks::kAllBases) {
    for (bool closed : {false, true}) {
      for (std::size_t want : {4u, 9u, 16u}) {
        std::size_t n = want;
        while (!expected_valid(basis, n, closed)) ++n;
        const vks::Spline spline(random_points(static_cast<std::uint32_t>(100 + n), n),
                                 {basis, 0.5, closed});
        const vks::GatherRule rule = vks::gather_rule(basis);
        const auto source = spline.gather_source();
        ASSERT_EQ(source.size(), basis == BasisType::Natural ? 2 * n : n);
        for (std::size_t k = 0; k < spline.segment_count(); ++k) {
          const Segment g = spline.geometry(k);
          for (std::size_t r = 0; r < 4; ++r) {
            const std::size_t index = (rule.stride * k + rule.offsets[r]) % source.size();
            EXPECT_EQ(g[r], source[index])
                << vks::basis_name(basis) << (closed ? " closed" : " open") << " n=" << n << " seg "
                << k << " row " << r;
          }
          const auto pts = spline.points();
          if (basis == BasisType::Hermite) {
            EXPECT_EQ(g[0], pts[(2 * k) % n]);
            EXPECT_EQ(g[1], pts[(2 * k + 2) % n]);
            EXPECT_EQ(g[2], pts[(2 * k + 1) % n]);
            EXPECT_EQ(g[3], pts[(2 * k + 3) % n]);
          } else if (basis == BasisType::Natural) {
            const auto d = spline.natural_tangents();
            EXPECT_EQ(g[0], pts[k]);
            EXPECT_EQ(g[1], pts[(k + 1) % n]);
            EXPECT_EQ(g[2], d[k]);
            EXPECT_EQ(g[3], d[(k + 1) % n]);
          } else {
            const std::size_t stride = basis == BasisType::Bezier ? 3 : 1;
            for (std::size_t r = 0; r < 4; ++r) EXPECT_EQ(g[r], pts[(stride * k + r) % n]);
          }
        }
        if (basis != BasisType::Natural) {
          EXPECT_TRUE(spline.natural_tangents().empty());
        }
      }
    }
  }
}

}  // namespace vks::test
