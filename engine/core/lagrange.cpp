#include "vkspline/core/lagrange.hpp"

#include <cmath>
#include <vector>

namespace vks {

Vec3 lagrange_interpolate(std::span<const Vec3> points, double t) {
  const std::size_t n = points.size();
  // Barycentric weights for equispaced nodes: w_j = (-1)^j C(n-1, j).
  double binom = 1.0;
  Vec3 numerator(0.0);
  double denominator = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const double diff = t - static_cast<double>(j);
    if (diff == 0.0) return points[j];
    const double w = ((j % 2) ? -binom : binom) / diff;
    numerator += w * points[j];
    denominator += w;
    binom = binom * static_cast<double>(n - 1 - j) / static_cast<double>(j + 1);
  }
  return numerator / denominator;
}

}  // namespace vks
