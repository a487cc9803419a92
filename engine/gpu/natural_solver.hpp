// The natural spline's tangent solve on the GPU (shaders/natural_tangents.comp).
#pragma once

#include <vulkan/vulkan.h>

#include "gpu/pipeline.hpp"
#include "vkspline/gpu/buffer.hpp"

namespace vks::gpu {

class Context;
class ResidentCurve;

class NaturalSolver {
 public:
  // Builds the pipeline and uploads the reciprocal-pivot tables (1.3 KB, once).
  explicit NaturalSolver(Context& context);

  // Makes `curve`'s Natural gather source (p0, D0, p1, D1, ...) current for `closed`:
  // records the solve into `commands` unless the cached tangents already match, followed by
  // a barrier that makes them visible to later compute-shader reads. Returns the source
  // buffer. Throws std::length_error when 2n vec4 exceed maxStorageBufferRange.
  VkBuffer prepare(VkCommandBuffer commands, const ResidentCurve& curve, bool closed,
                   DescriptorPool& descriptors);

 private:
  Context* context_;
  ComputePipeline pipeline_;
  Buffer pivots_;
};

}  // namespace vks::gpu
