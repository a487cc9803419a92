// A curve's control points, uploaded once into device-local memory and reused by every
// evaluation (any sample count, tension, basis or closed flag).
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "vkspline/core/vec.hpp"
#include "vkspline/gpu/buffer.hpp"

namespace vks::gpu {

class Context;

class ResidentCurve {
 public:
  // Converts the points to float32 and uploads them as vec4 (xyz, w = 0; 16 bytes a point,
  // the std430 stride of vec4[]) with upload_device_local: one device-local buffer, a
  // temporary staging buffer, one submission and wait per 64 MiB (4 M points), counted in
  // Context::bytes_uploaded(). Throws SplineError for an empty list or a coordinate that is
  // not finite in float32, Error(LimitExceeded) when the buffer would exceed the device's
  // maxStorageBufferRange (8.4 M points on lavapipe), and VulkanError.
  ResidentCurve(Context& context, std::span<const Vec3> points);

  Context& context() const { return *context_; }
  std::size_t point_count() const { return point_count_; }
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
  Buffer points_;
  std::uint64_t uploaded_bytes_ = 0;
  mutable NaturalCache natural_;  // derived data, a cache: filled by const evaluations
};

}  // namespace vks::gpu
