// Copies of a rendered colour image into a host-visible buffer: the offscreen frame's and the
// window's screenshot, with the barriers that make the pixels visible to the host after the
// submission's fence.
#pragma once

#include <vulkan/vulkan.h>

namespace vks::coaster {

// Records the copy of all of `image` (TRANSFER_SRC_OPTIMAL, its colour writes ordered before
// the transfer stage, e.g. by the render pass's dependency) into `buffer` as tightly packed
// texels. The buffer may hold the last frame's copy: this one is ordered after it.
void record_readback(VkCommandBuffer commands, VkImage image, VkExtent2D extent, VkBuffer buffer);

// The same for a swapchain image just rendered (PRESENT_SRC_KHR after the render pass), which
// is returned to the presentation layout afterwards.
void record_presentable_readback(VkCommandBuffer commands, VkImage image, VkExtent2D extent,
                                 VkBuffer buffer);

}  // namespace vks::coaster
