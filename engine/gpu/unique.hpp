// Move-only ownership of Vulkan handles: one template per kind of destroy function.
#pragma once

#include <vulkan/vulkan.h>

#include <utility>

#include "gpu/error.hpp"

namespace vks::gpu {

// A handle created from a VkDevice and destroyed by Destroy(device, handle, nullptr): buffers,
// memory, pipelines, pools, fences, ... `UniqueHandle<VkBuffer, vkDestroyBuffer>`.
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

using UniqueBuffer = UniqueHandle<VkBuffer, vkDestroyBuffer>;
using UniqueMemory = UniqueHandle<VkDeviceMemory, vkFreeMemory>;
using UniqueShaderModule = UniqueHandle<VkShaderModule, vkDestroyShaderModule>;
using UniqueDescriptorSetLayout = UniqueHandle<VkDescriptorSetLayout, vkDestroyDescriptorSetLayout>;
using UniqueDescriptorPool = UniqueHandle<VkDescriptorPool, vkDestroyDescriptorPool>;
using UniquePipelineLayout = UniqueHandle<VkPipelineLayout, vkDestroyPipelineLayout>;
using UniquePipeline = UniqueHandle<VkPipeline, vkDestroyPipeline>;
using UniqueCommandPool = UniqueHandle<VkCommandPool, vkDestroyCommandPool>;
using UniqueFence = UniqueHandle<VkFence, vkDestroyFence>;
using UniqueQueryPool = UniqueHandle<VkQueryPool, vkDestroyQueryPool>;
using UniqueSemaphore = UniqueHandle<VkSemaphore, vkDestroySemaphore>;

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
