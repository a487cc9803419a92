// Our own small allocator (Debian 12 has no VMA): memory-type choice per use, and one
// dedicated allocation per buffer, which suits the engine's few, long-lived buffers.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>

#include "vkspline/gpu/unique.hpp"

namespace vks::gpu {

class Context;

enum class MemoryUse {
  DeviceLocal,  // GPU only: control points, tangents, shader outputs
  Upload,       // host-visible staging the host writes once (coherent preferred)
  Readback,     // host-visible memory the host reads (cached preferred: reads are fast)
};

struct MemoryTypeChoice {
  std::uint32_t index = 0;
  VkMemoryPropertyFlags flags = 0;
};

// The best memory type among `type_bits` for `use`; throws VulkanError if none qualifies
// (VK_ERROR_FEATURE_NOT_PRESENT: ErrorCode::DeviceUnavailable).
MemoryTypeChoice choose_memory_type(const VkPhysicalDeviceMemoryProperties& memory,
                                    std::uint32_t type_bits, MemoryUse use);

// Allocates memory for `requirements` (the caller binds it): one vkAllocateMemory. Throws
// VulkanError (OutOfDeviceMemory when the device or host is out of memory) naming the stage,
// the size and the use.
UniqueMemory allocate_memory(Context& context, const VkMemoryRequirements& requirements,
                             MemoryUse use, VkMemoryPropertyFlags* flags_out);

// Memory of its own for `buffer` or `image`, bound at offset 0; `flags_out` (optional) gets
// the chosen type's property flags.
UniqueMemory bind_own_memory(Context& context, VkBuffer buffer, MemoryUse use,
                             VkMemoryPropertyFlags* flags_out = nullptr);
UniqueMemory bind_own_memory(Context& context, VkImage image, MemoryUse use,
                             VkMemoryPropertyFlags* flags_out = nullptr);

}  // namespace vks::gpu
