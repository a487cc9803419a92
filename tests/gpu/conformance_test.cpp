// gpu_matches_reference_within_bound: for every basis, open and closed, seeded random
// control points of many shapes and sizes, every GPU sample against its own derived float32
// bound (error_bound.hpp) around the double reference.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "compare.hpp"
#include "gpu_fixture.hpp"
#include "vkspline/core/basis.hpp"

namespace vks::gpu_test {
namespace {

enum class Shape { Uniform, Collinear, Repeated, Clustered };
constexpr Shape kShapes[] = {Shape::Uniform, Shape::Collinear, Shape::Repeated, Shape::Clustered};
constexpr double kExtents[] = {1e-3, 1.0, 1e3, 1e6};

const char* shape_name(Shape shape) {
  switch (shape) {
    case Shape::Uniform:
      return "uniform";
    case Shape::Collinear:
      return "collinear";
    case Shape::Repeated:
      return "repeated";
    case Shape::Clustered:
      return "clustered";
  }
  return "?";
}

// n points of the given shape within [-extent, extent]^3 (plus an offset for clusters, so
// the small spread sits on large coordinates: the hard case for float).
std::vector<Vec3> make_points(Shape shape, std::size_t n, double extent, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto random_vec = [&] { return Vec3(unit(rng), unit(rng), unit(rng)); };
  std::vector<Vec3> points;
  points.reserve(n);
  switch (shape) {
    case Shape::Uniform:
      for (std::size_t i = 0; i < n; ++i) points.push_back(extent * random_vec());
      break;
    case Shape::Collinear: {
      const Vec3 origin = extent * random_vec();
      const Vec3 direction = random_vec();
      for (std::size_t i = 0; i < n; ++i) points.push_back(origin + extent * unit(rng) * direction);
      break;
    }
    case Shape::Repeated:
      while (points.size() < n) {
        const Vec3 p = extent * random_vec();
        const std::size_t copies = 1 + rng() % 3;  // runs of 1 to 3 equal points
        for (std::size_t c = 0; c < copies && points.size() < n; ++c) points.push_back(p);
      }
      break;
    case Shape::Clustered: {
      std::vector<Vec3> centres;
      for (int c = 0; c < 3; ++c) centres.push_back(extent * random_vec());
      for (std::size_t i = 0; i < n; ++i) {
        points.push_back(centres[(i / 8) % centres.size()] + 1e-4 * extent * random_vec());
      }
      break;
    }
  }
  return points;
}

// The smallest count >= n that the basis accepts.
std::size_t valid_count(BasisType basis, std::size_t n, bool closed) {
  n = std::max(n, min_points(basis, closed));
  while (point_count_error(basis, n, closed)) ++n;
  return n;
}

struct BasisCase {
  BasisType basis;
  bool closed;
};

// gtest prints parameters in failure lines: name them instead of dumping bytes.
void PrintTo(const BasisCase& c, std::ostream* out) {
  *out << basis_name(c.basis) << (c.closed ? " closed" : " open");
}

std::string case_name(const ::testing::TestParamInfo<BasisCase>& info) {
  std::string name(basis_name(info.param.basis));
  for (char& c : name) {
    if (c == '-') c = '_';
  }
  return name + (info.param.closed ? "_closed" : "_open");
}

class Conformance : public GpuTest, public ::testing::WithParamInterface<BasisCase> {};

TEST_P(Conformance, gpu_matches_reference_within_bound) {
  const BasisCase param = GetParam();
  // Point counts from the minimum up; sample counts cover 1, runs shorter and longer than one
  // invocation's 16, and a non-power of two whose 1/N is inexact.
  const std::size_t counts[] = {0, 1, 5, 17, 64, 333, 1000, 2500};
  const std::uint32_t sample_counts[] = {1, 3, 16, 37, 128, 7, 64, 10};
  const double tensions[] = {0.5, 0.25, 1.0, 0.7};
  Accuracy total;
  std::uint64_t seed = 1000 * static_cast<std::uint64_t>(param.basis) + (param.closed ? 500 : 0);
  std::size_t index = 0;
  for (Shape shape : kShapes) {
    for (double extent : kExtents) {
      for (int repeat = 0; repeat < 2; ++repeat, ++index, ++seed) {
        const std::size_t n = valid_count(
            param.basis,
            min_points(param.basis, param.closed) + counts[(index * 3) % std::size(counts)],
            param.closed);
        const std::uint32_t samples = sample_counts[(index * 5 + 1) % std::size(sample_counts)];
        CurveSpec spec{param.basis, tensions[index % std::size(tensions)], param.closed};
        const auto points = make_points(shape, n, extent, seed);
        const std::string label = std::string(basis_name(param.basis)) +
                                  (param.closed ? " closed " : " open ") + shape_name(shape) +
                                  " extent " + std::to_string(extent) + " n " + std::to_string(n) +
                                  " N " + std::to_string(samples) + " seed " + std::to_string(seed);
        const Accuracy accuracy =
            compare_with_reference(context(), evaluator(), points, spec, samples, label);
        EXPECT_EQ(accuracy.violations, 0u) << accuracy.first_violation;
        total.merge(accuracy);
      }
    }
  }
  // One large curve: 1e5 points (the natural solve's windows and the chunking at scale).
  {
    const std::size_t n = valid_count(param.basis, 100000, param.closed);
    const auto points = make_points(Shape::Uniform, n, 1e3, seed + 77);
    const CurveSpec spec{param.basis, 0.5, param.closed};
    const Accuracy accuracy = compare_with_reference(context(), evaluator(), points, spec, 4,
                                                     "large n " + std::to_string(n));
    EXPECT_EQ(accuracy.violations, 0u) << accuracy.first_violation;
    total.merge(accuracy);
  }
  const std::string line = std::string(basis_name(param.basis)) +
                           (param.closed ? " closed: " : " open: ") + total.summary();
  std::cout << "[ accuracy ] " << line << "\n";
  RecordProperty("accuracy", line);
}

// Every basis of kAllBases, open then closed: a new basis is tested without an edit here.
std::vector<BasisCase> all_basis_cases() {
  std::vector<BasisCase> cases;
  for (BasisType basis : kAllBases) {
    for (bool closed : {false, true}) cases.push_back({basis, closed});
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(AllBases, Conformance, ::testing::ValuesIn(all_basis_cases()), case_name);

}  // namespace
}  // namespace vks::gpu_test
