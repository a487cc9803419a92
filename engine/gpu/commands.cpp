#include "gpu/commands.hpp"

#include <cstdint>
#include <limits>
#include <utility>

#include "gpu/detail/vulkan_functions.hpp"
#include "vkspline/gpu/context.hpp"
#include "vkspline/gpu/error.hpp"

namespace vks::gpu {

UniqueFence make_fence(VkDevice device, bool signalled) {
  VkFenceCreateInfo create{};
  create.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
  create.flags = signalled ? VkFenceCreateFlags{VK_FENCE_CREATE_SIGNALED_BIT} : 0;
  return VKS_CREATE(UniqueFence, vkCreateFence, device, create);
}

UniqueSemaphore make_semaphore(VkDevice device) {
  VkSemaphoreCreateInfo create{};
  create.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO;
  return VKS_CREATE(UniqueSemaphore, vkCreateSemaphore, device, create);
}

CommandBuffer::CommandBuffer(Context& context) : context_(&context) {
  VkCommandBufferAllocateInfo allocate{};
  allocate.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
  allocate.commandPool = context.command_pool();
  allocate.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  allocate.commandBufferCount = 1;
  VKS_CHECK(vkAllocateCommandBuffers(context.device(), &allocate, &buffer_));
  try {
    fence_ = make_fence(context.device());
  } catch (...) {
    vkFreeCommandBuffers(context.device(), context.command_pool(), 1, &buffer_);
    throw;
  }
}

CommandBuffer::CommandBuffer(CommandBuffer&& other) noexcept
    : context_(other.context_),
      buffer_(std::exchange(other.buffer_, VK_NULL_HANDLE)),
      fence_(std::move(other.fence_)),
      pending_(std::exchange(other.pending_, false)) {}

CommandBuffer::~CommandBuffer() {
  if (buffer_ == VK_NULL_HANDLE) return;
  if (pending_) {
    // A destructor cannot throw; a lost device makes the wait return at once anyway.
    VkFence fence = fence_.get();
    vkWaitForFences(context_->device(), 1, &fence, VK_TRUE,
                    std::numeric_limits<std::uint64_t>::max());
  }
  vkFreeCommandBuffers(context_->device(), context_->command_pool(), 1, &buffer_);
}

void CommandBuffer::begin() {
  wait();
  VKS_CHECK(vkResetCommandBuffer(buffer_, 0));
  VkCommandBufferBeginInfo begin{};
  begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VKS_CHECK(vkBeginCommandBuffer(buffer_, &begin));
}

void CommandBuffer::submit() {
  VKS_CHECK(vkEndCommandBuffer(buffer_));
  VkFence fence = fence_.get();
  VKS_CHECK(vkResetFences(context_->device(), 1, &fence));
  VkSubmitInfo submit{};
  submit.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &buffer_;
  VKS_CHECK(vkQueueSubmit(context_->queue(), 1, &submit, fence));
  pending_ = true;
}

void CommandBuffer::wait() {
  if (!pending_) return;
  VkFence fence = fence_.get();
  VKS_CHECK(vkWaitForFences(context_->device(), 1, &fence, VK_TRUE,
                            std::numeric_limits<std::uint64_t>::max()));
  pending_ = false;
}

void memory_barrier(VkCommandBuffer commands, VkPipelineStageFlags src_stage,
                    VkAccessFlags src_access, VkPipelineStageFlags dst_stage,
                    VkAccessFlags dst_access) {
  VkMemoryBarrier barrier{};
  barrier.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
  barrier.srcAccessMask = src_access;
  barrier.dstAccessMask = dst_access;
  vkCmdPipelineBarrier(commands, src_stage, dst_stage, 0, 1, &barrier, 0, nullptr, 0, nullptr);
}

void compute_barrier(VkCommandBuffer commands) {
  memory_barrier(commands, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                 VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                 VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
}

void before_writing_target(VkCommandBuffer commands, bool draws) {
  VkPipelineStageFlags stages = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
  if (draws) stages |= VK_PIPELINE_STAGE_VERTEX_INPUT_BIT | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT;
  memory_barrier(commands, stages, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                 VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
}

void make_visible_to_draws(VkCommandBuffer commands, bool draws) {
  VkPipelineStageFlags stages =
      VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
  VkAccessFlags access = VK_ACCESS_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_SHADER_READ_BIT;
  if (draws) {
    stages |= VK_PIPELINE_STAGE_VERTEX_INPUT_BIT | VK_PIPELINE_STAGE_VERTEX_SHADER_BIT;
    access |= VK_ACCESS_VERTEX_ATTRIBUTE_READ_BIT;
  }
  memory_barrier(commands, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT, stages,
                 access);
}

}  // namespace vks::gpu
