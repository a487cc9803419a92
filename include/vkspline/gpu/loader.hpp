// Loading Vulkan at run time. vkspline::gpu does not link libvulkan: the first call that
// needs the GPU (a Context, describe_devices) opens the Vulkan loader library and resolves
// the functions the engine uses. A program built on vkspline therefore starts, and runs all
// of vkspline::core, on a machine without the loader; only its GPU calls fail, with
// NoDeviceError naming the packages to install.
#pragma once

#include <string>

namespace vks::gpu {

// Opens the loader (once per process; later calls return at once) and resolves every function
// the engine calls. The library is libvulkan.so.1, or the file named by the environment
// variable VKSPLINE_VULKAN_LIBRARY when it is set. Thread-safe. Throws NoDeviceError when the
// library cannot be opened or lacks a function, the message naming what to install; a failed
// load is retried by the next call. Costs one dlopen and ~80 dlsym on the first call.
void load_vulkan();

// Whether load_vulkan() succeeds, without throwing; `why` (when given) receives the reason it
// did not.
bool vulkan_available(std::string* why = nullptr);

}  // namespace vks::gpu
