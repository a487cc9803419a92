// One primary command buffer with its own fence, for submit-and-wait or double buffering.
#pragma once

#include <vulkan/vulkan.h>

#include "vkspline/gpu/unique.hpp"

namespace vks::gpu {

class Context;

// Waits for `fence` within context.fence_timeout(). Throws VulkanError naming the stage: VK_TIMEOUT
// (DeviceLost) past the timeout, or the wait's error; before it throws, the queue is idle (or
// the device lost), so nothing the caller frees while unwinding is still in use. Every wait of
// the engine for its own submissions comes here (the injection point of `fence` faults).
void wait_for_fence(Context& context, VkFence fence);

class CommandBuffer {
 public:
  explicit CommandBuffer(Context& context);
  // Waits for a pending submission first (within the fence timeout, else for the queue), so
  // nothing it uses is freed while in flight.
  ~CommandBuffer();
  CommandBuffer(const CommandBuffer&) = delete;
  CommandBuffer& operator=(const CommandBuffer&) = delete;
  CommandBuffer(CommandBuffer&& other) noexcept;
  CommandBuffer& operator=(CommandBuffer&&) = delete;

  VkCommandBuffer get() const { return buffer_; }
  // Resets and begins recording (one-time submit). Waits for the previous submission.
  void begin();
  // Ends recording and submits to the context's queue, signalling the fence. A failed
  // vkQueueSubmit (the injection point of `submit` faults) throws VulkanError naming the stage,
  // after waiting for the queue's earlier submissions.
  void submit();
  // Blocks until the last submission has completed (no-op if none is pending): wait_for_fence.
  void wait();
  bool pending() const { return pending_; }

 private:
  Context* context_;
  VkCommandBuffer buffer_ = VK_NULL_HANDLE;
  UniqueFence fence_;
  bool pending_ = false;
};

// A fence (`signalled`: created signalled, so that the first wait for it returns at once) and
// a binary semaphore. Throw VulkanError when the device cannot create them.
UniqueFence make_fence(VkDevice device, bool signalled = false);
UniqueSemaphore make_semaphore(VkDevice device);

// One global memory barrier: `src_access` writes of `src_stage` before `dst_access` of
// `dst_stage`.
void memory_barrier(VkCommandBuffer commands, VkPipelineStageFlags src_stage,
                    VkAccessFlags src_access, VkPipelineStageFlags dst_stage,
                    VkAccessFlags dst_access);
// The barriers of the passes that write a buffer the caller draws from (Subdivider::record,
// subdivide_resident, Evaluator::record). `draws`: the queue family draws (Context::queue_draws),
// the only case where a barrier may name the vertex stages.
// Before: earlier compute, vertex-input and indirect-draw uses of the target finish first.
void before_writing_target(VkCommandBuffer commands, bool draws);
// After: the compute writes visible to indirect-draw, compute, vertex-input and vertex-shader
// reads.
void make_visible_to_draws(VkCommandBuffer commands, bool draws);
// One compute pass's writes before the next pass's reads and writes.
void compute_barrier(VkCommandBuffer commands);

}  // namespace vks::gpu
