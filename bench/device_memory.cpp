// The vkAllocateMemory / vkFreeMemory wrappers behind device_memory.hpp. The executable's
// definitions take precedence over libvulkan's exports (the engine is a static library
// linked into it), and dlsym(RTLD_NEXT) finds the loader's.
#include "device_memory.hpp"

#include <dlfcn.h>
#include <vulkan/vulkan.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <unordered_map>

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

template <class Function>
Function next_symbol(const char* name) {
  void* symbol = dlsym(RTLD_NEXT, name);
  if (symbol == nullptr) {
    std::fprintf(stderr, "vkspline_bench: no %s after our wrapper (%s)\n", name, dlerror());
    std::abort();
  }
  return reinterpret_cast<Function>(symbol);
}

}  // namespace

std::uint64_t device_live_bytes() {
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

extern "C" {

VKAPI_ATTR VkResult VKAPI_CALL vkAllocateMemory(VkDevice device,
                                                const VkMemoryAllocateInfo* allocate_info,
                                                const VkAllocationCallbacks* allocator,
                                                VkDeviceMemory* memory) {
  static const auto next = vks::bench::next_symbol<PFN_vkAllocateMemory>("vkAllocateMemory");
  const VkResult result = next(device, allocate_info, allocator, memory);
  if (result == VK_SUCCESS) {
    auto& c = vks::bench::counter();
    const std::lock_guard lock(c.mutex);
    c.sizes[*memory] = allocate_info->allocationSize;
    c.live += allocate_info->allocationSize;
    c.peak = std::max(c.peak, c.live);
  }
  return result;
}

VKAPI_ATTR void VKAPI_CALL vkFreeMemory(VkDevice device, VkDeviceMemory memory,
                                        const VkAllocationCallbacks* allocator) {
  static const auto next = vks::bench::next_symbol<PFN_vkFreeMemory>("vkFreeMemory");
  if (memory != VK_NULL_HANDLE) {
    auto& c = vks::bench::counter();
    const std::lock_guard lock(c.mutex);
    if (const auto it = c.sizes.find(memory); it != c.sizes.end()) {
      c.live -= it->second;
      c.sizes.erase(it);
    }
  }
  next(device, memory, allocator);
}

}  // extern "C"
