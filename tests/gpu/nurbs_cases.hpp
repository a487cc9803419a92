// The NURBS curves the GPU pieces tests sweep: degree, knot vector kind (clamped, unclamped,
// non-uniform with repeated interior knots clamped at 1000, periodic) and weights (1, 0.5..2,
// 1e-3..1e3), drawn from a seed with float32-exact coordinates, so that the question is the
// GPU's arithmetic, not the input rounding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <random>
#include <string>

#include "vkspline/core/nurbs.hpp"

namespace vks::gpu_test {

enum class Knots { Clamped, Unclamped, NonUniform, Periodic };
enum class Weights { One, Mild, Extreme };

const char* knots_name(Knots k);
const char* weights_name(Weights w);

// Random float32 values (exact in both precisions, so input rounding is not the question).
double random_float(std::mt19937_64& rng, double lo, double hi);

struct NurbsCase {
  NurbsCurve curve;
  bool closed;
  std::string label;
};

NurbsCase make_case(int degree, Knots kind, Weights weights, std::size_t n, std::uint64_t seed);

}  // namespace vks::gpu_test
