// Exact changes of basis between uniform cubic forms of one segment.
//
// A segment is the same cubic in every form: p(u) = U . B . G = U . Mbez . Z = U . C, with
// U = [u^3 u^2 u 1], Z its Bezier control points and C = B . G its power-basis coefficients
// (a, b, c, d) of a u^3 + b u^2 + c u + d.
#pragma once

#include <glm/mat4x4.hpp>
#include <optional>

#include "vkspline/core/reference.hpp"
#include "vkspline/core/vec.hpp"

namespace vks {

// M . G as rows: row i of the result is sum_j M_ij G_j.
Segment apply_rows(const glm::dmat4& m, const Segment& g);

// Power-basis coefficients (a, b, c, d) of the segment with basis B and geometry G.
Segment to_power(const glm::dmat4& basis, const Segment& geometry);
// Bezier control points of the segment with basis B and geometry G: Mbez^-1 . B . G.
Segment to_bezier(const glm::dmat4& basis, const Segment& geometry);
// The geometry G, in the target basis, of the cubic with the given Bezier points:
// B^-1 . Mbez . Z. nullopt when B is singular (Catmull-Rom with tension 0 cannot express
// every cubic).
std::optional<Segment> from_bezier(const glm::dmat4& basis, const Segment& bezier);
// The inverse of to_power (always exists: every basis matrix here maps onto the same cubics
// when it is invertible); nullopt when B is singular.
std::optional<Segment> from_power(const glm::dmat4& basis, const Segment& power);

// The basis-matrix product evaluated in double: position and derivatives of U . B . G.
// This is the formula the GPU evaluates (in float); the reference evaluator does not use it.
CurvePoint evaluate_matrix_form(const glm::dmat4& basis, const Segment& geometry, double u);

}  // namespace vks
