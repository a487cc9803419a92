// A curve's control points, uploaded once into device-local memory and reused by every
// evaluation (any sample count, tension, basis or closed flag).
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "vkspline/core/local_origin.hpp"
#include "vkspline/core/vec.hpp"
#include "vkspline/gpu/buffer.hpp"

namespace vks::gpu {

class Context;

// How a list is held on the GPU: which entries are positions (moved to the origin) and the
// origin itself.
struct ResidentOptions {
  // Hermite lists interleave tangents, which a translation leaves alone: point_roles(basis).
  PointRoles roles = PointRoles::Positions;
  // nullopt: vks::local_origin(points, roles), zero for a curve near the world origin. An
  // application that draws several curves in one frame of reference may pass its own.
  std::optional<Vec3> origin;
};

class ResidentCurve {
 public:
  // Uploads the points relative to the origin: each position as p - origin() (computed in
  // double), each vector entry as it is, converted to float32 and stored as vec4 (xyz, w = 0;
  // 16 bytes a point, the std430 stride of vec4[]) with upload_device_local: one device-local
  // buffer, a temporary staging buffer, one submission and wait per 64 MiB (4 M points),
  // counted in Context::bytes_uploaded(). Every pass's positions come back relative to
  // origin() (core/local_origin.hpp). Throws SplineError for an empty list, a coordinate that
  // is not finite or a stored value that is not finite in float32, Error(LimitExceeded) when
  // the buffer would exceed the device's maxStorageBufferRange (8.4 M points on lavapipe),
  // and VulkanError.
  explicit ResidentCurve(Context& context, std::span<const Vec3> points,
                         const ResidentOptions& options = {});

  Context& context() const { return *context_; }
  std::size_t point_count() const { return point_count_; }
  // The positions are stored relative to it; the passes' positions are relative to it.
  const Vec3& origin() const { return origin_; }
  PointRoles roles() const { return roles_; }
  VkBuffer points_buffer() const { return points_.get(); }
  // Control-point bytes this curve copied to the device: once, at construction.
  std::uint64_t uploaded_bytes() const { return uploaded_bytes_; }

  // Natural's gather source (p0, D0, p1, D1, ... as vec4), written on the GPU by
  // NaturalSolver from points_buffer() and kept while the closed flag stays the same: a
  // device-local buffer of 32 bytes a point, allocated by the first pass that evaluates the
  // curve as Natural. The passes fill it; an application has no need to touch it.
  struct NaturalCache {
    Buffer source;
    std::optional<bool> closed;  // the flag the tangents were solved for; nullopt: none
  };
  NaturalCache& natural_cache() const { return natural_; }

 private:
  Context* context_;
  std::size_t point_count_ = 0;
  Vec3 origin_{0.0};
  PointRoles roles_ = PointRoles::Positions;
  Buffer points_;
  std::uint64_t uploaded_bytes_ = 0;
  mutable NaturalCache natural_;  // derived data, a cache: filled by const evaluations
};

}  // namespace vks::gpu
