#include "nurbs_cases.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace vks::gpu_test {

const char* knots_name(Knots k) {
  switch (k) {
    case Knots::Clamped:
      return "clamped";
    case Knots::Unclamped:
      return "unclamped";
    case Knots::NonUniform:
      return "non-uniform";
    case Knots::Periodic:
      return "periodic";
  }
  return "?";
}
const char* weights_name(Weights w) {
  switch (w) {
    case Weights::One:
      return "1";
    case Weights::Mild:
      return "0.5..2";
    case Weights::Extreme:
      return "1e-3..1e3";
  }
  return "?";
}

double random_float(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> d(lo, hi);
  return static_cast<double>(static_cast<float>(d(rng)));
}

NurbsCase make_case(int degree, Knots kind, Weights weights, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Vec3> points(n);
  const double offset = random_float(rng, -100.0, 100.0);
  for (Vec3& p : points) {
    p = Vec3(offset + random_float(rng, -10.0, 10.0), random_float(rng, -10.0, 10.0),
             random_float(rng, -10.0, 10.0));
  }
  std::vector<double> w(n, 1.0);
  if (weights == Weights::Mild) {
    for (double& x : w) x = random_float(rng, 0.5, 2.0);
  } else if (weights == Weights::Extreme) {
    for (double& x : w) x = std::pow(10.0, random_float(rng, -3.0, 3.0));
  }
  std::ostringstream label;
  label << "degree " << degree << ", " << knots_name(kind) << " knots, weights "
        << weights_name(weights) << ", seed " << seed;
  switch (kind) {
    case Knots::Clamped:
      return {NurbsCurve(degree, points, w, clamped_knots(degree, n)), false, label.str()};
    case Knots::Unclamped:
      return {NurbsCurve(degree, points, w, uniform_knots(degree, n)), false, label.str()};
    case Knots::NonUniform: {
      // Clamped at 1000 (the two-float knots' case), random spacing, some interior knots of
      // multiplicity up to p.
      std::vector<double> t(static_cast<std::size_t>(degree) + 1, 1000.0);
      while (t.size() < n) {
        const double next = t.back() + random_float(rng, 0.01, 3.0);
        const std::size_t copies = 1 + rng() % static_cast<std::uint64_t>(degree);
        for (std::size_t c = 0; c < copies && t.size() < n; ++c) t.push_back(next);
      }
      const double end = t.back() + random_float(rng, 0.01, 3.0);
      while (t.size() < n + static_cast<std::size_t>(degree) + 1) t.push_back(end);
      return {NurbsCurve(degree, points, w, t), false, label.str()};
    }
    case Knots::Periodic:
      return {make_periodic_nurbs(degree, points, w), true, label.str()};
  }
  throw std::logic_error("unknown knot kind");
}

}  // namespace vks::gpu_test
