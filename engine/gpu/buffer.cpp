#include "vkspline/gpu/buffer.hpp"

#include <algorithm>
#include <cstring>
#include <utility>

#include "gpu/commands.hpp"
#include "gpu/detail/vulkan_functions.hpp"
#include "vkspline/gpu/context.hpp"
#include "vkspline/gpu/error.hpp"

namespace vks::gpu {

Buffer::Buffer(Context& context, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUse use)
    : device_(context.device()), size_(size) {
  VkBufferCreateInfo create{};
  create.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
  create.size = size;
  create.usage = usage;
  create.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  buffer_ = VKS_CREATE(UniqueBuffer, vkCreateBuffer, device_, create);

  VkMemoryPropertyFlags flags = 0;
  memory_ = bind_own_memory(context, buffer_.get(), use, &flags);
  coherent_ = (flags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT) != 0;
  if (use != MemoryUse::DeviceLocal) {
    void* mapped = nullptr;
    VKS_CHECK(vkMapMemory(device_, memory_.get(), 0, VK_WHOLE_SIZE, 0, &mapped));
    mapped_ = static_cast<std::byte*>(mapped);
  }
}

Buffer& Buffer::operator=(Buffer&& other) noexcept {
  if (this != &other) {
    buffer_.reset();
    device_ = other.device_;
    memory_ = std::move(other.memory_);
    buffer_ = std::move(other.buffer_);
    size_ = std::exchange(other.size_, 0);
    mapped_ = std::exchange(other.mapped_, nullptr);
    coherent_ = other.coherent_;
  }
  return *this;
}

void Buffer::flush_host_writes() const {
  if (coherent_ || mapped_ == nullptr) return;
  VkMappedMemoryRange range{};
  range.sType = VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE;
  range.memory = memory_.get();
  range.size = VK_WHOLE_SIZE;
  VKS_CHECK(vkFlushMappedMemoryRanges(device_, 1, &range));
}

void Buffer::invalidate_for_host_reads() const {
  if (coherent_ || mapped_ == nullptr) return;
  VkMappedMemoryRange range{};
  range.sType = VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE;
  range.memory = memory_.get();
  range.size = VK_WHOLE_SIZE;
  VKS_CHECK(vkInvalidateMappedMemoryRanges(device_, 1, &range));
}

Buffer upload_device_local(Context& context, std::span<const std::byte> bytes,
                           VkBufferUsageFlags usage) {
  constexpr VkDeviceSize kStagingBytes = VkDeviceSize{64} << 20;
  const VkDeviceSize size = std::max<VkDeviceSize>(bytes.size(), 16);
  Buffer device(context, size, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUse::DeviceLocal);
  const VkDeviceSize staging_size = std::min<VkDeviceSize>(size, kStagingBytes);
  Buffer staging(context, staging_size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUse::Upload);

  for (VkDeviceSize offset = 0; offset < bytes.size(); offset += staging_size) {
    const VkDeviceSize piece = std::min<VkDeviceSize>(staging_size, bytes.size() - offset);
    std::memcpy(staging.mapped(), bytes.data() + offset, piece);
    staging.flush_host_writes();
    // The submission makes the host writes available to the transfer; the barrier makes the
    // copy visible to every later compute-shader read of the buffer.
    context.submit_and_wait([&](VkCommandBuffer commands) {
      const VkBufferCopy copy{0, offset, piece};
      vkCmdCopyBuffer(commands, staging.get(), device.get(), 1, &copy);
      memory_barrier(commands, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                     VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
    });
    context.count_upload(piece);
  }
  return device;
}

void read_device_buffer(Context& context, VkBuffer buffer, void* out, VkDeviceSize bytes,
                        VkPipelineStageFlags src_stage, VkAccessFlags src_access) {
  if (bytes == 0) return;
  const Buffer readback(context, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUse::Readback);
  context.submit_and_wait([&](VkCommandBuffer cb) {
    memory_barrier(cb, src_stage, src_access, VK_PIPELINE_STAGE_TRANSFER_BIT,
                   VK_ACCESS_TRANSFER_READ_BIT);
    const VkBufferCopy copy{0, 0, bytes};
    vkCmdCopyBuffer(cb, buffer, readback.get(), 1, &copy);
    memory_barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                   VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
  });
  readback.invalidate_for_host_reads();
  std::memcpy(out, readback.mapped(), bytes);
}

}  // namespace vks::gpu
