// The frame the GPU computes in (core/local_origin.hpp): a curve relative to the origin its
// resident data holds, for the comparisons that rerun the GPU's float32 arithmetic
// (subdivision_mirror.hpp) and so must see the float inputs the GPU saw. Subtracting the
// origin is exact in double for the engine's origins (multiples of a power of two at or
// above the extent), so the local reference is the world reference moved.
#pragma once

#include <span>
#include <utility>
#include <vector>

#include "vkspline/core/local_origin.hpp"
#include "vkspline/core/nurbs.hpp"
#include "vkspline/core/spline.hpp"
#include "vkspline/core/subdivision.hpp"

namespace vks::gpu_test {

// The positions of `points` (as `roles` says) moved by -origin; vectors kept.
inline std::vector<Vec3> local_points(std::span<const Vec3> points, PointRoles roles,
                                      const Vec3& origin) {
  std::vector<Vec3> out(points.begin(), points.end());
  const std::size_t step = roles == PointRoles::HermitePairs ? 2 : 1;
  for (std::size_t i = 0; i < out.size(); i += step) out[i] -= origin;
  return out;
}

inline Spline local_spline(const Spline& spline, const Vec3& origin) {
  if (origin == Vec3(0.0)) return spline;
  return Spline(local_points(spline.points(), point_roles(spline.spec().basis), origin),
                spline.spec());
}

// The homogeneous points (w P - w o, w), as gpu::ResidentPieces::nurbs computes them.
inline NurbsCurve local_nurbs(const NurbsCurve& curve, const Vec3& origin) {
  if (origin == Vec3(0.0)) return curve;
  std::vector<Vec4> points(curve.homogeneous().begin(), curve.homogeneous().end());
  for (Vec4& h : points) h = Vec4(Vec3(h) - h.w * origin, h.w);
  const std::span<const double> knots = curve.knots();
  return NurbsCurve::from_homogeneous(curve.degree(), std::move(points),
                                      std::vector<double>(knots.begin(), knots.end()));
}

// ScreenFlatness's camera as the engine hands it to the passes: relative to the origin.
inline SubdivisionOptions local_options(const SubdivisionOptions& options, const Vec3& origin) {
  SubdivisionOptions out = options;
  out.screen.view_projection = relative_to_origin(options.screen.view_projection, origin);
  return out;
}

// The reverse: the world camera that the engine turns into `options`' camera for a source
// relative to `origin`, for a test whose own computations are in the local frame.
inline SubdivisionOptions world_options(const SubdivisionOptions& options, const Vec3& origin) {
  SubdivisionOptions out = options;
  out.screen.view_projection = relative_to_origin(options.screen.view_projection, -origin);
  return out;
}

}  // namespace vks::gpu_test
