// The buffer a pass gathers G from, made current inside the pass's first command buffer: the
// resident points, the resident pieces, or a Natural curve's interleaved p, D list (solved on
// the GPU unless the curve's cache already holds it for the closed flag). Internal to
// engine/gpu.
#pragma once

#include <vulkan/vulkan.h>

#include "vkspline/gpu/curve_source.hpp"

namespace vks::gpu {

class DescriptorPool;
class NaturalSolver;

class GatherSource {
 public:
  GatherSource(const CurveSource& source, NaturalSolver& natural)
      : source_(&source), natural_(&natural) {}
  // Unless keep() was called, a Natural curve's cached tangents are forgotten: the recorded
  // solve may never have run, so the next pass solves again.
  ~GatherSource();
  GatherSource(const GatherSource&) = delete;
  GatherSource& operator=(const GatherSource&) = delete;

  // Records the tangent solve where one is needed (and a barrier to later compute reads) and
  // returns the gather buffer; later calls return it again without recording anything.
  VkBuffer record(VkCommandBuffer commands, DescriptorPool& descriptors);
  VkBuffer buffer() const { return buffer_; }
  // The work that used the source completed: the cache is valid.
  void keep() { kept_ = true; }

 private:
  const CurveSource* source_;
  NaturalSolver* natural_;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  bool kept_ = false;
};

}  // namespace vks::gpu
