// An exclusive prefix sum of uint32 values on the GPU (shaders/scan_blocks.comp,
// shaders/scan_add.comp), in place, for any count a storage buffer holds.
//
// Multi-level: every workgroup scans one block of VKS_SCAN_BLOCK (256) values and writes the
// block's sum; the sums are scanned the same way (recursively, until one block holds them
// all); then each level adds the scanned sums back. Every step is its own dispatch with a
// barrier after it, so no workgroup ever waits for another: the scan needs no forward-progress
// guarantee (lavapipe and many GPUs give none; a single-pass scan with decoupled look-back
// would spin forever there). Sums saturate at VKS_SCAN_SATURATED instead of wrapping.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "gpu/pipeline.hpp"
#include "vkspline/gpu/buffer.hpp"

namespace vks::gpu {

class Context;

class ExclusiveScan {
 public:
  explicit ExclusiveScan(Context& context);
  ~ExclusiveScan();
  ExclusiveScan(const ExclusiveScan&) = delete;
  ExclusiveScan& operator=(const ExclusiveScan&) = delete;

  // What one recorded scan uses until its command buffer has completed: the block-sum
  // buffers of each level, their descriptor sets, and the total. Keep it alive until then.
  class Recording {
   public:
    // One uint: the sum of all values (VKS_SCAN_SATURATED on overflow), in host-visible
    // memory; readable by later compute shaders and, after the submission completed, by the
    // host (read_total).
    VkBuffer total_buffer() const { return total_.get(); }
    std::uint32_t read_total() const;
    std::uint32_t levels() const { return static_cast<std::uint32_t>(sums_.size()); }

   private:
    friend class ExclusiveScan;
    explicit Recording(Context& context, std::uint32_t sets);
    std::unique_ptr<DescriptorPool> descriptors_;
    std::vector<Buffer> sums_;  // level j's block sums (the last one is total_)
    Buffer total_;
  };

  // Records the in-place exclusive scan of data[0, count) into `commands`. Before: the caller
  // makes the values visible to compute-shader reads and writes. After: the recorded barrier
  // makes data and the total visible to later compute-shader reads and writes, indirect
  // reads and host reads. count 0 is allowed (the total is 0). Throws std::length_error when
  // count exceeds what one storage buffer of uints holds on this device.
  std::unique_ptr<Recording> record(VkCommandBuffer commands, VkBuffer data,
                                    std::uint64_t count) const;

  // The most values one scan takes: maxStorageBufferRange / 4 (and below 2^32).
  std::uint64_t max_count() const { return max_count_; }

 private:
  Context* context_;
  ComputePipeline blocks_;
  ComputePipeline add_;
  std::uint64_t max_count_ = 0;
  std::uint32_t max_groups_ = 0;
};

}  // namespace vks::gpu
