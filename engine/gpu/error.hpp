// Errors of the Vulkan backend.
#pragma once

#include <vulkan/vulkan.h>

#include <stdexcept>
#include <string>
#include <string_view>

namespace vks::gpu {

// An unexpected VkResult: what() names the result, the call and where it was made.
class VulkanError : public std::runtime_error {
 public:
  VulkanError(VkResult result, const std::string& message)
      : std::runtime_error(message), result_(result) {}
  VkResult result() const { return result_; }

 private:
  VkResult result_;
};

// No usable Vulkan device: no driver (ICD) installed, no device, a device index out of range
// or a device that lacks what the engine needs. The message says which and how to fix it.
class NoDeviceError : public VulkanError {
 public:
  using VulkanError::VulkanError;
};

// "VK_ERROR_OUT_OF_DEVICE_MEMORY", or "VkResult(-1234)" for a value this build does not know.
// (Debian 12's libvulkan-dev 1.3.239 ships no vk_enum_string_helper.h.)
std::string result_name(VkResult result);

[[noreturn]] void throw_vulkan_error(VkResult result, const char* call, const char* file, int line);

}  // namespace vks::gpu

// Throws VulkanError unless the call returns VK_SUCCESS. Calls that may legitimately return
// another success code (VK_INCOMPLETE, VK_TIMEOUT, ...) check their result by hand.
#define VKS_CHECK(call)                                                             \
  do {                                                                              \
    const VkResult vks_check_result_ = (call);                                      \
    if (vks_check_result_ != VK_SUCCESS) {                                          \
      ::vks::gpu::throw_vulkan_error(vks_check_result_, #call, __FILE__, __LINE__); \
    }                                                                               \
  } while (false)
