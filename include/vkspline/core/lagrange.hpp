// Global Lagrange interpolation through all control points: the counter-example.
//
// One polynomial of degree n-1 through n points at the uniform nodes t = 0, 1, ..., n-1.
// It interpolates, but every point moves the whole curve and it oscillates wildly near the
// ends as n grows (Runge's phenomenon); the piecewise cubics avoid both. Here only for
// comparison in tests and plots.
#pragma once

#include <span>

#include "vkspline/core/vec.hpp"

namespace vks {

// The interpolating polynomial at t in [0, n-1], by the barycentric formula (stable for any
// t; exact at the nodes). points must be non-empty.
Vec3 lagrange_interpolate(std::span<const Vec3> points, double t);

}  // namespace vks
