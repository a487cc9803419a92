// The synchronisation objects of the window's frames: fences and binary semaphores.
#pragma once

#include <vulkan/vulkan.h>

#include "gpu/graphics.hpp"
#include "gpu/unique.hpp"

namespace vks::coaster {

// Throws VulkanError when the device cannot create it.
gpu::UniqueSemaphore make_semaphore(VkDevice device);
// `signalled`: created signalled, so that the first wait for it returns at once.
gpu::UniqueFence make_fence(VkDevice device, bool signalled);

}  // namespace vks::coaster
