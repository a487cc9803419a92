#include "vkspline/gpu/resident_curve.hpp"

#include <cmath>
#include <glm/vec4.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "gpu/detail/stage.hpp"
#include "vkspline/core/error.hpp"
#include "vkspline/gpu/context.hpp"

namespace vks::gpu {

ResidentCurve::ResidentCurve(Context& context, std::span<const Vec3> points,
                             const ResidentOptions& options)
    : context_(&context), point_count_(points.size()), roles_(options.roles) {
  const detail::Stage stage("uploading control points");
  if (points.empty()) throw SplineError("a resident curve needs at least one control point");
  const VkDeviceSize bytes = points.size() * sizeof(glm::vec4);
  if (bytes > context.limits().maxStorageBufferRange) {
    throw_limit(std::to_string(points.size()) + " control points need " + std::to_string(bytes) +
                " bytes, more than this device's maxStorageBufferRange of " +
                std::to_string(context.limits().maxStorageBufferRange) +
                ": split the curve into several (the vkspline tool splits uniform cubics "
                "other than natural splines itself), or evaluate it on the CPU");
  }
  origin_ = options.origin ? *options.origin : local_origin(points, roles_);
  if (!std::isfinite(origin_.x) || !std::isfinite(origin_.y) || !std::isfinite(origin_.z)) {
    throw SplineError("the local origin of a resident curve must be finite");
  }
  const std::size_t step = roles_ == PointRoles::HermitePairs ? 2 : 1;
  std::vector<glm::vec4> packed(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3 local = i % step == 0 ? points[i] - origin_ : points[i];
    packed[i] = glm::vec4(glm::vec3(local), 0.0f);
    if (!std::isfinite(packed[i].x) || !std::isfinite(packed[i].y) || !std::isfinite(packed[i].z)) {
      throw SplineError("control point " + std::to_string(i) +
                        " has a coordinate that is not a finite float32" +
                        (origin_ == Vec3(0.0) ? std::string() : " relative to the curve's origin"));
    }
  }
  points_ = upload_device_local(context, std::as_bytes(std::span(packed)),
                                VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  uploaded_bytes_ = bytes;
}

}  // namespace vks::gpu
