// The destroy functions behind unique.hpp's handles: each forwards to the loaded Vulkan
// function (gpu/detail/vulkan_functions.hpp).
#include "vkspline/gpu/unique.hpp"

#include "gpu/detail/vulkan_functions.hpp"

// clang-format off
#define VKS_DESTROY_FUNCTIONS(X)                                                       \
  X(buffer, VkBuffer, vkDestroyBuffer)                                                 \
  X(memory, VkDeviceMemory, vkFreeMemory)                                              \
  X(shader_module, VkShaderModule, vkDestroyShaderModule)                              \
  X(descriptor_set_layout, VkDescriptorSetLayout, vkDestroyDescriptorSetLayout)        \
  X(descriptor_pool, VkDescriptorPool, vkDestroyDescriptorPool)                        \
  X(pipeline_layout, VkPipelineLayout, vkDestroyPipelineLayout)                        \
  X(pipeline, VkPipeline, vkDestroyPipeline)                                           \
  X(command_pool, VkCommandPool, vkDestroyCommandPool)                                 \
  X(fence, VkFence, vkDestroyFence)                                                    \
  X(query_pool, VkQueryPool, vkDestroyQueryPool)                                       \
  X(semaphore, VkSemaphore, vkDestroySemaphore)                                        \
  X(image, VkImage, vkDestroyImage)                                                    \
  X(image_view, VkImageView, vkDestroyImageView)                                       \
  X(render_pass, VkRenderPass, vkDestroyRenderPass)                                    \
  X(framebuffer, VkFramebuffer, vkDestroyFramebuffer)
// clang-format on

namespace vks::gpu::destroy {

#define VKS_DEFINE_DESTROY(name, Handle, vulkan_destroy)                              \
  void name(VkDevice device, Handle handle, const VkAllocationCallbacks* allocator) { \
    vulkan_destroy(device, handle, allocator);                                        \
  }
VKS_DESTROY_FUNCTIONS(VKS_DEFINE_DESTROY)
#undef VKS_DEFINE_DESTROY

}  // namespace vks::gpu::destroy
