// The vkAllocateMemory / vkFreeMemory wrappers behind device_memory.hpp. The engine calls
// Vulkan through the function pointers it loads at run time (gpu/detail/vulkan_functions.hpp),
// so the wrappers are installed there, in front of the loader's functions, before the first
// measurement.
#include "device_memory.hpp"

#include <vulkan/vulkan.h>

#include <algorithm>
#include <mutex>
#include <unordered_map>

#include "gpu/detail/vulkan_functions.hpp"
#include "vkspline/gpu/loader.hpp"

namespace vks::bench {
namespace {

struct Counter {
  std::mutex mutex;
  std::unordered_map<VkDeviceMemory, VkDeviceSize> sizes;
  std::uint64_t live = 0;
  std::uint64_t peak = 0;
};

Counter& counter() {
  static Counter* c = new Counter;  // never destroyed: memory may be freed during exit
  return *c;
}

PFN_vkAllocateMemory next_allocate = nullptr;
PFN_vkFreeMemory next_free = nullptr;

VKAPI_ATTR VkResult VKAPI_CALL counted_allocate(VkDevice device,
                                                const VkMemoryAllocateInfo* allocate_info,
                                                const VkAllocationCallbacks* allocator,
                                                VkDeviceMemory* memory) {
  const VkResult result = next_allocate(device, allocate_info, allocator, memory);
  if (result == VK_SUCCESS) {
    auto& c = counter();
    const std::lock_guard lock(c.mutex);
    c.sizes[*memory] = allocate_info->allocationSize;
    c.live += allocate_info->allocationSize;
    c.peak = std::max(c.peak, c.live);
  }
  return result;
}

VKAPI_ATTR void VKAPI_CALL counted_free(VkDevice device, VkDeviceMemory memory,
                                        const VkAllocationCallbacks* allocator) {
  if (memory != VK_NULL_HANDLE) {
    auto& c = counter();
    const std::lock_guard lock(c.mutex);
    if (const auto it = c.sizes.find(memory); it != c.sizes.end()) {
      c.live -= it->second;
      c.sizes.erase(it);
    }
  }
  next_free(device, memory, allocator);
}

// Once, before the first measurement: memory allocated before it is not counted (its frees
// are ignored), so a window's peak above its start stays right.
void install() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (!gpu::vulkan_available()) return;  // nothing to count: the GPU benchmarks skip
    next_allocate = gpu::vkAllocateMemory;
    next_free = gpu::vkFreeMemory;
    gpu::vkAllocateMemory = &counted_allocate;
    gpu::vkFreeMemory = &counted_free;
  });
}

}  // namespace

std::uint64_t device_live_bytes() {
  install();
  Counter& c = counter();
  const std::lock_guard lock(c.mutex);
  return c.live;
}

std::uint64_t device_peak_bytes() {
  Counter& c = counter();
  const std::lock_guard lock(c.mutex);
  return c.peak;
}

void reset_device_peak() {
  Counter& c = counter();
  const std::lock_guard lock(c.mutex);
  c.peak = c.live;
}

}  // namespace vks::bench
