// A buffer with its own memory, and the staged upload of host data into device-local memory.
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <span>

#include "vkspline/gpu/memory.hpp"
#include "vkspline/gpu/unique.hpp"

namespace vks::gpu {

class Context;

class Buffer {
 public:
  Buffer() = default;
  // One VkBuffer and one dedicated allocation (memory.hpp). Host-visible uses (Upload,
  // Readback) stay mapped for the buffer's lifetime. Throws VulkanError: OutOfDeviceMemory
  // when the allocation fails, DeviceUnavailable when no memory type suits `use`.
  Buffer(Context& context, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUse use);
  Buffer(Buffer&&) noexcept = default;
  // Destroys the old buffer before freeing its memory, as the destructor does (member-wise
  // assignment would free the memory while the buffer is still bound to it).
  Buffer& operator=(Buffer&& other) noexcept;

  VkBuffer get() const { return buffer_.get(); }
  VkDeviceSize size() const { return size_; }
  std::byte* mapped() const { return mapped_; }
  // Makes host writes visible to the device / device writes visible to the host; no-ops on
  // coherent memory.
  void flush_host_writes() const;
  void invalidate_for_host_reads() const;

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  UniqueMemory memory_;  // declared first: destroyed after the buffer bound to it
  UniqueBuffer buffer_;
  VkDeviceSize size_ = 0;
  std::byte* mapped_ = nullptr;
  bool coherent_ = true;
};

// A device-local buffer holding `bytes` (plus `usage`), filled through a staging buffer in
// pieces of at most 64 MiB and made visible to compute shaders. Adds the bytes to
// Context::bytes_uploaded(). Costs two allocations (the buffer, and a staging buffer of
// min(size, 64 MiB) freed on return) and one submission and wait per 64 MiB piece. Throws
// VulkanError.
Buffer upload_device_local(Context& context, std::span<const std::byte> bytes,
                           VkBufferUsageFlags usage);

// Copies the first `bytes` of the device buffer `buffer` into `out` through a readback buffer
// (a transfer and a wait), after the earlier `src_access` writes of `src_stage` on the queue:
// for tests and tools. Costs a readback buffer of `bytes`, one submission and wait, and a host
// copy. Throws VulkanError.
void read_device_buffer(Context& context, VkBuffer buffer, void* out, VkDeviceSize bytes,
                        VkPipelineStageFlags src_stage = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                        VkAccessFlags src_access = VK_ACCESS_SHADER_WRITE_BIT);

}  // namespace vks::gpu
