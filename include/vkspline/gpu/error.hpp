// Errors of the Vulkan backend.
#pragma once

#include <vulkan/vulkan.h>

#include <string>
#include <string_view>

#include "vkspline/core/error.hpp"

namespace vks::gpu {

// The engine's error code for a VkResult: OutOfDeviceMemory for the out-of-memory results,
// DeviceLost for VK_ERROR_DEVICE_LOST and for VK_TIMEOUT (a wait for the GPU that passed
// Context::fence_timeout(): the device is taken as hung), DeviceUnavailable for a missing
// driver, layer, extension or feature, else DeviceError.
ErrorCode error_code_of(VkResult result);

// An unexpected VkResult: what() names the stage of the engine call that failed where it
// has one ("sampling, chunk 2 of 3: "), the result, the call and where it was made; code() is
// error_code_of(result).
class VulkanError : public Error {
 public:
  VulkanError(VkResult result, const std::string& message)
      : VulkanError(error_code_of(result), result, message) {}
  VkResult result() const { return result_; }

 protected:
  VulkanError(ErrorCode code, VkResult result, const std::string& message)
      : Error(code, message), result_(result) {}

 private:
  VkResult result_;
};

// No usable Vulkan device: no driver (ICD) installed, no device, a device index out of range
// or a device that lacks what the engine needs. The message says which and how to fix it.
// Always ErrorCode::DeviceUnavailable.
class NoDeviceError : public VulkanError {
 public:
  NoDeviceError(VkResult result, const std::string& message)
      : VulkanError(ErrorCode::DeviceUnavailable, result, message) {}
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
