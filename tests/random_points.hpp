// Seeded random control points, shared by the CPU and GPU tests so that both draw the same
// curves from the same seed. Header-only: core_tests and gpu_tests both include it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "vkspline/core/vec.hpp"

namespace vks::testing {

// n points uniform in [-extent, extent]^3, drawn from mt19937(seed).
inline std::vector<Vec3> random_points(std::size_t n, double extent, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-extent, extent);
  std::vector<Vec3> points(n);
  for (Vec3& p : points) p = Vec3(d(rng), d(rng), d(rng));
  return points;
}

}  // namespace vks::testing
