// The local origin the GPU passes evaluate a curve relative to, so that a curve far from the
// world origin (georeferenced, a large world) keeps the float32 precision it has at it.
//
// A float32 coordinate near 1e6 is only good to 1/16: a curve moved that far and evaluated in
// float loses five orders of magnitude of precision although its shape is the same. The GPU
// therefore holds every position as p - o, in float32, for one origin o per curve, and hands
// its results back relative to o: the consumer adds o in double (the CLI does), or folds it
// into its vertex transform (relative_to_origin below, computed in double and rounded once).
// The error bound is then stated in terms of |p - o|, the curve's own extent, not |p|
// (docs/GPU_ERROR_BOUND.md).
#pragma once

#include <glm/mat4x4.hpp>
#include <span>

#include "vkspline/core/basis.hpp"
#include "vkspline/core/vec.hpp"

namespace vks {

// Which entries of a control-point list are positions, moved to the local origin, and which
// are vectors, which a translation leaves alone.
enum class PointRoles {
  Positions,     // every entry (every basis but Hermite; NURBS; Catmull-Rom pieces)
  HermitePairs,  // p0, t0, p1, t1, ...: positions at even indices, tangents at odd ones
};

// The roles a basis reads its list with: HermitePairs for Hermite, Positions otherwise.
PointRoles point_roles(BasisType basis);

// The origin for `points` (their positions, as `roles` says):
// - (0, 0, 0) when the positions already lie near the world origin: every coordinate within
//   four times the extent E (the largest side of their bounding box). The curve is evaluated
//   as it is, and results are bit for bit those of a plain float32 upload.
// - otherwise the bounding box's centre rounded to a multiple of s, the power of two at or
//   above E (the position itself when E = 0). Then |p - o| < 1.5 E in every coordinate, and
//   p - o, computed in double, is exact where |p| > 1.5 E (o is a multiple of s >= E) and
//   otherwise off by at most 2^-53 s: the float32 rounding of the upload is the one that
//   counts, as at the origin.
// Non-finite coordinates are left to the caller's checks: they give the zero origin.
Vec3 local_origin(std::span<const Vec3> points, PointRoles roles = PointRoles::Positions);

// VP . translate(origin), in double: the matrix that takes positions relative to `origin` to
// clip space as `view_projection` takes world positions; `view_projection` itself for the
// zero origin. Round it to float only afterwards:
// then the translation's large terms cancel in double, not in the shader's float.
glm::dmat4 relative_to_origin(const glm::dmat4& view_projection, const Vec3& origin);

}  // namespace vks
