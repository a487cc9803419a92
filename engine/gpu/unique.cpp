// The destroy functions behind unique.hpp's handles.
#include "vkspline/gpu/unique.hpp"

#include "gpu/detail/vulkan_functions.hpp"

namespace vks::gpu::destroy {

void buffer(VkDevice device, VkBuffer handle, const VkAllocationCallbacks* allocator) {
  vkDestroyBuffer(device, handle, allocator);
}
void memory(VkDevice device, VkDeviceMemory handle, const VkAllocationCallbacks* allocator) {
  vkFreeMemory(device, handle, allocator);
}
void shader_module(VkDevice device, VkShaderModule handle, const VkAllocationCallbacks* allocator) {
  vkDestroyShaderModule(device, handle, allocator);
}
void descriptor_set_layout(VkDevice device, VkDescriptorSetLayout handle,
                           const VkAllocationCallbacks* allocator) {
  vkDestroyDescriptorSetLayout(device, handle, allocator);
}
void descriptor_pool(VkDevice device, VkDescriptorPool handle,
                     const VkAllocationCallbacks* allocator) {
  vkDestroyDescriptorPool(device, handle, allocator);
}
void pipeline_layout(VkDevice device, VkPipelineLayout handle,
                     const VkAllocationCallbacks* allocator) {
  vkDestroyPipelineLayout(device, handle, allocator);
}
void pipeline(VkDevice device, VkPipeline handle, const VkAllocationCallbacks* allocator) {
  vkDestroyPipeline(device, handle, allocator);
}
void command_pool(VkDevice device, VkCommandPool handle, const VkAllocationCallbacks* allocator) {
  vkDestroyCommandPool(device, handle, allocator);
}
void fence(VkDevice device, VkFence handle, const VkAllocationCallbacks* allocator) {
  vkDestroyFence(device, handle, allocator);
}
void query_pool(VkDevice device, VkQueryPool handle, const VkAllocationCallbacks* allocator) {
  vkDestroyQueryPool(device, handle, allocator);
}
void semaphore(VkDevice device, VkSemaphore handle, const VkAllocationCallbacks* allocator) {
  vkDestroySemaphore(device, handle, allocator);
}
void image(VkDevice device, VkImage handle, const VkAllocationCallbacks* allocator) {
  vkDestroyImage(device, handle, allocator);
}
void image_view(VkDevice device, VkImageView handle, const VkAllocationCallbacks* allocator) {
  vkDestroyImageView(device, handle, allocator);
}
void render_pass(VkDevice device, VkRenderPass handle, const VkAllocationCallbacks* allocator) {
  vkDestroyRenderPass(device, handle, allocator);
}
void framebuffer(VkDevice device, VkFramebuffer handle, const VkAllocationCallbacks* allocator) {
  vkDestroyFramebuffer(device, handle, allocator);
}

}  // namespace vks::gpu::destroy
