// Move-only ownership of Vulkan handles: one template per kind of destroy function.
#pragma once

#include <vulkan/vulkan.h>

#include <utility>

#include "vkspline/gpu/error.hpp"

namespace vks::gpu {

// A handle created from a VkDevice and destroyed by Destroy(device, handle, nullptr): buffers,
// memory, pipelines, pools, fences, ... `UniqueHandle<VkBuffer, destroy::buffer>`.
template <typename Handle, void (*Destroy)(VkDevice, Handle, const VkAllocationCallbacks*)>
class UniqueHandle {
 public:
  UniqueHandle() = default;
  UniqueHandle(VkDevice device, Handle handle) : device_(device), handle_(handle) {}
  UniqueHandle(const UniqueHandle&) = delete;
  UniqueHandle& operator=(const UniqueHandle&) = delete;
  UniqueHandle(UniqueHandle&& other) noexcept
      : device_(other.device_), handle_(std::exchange(other.handle_, VK_NULL_HANDLE)) {}
  UniqueHandle& operator=(UniqueHandle&& other) noexcept {
    if (this != &other) {
      reset();
      device_ = other.device_;
      handle_ = std::exchange(other.handle_, VK_NULL_HANDLE);
    }
    return *this;
  }
  ~UniqueHandle() { reset(); }

  Handle get() const { return handle_; }
  explicit operator bool() const { return handle_ != VK_NULL_HANDLE; }
  void reset() {
    if (handle_ != VK_NULL_HANDLE) Destroy(device_, handle_, nullptr);
    handle_ = VK_NULL_HANDLE;
  }

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  Handle handle_ = VK_NULL_HANDLE;
};

// The destroy functions of the handles below, through the loaded Vulkan functions
// (vkspline/gpu/loader.hpp): out of line, so this header needs no Vulkan prototypes.
namespace destroy {
void buffer(VkDevice device, VkBuffer handle, const VkAllocationCallbacks* allocator);
void memory(VkDevice device, VkDeviceMemory handle, const VkAllocationCallbacks* allocator);
void shader_module(VkDevice device, VkShaderModule handle, const VkAllocationCallbacks* allocator);
void descriptor_set_layout(VkDevice device, VkDescriptorSetLayout handle,
                           const VkAllocationCallbacks* allocator);
void descriptor_pool(VkDevice device, VkDescriptorPool handle,
                     const VkAllocationCallbacks* allocator);
void pipeline_layout(VkDevice device, VkPipelineLayout handle,
                     const VkAllocationCallbacks* allocator);
void pipeline(VkDevice device, VkPipeline handle, const VkAllocationCallbacks* allocator);
void command_pool(VkDevice device, VkCommandPool handle, const VkAllocationCallbacks* allocator);
void fence(VkDevice device, VkFence handle, const VkAllocationCallbacks* allocator);
void query_pool(VkDevice device, VkQueryPool handle, const VkAllocationCallbacks* allocator);
void semaphore(VkDevice device, VkSemaphore handle, const VkAllocationCallbacks* allocator);
void image(VkDevice device, VkImage handle, const VkAllocationCallbacks* allocator);
void image_view(VkDevice device, VkImageView handle, const VkAllocationCallbacks* allocator);
void render_pass(VkDevice device, VkRenderPass handle, const VkAllocationCallbacks* allocator);
void framebuffer(VkDevice device, VkFramebuffer handle, const VkAllocationCallbacks* allocator);
}  // namespace destroy

using UniqueBuffer = UniqueHandle<VkBuffer, destroy::buffer>;
using UniqueMemory = UniqueHandle<VkDeviceMemory, destroy::memory>;
using UniqueShaderModule = UniqueHandle<VkShaderModule, destroy::shader_module>;
using UniqueDescriptorSetLayout =
    UniqueHandle<VkDescriptorSetLayout, destroy::descriptor_set_layout>;
using UniqueDescriptorPool = UniqueHandle<VkDescriptorPool, destroy::descriptor_pool>;
using UniquePipelineLayout = UniqueHandle<VkPipelineLayout, destroy::pipeline_layout>;
using UniquePipeline = UniqueHandle<VkPipeline, destroy::pipeline>;
using UniqueCommandPool = UniqueHandle<VkCommandPool, destroy::command_pool>;
using UniqueFence = UniqueHandle<VkFence, destroy::fence>;
using UniqueQueryPool = UniqueHandle<VkQueryPool, destroy::query_pool>;
using UniqueSemaphore = UniqueHandle<VkSemaphore, destroy::semaphore>;
using UniqueImage = UniqueHandle<VkImage, destroy::image>;
using UniqueImageView = UniqueHandle<VkImageView, destroy::image_view>;
using UniqueRenderPass = UniqueHandle<VkRenderPass, destroy::render_pass>;
using UniqueFramebuffer = UniqueHandle<VkFramebuffer, destroy::framebuffer>;

// Creates a device object with `create` (vkCreateBuffer, vkCreateFence, ...) from `info` and
// owns it; a failure throws VulkanError naming `call` and where the creation was asked for.
// VKS_CREATE fills those in.
template <typename Unique, typename Info, typename Handle>
Unique create_owned(VkDevice device,
                    VkResult (*create)(VkDevice, const Info*, const VkAllocationCallbacks*,
                                       Handle*),
                    const Info& info, const char* call, const char* file, int line) {
  Handle handle = VK_NULL_HANDLE;
  const VkResult result = create(device, &info, nullptr, &handle);
  if (result != VK_SUCCESS) throw_vulkan_error(result, call, file, line);
  return Unique(device, handle);
}

}  // namespace vks::gpu

// VKS_CREATE(UniqueFence, vkCreateFence, device, create_info): the owned object, or a
// VulkanError naming the create call, this file and line.
#define VKS_CREATE(Unique, create, device, info) \
  ::vks::gpu::create_owned<Unique>(device, create, info, #create, __FILE__, __LINE__)
