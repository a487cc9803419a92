// The scalar and vector types of the core: everything on the CPU side is double.
#pragma once

#include <array>
#include <glm/vec3.hpp>

namespace vks {

using Vec3 = glm::dvec3;

// Four control vectors of one cubic segment. Depending on context they are the rows of the
// basis-matrix geometry G, a segment's Bezier control points, or its power-basis
// coefficients (a, b, c, d) of p(u) = a u^3 + b u^2 + c u + d.
using Segment = std::array<Vec3, 4>;

}  // namespace vks
