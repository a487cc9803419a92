#include "sync.hpp"

#include "gpu/error.hpp"

namespace vks::coaster {

gpu::UniqueSemaphore make_semaphore(VkDevice device) {
  const VkSemaphoreCreateInfo create{
      .sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO, .pNext = nullptr, .flags = 0};
  VkSemaphore semaphore = VK_NULL_HANDLE;
  VKS_CHECK(vkCreateSemaphore(device, &create, nullptr, &semaphore));
  return {device, semaphore};
}

gpu::UniqueFence make_fence(VkDevice device, bool signalled) {
  const VkFenceCreateInfo create{
      .sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO,
      .pNext = nullptr,
      .flags = signalled ? VkFenceCreateFlags{VK_FENCE_CREATE_SIGNALED_BIT} : VkFenceCreateFlags{}};
  VkFence fence = VK_NULL_HANDLE;
  VKS_CHECK(vkCreateFence(device, &create, nullptr, &fence));
  return {device, fence};
}

}  // namespace vks::coaster
