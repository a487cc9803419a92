#include "gpu/commands.hpp"

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "gpu/detail/fault_injection.hpp"
#include "gpu/detail/stage.hpp"
#include "gpu/detail/vulkan_functions.hpp"
#include "vkspline/gpu/context.hpp"
#include "vkspline/gpu/error.hpp"

namespace vks::gpu {
namespace {

std::uint64_t timeout_ns(const Context& context) {
  return static_cast<std::uint64_t>(context.fence_timeout().count());
}

// "60000 ms", or "1 ns" below a millisecond.
std::string timeout_text(std::chrono::nanoseconds timeout) {
  if (timeout < std::chrono::milliseconds(1)) return std::to_string(timeout.count()) + " ns";
  return std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(timeout).count()) +
         " ms";
}

// The fence, within the context's timeout (or the fault injected instead).
VkResult wait_within_timeout(const Context& context, VkFence fence,
                             std::optional<detail::InjectedFault>& fault) {
  fault = detail::injected_fault(detail::Fault::FenceWait);
  if (fault) return fault->result;
  return vkWaitForFences(context.device(), 1, &fence, VK_TRUE, timeout_ns(context));
}

// After a failed submission or wait: every submission on the queue complete, or the device
// lost, before the error unwinds the caller's objects (the other slot of a double-buffered
// pass, buffers a pass declared after its command buffer). A lost device returns at once;
// there is no queue wait with a timeout, and a hung GPU holds this one until the driver's
// hang detection reports the device lost.
void settle_queue(const Context& context) noexcept {
  vkQueueWaitIdle(context.queue());
}

}  // namespace

void wait_for_fence(Context& context, VkFence fence) {
  std::optional<detail::InjectedFault> fault;
  const VkResult result = wait_within_timeout(context, fence, fault);
  if (result == VK_SUCCESS) return;
  settle_queue(context);
  std::string details;
  if (result == VK_TIMEOUT) {
    details = "the GPU did not finish within the fence timeout of " +
              timeout_text(context.fence_timeout()) +
              ", which VKSPLINE_FENCE_TIMEOUT_MS sets; the device may be hung";
  }
  if (fault) details += (details.empty() ? "" : "; ") + fault->note;
  detail::throw_call_failed(result, "vkWaitForFences", __FILE__, __LINE__, details);
}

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
    // Unwinding from an error elsewhere while this submission runs. A destructor cannot
    // throw: where the fence does not signal in time, the queue (see settle_queue).
    try {
      std::optional<detail::InjectedFault> fault;
      if (wait_within_timeout(*context_, fence_.get(), fault) != VK_SUCCESS) {
        settle_queue(*context_);
      }
    } catch (...) {  // the injected fault's message could not be made
      settle_queue(*context_);
    }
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
  const std::optional<detail::InjectedFault> fault =
      detail::injected_fault(detail::Fault::Submission);
  const VkResult result =
      fault ? fault->result : vkQueueSubmit(context_->queue(), 1, &submit, fence);
  if (result != VK_SUCCESS) {
    settle_queue(*context_);
    detail::throw_call_failed(result, "vkQueueSubmit", __FILE__, __LINE__,
                              fault ? fault->note : std::string());
  }
  pending_ = true;
}

void CommandBuffer::wait() {
  if (!pending_) return;
  // Not pending afterwards even when the wait throws: wait_for_fence settled the queue.
  pending_ = false;
  wait_for_fence(*context_, fence_.get());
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
