// Device memory the process holds, measured: vkspline_bench puts its own vkAllocateMemory and
// vkFreeMemory in front of the loader's in the engine's function table, so every allocation the
// engine makes passes through a counter. The engine keeps no allocation counter of its own, and a
// buffer size summed by hand misses the per-call buffers of the subdivision and tessellation
// passes.
#pragma once

#include <cstdint>

namespace vks::bench {

// Bytes of VkDeviceMemory allocated and not yet freed.
std::uint64_t device_live_bytes();
// The most device_live_bytes() reached since the last reset_device_peak().
std::uint64_t device_peak_bytes();
// Starts a new peak window at the current live bytes.
void reset_device_peak();

// The peak device memory of one piece of work above what was live before it.
class DeviceMemoryWindow {
 public:
  DeviceMemoryWindow() : base_(device_live_bytes()) { reset_device_peak(); }
  std::uint64_t peak_above_start() const {
    const std::uint64_t peak = device_peak_bytes();
    return peak > base_ ? peak - base_ : 0;
  }

 private:
  std::uint64_t base_;
};

}  // namespace vks::bench
