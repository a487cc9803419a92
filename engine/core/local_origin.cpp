#include "vkspline/core/local_origin.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vks {

PointRoles point_roles(BasisType basis) {
  return basis == BasisType::Hermite ? PointRoles::HermitePairs : PointRoles::Positions;
}

Vec3 local_origin(std::span<const Vec3> points, PointRoles roles) {
  const std::size_t step = roles == PointRoles::HermitePairs ? 2 : 1;
  Vec3 lo(std::numeric_limits<double>::infinity());
  Vec3 hi(-std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < points.size(); i += step) {
    lo = glm::min(lo, points[i]);
    hi = glm::max(hi, points[i]);
  }
  const Vec3 size = hi - lo;
  const double extent = std::max({size.x, size.y, size.z});
  const double reach = std::max({std::abs(lo.x), std::abs(lo.y), std::abs(lo.z), std::abs(hi.x),
                                 std::abs(hi.y), std::abs(hi.z)});
  // Also no points, or a coordinate that is not finite (the upload refuses those).
  if (!(reach > 4.0 * extent) || !std::isfinite(reach)) return Vec3(0.0);
  const Vec3 centre = lo + 0.5 * size;
  if (extent == 0.0) return lo;  // one position, repeated: it is its own origin
  int exponent = 0;
  std::frexp(extent, &exponent);  // extent = f 2^exponent, f in [0.5, 1): 2^exponent >= extent
  const double s = std::ldexp(1.0, exponent);
  return Vec3(s * std::round(centre.x / s), s * std::round(centre.y / s),
              s * std::round(centre.z / s));
}

glm::dmat4 relative_to_origin(const glm::dmat4& view_projection, const Vec3& origin) {
  // At the world origin the caller's matrix itself, untouched (not even 0 x inf).
  if (origin == Vec3(0.0)) return view_projection;
  glm::dmat4 out = view_projection;
  out[3] = view_projection * glm::dvec4(origin, 1.0);
  return out;
}

}  // namespace vks
