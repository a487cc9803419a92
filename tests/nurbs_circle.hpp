// The standard 9-point NURBS circle the tests measure against closed forms: degree 2, the
// corners and edge midpoints of the square about the circle, weights 1 and sqrt(1/2)
// alternating, knots 0 0 0 1 1 2 2 3 3 4 4 4 (Piegl and Tiller, The NURBS Book, 7.3): radius
// r about `centre`, in the plane z = centre.z, from (centre.x + r, centre.y) round to it again.
#pragma once

#include <cmath>
#include <vector>

#include "vkspline/core/nurbs.hpp"
#include "vkspline/core/vec.hpp"

namespace vks::test {

inline NurbsCurve nurbs_circle(const Vec3& centre, double r) {
  const double s = std::sqrt(0.5);
  const double xs[9][2] = {{1, 0},   {1, 1},  {0, 1},  {-1, 1}, {-1, 0},
                           {-1, -1}, {0, -1}, {1, -1}, {1, 0}};
  std::vector<Vec3> points;
  std::vector<double> weights;
  for (int i = 0; i < 9; ++i) {
    points.push_back(centre + r * Vec3(xs[i][0], xs[i][1], 0.0));
    weights.push_back(i % 2 == 0 ? 1.0 : s);
  }
  return NurbsCurve(2, points, weights, {0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4});
}

}  // namespace vks::test
