#include "vkspline/gpu/error.hpp"

#include <filesystem>

#include "gpu/detail/stage.hpp"

namespace vks::gpu {

std::string result_name(VkResult result) {
  switch (result) {
#define VKS_RESULT_CASE(name) \
  case name:                  \
    return #name;
    VKS_RESULT_CASE(VK_SUCCESS)
    VKS_RESULT_CASE(VK_NOT_READY)
    VKS_RESULT_CASE(VK_TIMEOUT)
    VKS_RESULT_CASE(VK_EVENT_SET)
    VKS_RESULT_CASE(VK_EVENT_RESET)
    VKS_RESULT_CASE(VK_INCOMPLETE)
    VKS_RESULT_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
    VKS_RESULT_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    VKS_RESULT_CASE(VK_ERROR_INITIALIZATION_FAILED)
    VKS_RESULT_CASE(VK_ERROR_DEVICE_LOST)
    VKS_RESULT_CASE(VK_ERROR_MEMORY_MAP_FAILED)
    VKS_RESULT_CASE(VK_ERROR_LAYER_NOT_PRESENT)
    VKS_RESULT_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
    VKS_RESULT_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
    VKS_RESULT_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
    VKS_RESULT_CASE(VK_ERROR_TOO_MANY_OBJECTS)
    VKS_RESULT_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
    VKS_RESULT_CASE(VK_ERROR_FRAGMENTED_POOL)
    VKS_RESULT_CASE(VK_ERROR_UNKNOWN)
    VKS_RESULT_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
    VKS_RESULT_CASE(VK_ERROR_INVALID_EXTERNAL_HANDLE)
    VKS_RESULT_CASE(VK_ERROR_FRAGMENTATION)
    VKS_RESULT_CASE(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
    VKS_RESULT_CASE(VK_PIPELINE_COMPILE_REQUIRED)
    VKS_RESULT_CASE(VK_ERROR_SURFACE_LOST_KHR)
    VKS_RESULT_CASE(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR)
    VKS_RESULT_CASE(VK_SUBOPTIMAL_KHR)
    VKS_RESULT_CASE(VK_ERROR_OUT_OF_DATE_KHR)
    VKS_RESULT_CASE(VK_ERROR_INCOMPATIBLE_DISPLAY_KHR)
    VKS_RESULT_CASE(VK_ERROR_VALIDATION_FAILED_EXT)
    VKS_RESULT_CASE(VK_ERROR_INVALID_SHADER_NV)
    VKS_RESULT_CASE(VK_ERROR_INVALID_DRM_FORMAT_MODIFIER_PLANE_LAYOUT_EXT)
    VKS_RESULT_CASE(VK_ERROR_NOT_PERMITTED_KHR)
    VKS_RESULT_CASE(VK_ERROR_FULL_SCREEN_EXCLUSIVE_MODE_LOST_EXT)
    VKS_RESULT_CASE(VK_THREAD_IDLE_KHR)
    VKS_RESULT_CASE(VK_THREAD_DONE_KHR)
    VKS_RESULT_CASE(VK_OPERATION_DEFERRED_KHR)
    VKS_RESULT_CASE(VK_OPERATION_NOT_DEFERRED_KHR)
    VKS_RESULT_CASE(VK_ERROR_COMPRESSION_EXHAUSTED_EXT)
#undef VKS_RESULT_CASE
    default:
      return "VkResult(" + std::to_string(static_cast<int>(result)) + ")";
  }
}

ErrorCode error_code_of(VkResult result) {
  switch (result) {
    case VK_ERROR_OUT_OF_HOST_MEMORY:
    case VK_ERROR_OUT_OF_DEVICE_MEMORY:
    case VK_ERROR_OUT_OF_POOL_MEMORY:
    case VK_ERROR_FRAGMENTED_POOL:
    case VK_ERROR_FRAGMENTATION:
      return ErrorCode::OutOfDeviceMemory;
    case VK_ERROR_DEVICE_LOST:
    case VK_TIMEOUT:  // a wait past the context's fence timeout: a hung device
      return ErrorCode::DeviceLost;
    case VK_ERROR_INCOMPATIBLE_DRIVER:
    case VK_ERROR_INITIALIZATION_FAILED:
    case VK_ERROR_LAYER_NOT_PRESENT:
    case VK_ERROR_EXTENSION_NOT_PRESENT:
    case VK_ERROR_FEATURE_NOT_PRESENT:
      return ErrorCode::DeviceUnavailable;
    default:
      return ErrorCode::DeviceError;
  }
}

void throw_vulkan_error(VkResult result, const char* call, const char* file, int line) {
  detail::throw_call_failed(result, call, file, line, {});
}

namespace detail {

void throw_call_failed(VkResult result, const char* call, const char* file, int line,
                       const std::string& details) {
  const std::string stage = current_stage();
  std::string message = stage.empty() ? std::string() : stage + ": ";
  message += result_name(result) + " from " + call + " at " +
             std::filesystem::path(file).filename().string() + ":" + std::to_string(line);
  if (!details.empty()) message += " (" + details + ")";
  throw VulkanError(result, message);
}

}  // namespace detail

}  // namespace vks::gpu
