// load_vulkan(): dlopen of the Vulkan loader and dlsym of the functions in
// vulkan_functions.hpp. dlsym returns the loader's exported trampolines, the same functions a
// program linked with -lvulkan calls, so they dispatch for every instance and device,
// including those the host application created.
#include <dlfcn.h>

#include <cstdlib>
#include <mutex>
#include <string>

#include "gpu/detail/vulkan_functions.hpp"
#include "vkspline/gpu/error.hpp"
#include "vkspline/gpu/loader.hpp"

namespace vks::gpu {

#define VKS_DEFINE_VULKAN_FUNCTION(name) PFN_##name name = nullptr;
VKS_DEFINE_VULKAN_FUNCTION(vkGetInstanceProcAddr)
VKS_VULKAN_FUNCTIONS(VKS_DEFINE_VULKAN_FUNCTION)
#undef VKS_DEFINE_VULKAN_FUNCTION

namespace {

constexpr const char* kDefaultLibrary = "libvulkan.so.1";
constexpr const char* kInstallLoader =
    "install the Vulkan loader and a driver (Debian: apt-get install libvulkan1 "
    "mesa-vulkan-drivers)";

std::mutex& load_mutex() {
  static std::mutex mutex;
  return mutex;
}

bool loaded = false;  // guarded by load_mutex()

// Resolves every function or names the first one missing; on failure nothing is kept.
void resolve(void* library, const std::string& name) {
  std::string missing;
  auto find = [&](const char* symbol) -> void* {
    void* address = dlsym(library, symbol);
    if (address == nullptr && missing.empty()) missing = symbol;
    return address;
  };
#define VKS_RESOLVE_VULKAN_FUNCTION(fn) fn = reinterpret_cast<PFN_##fn>(find(#fn));
  VKS_RESOLVE_VULKAN_FUNCTION(vkGetInstanceProcAddr)
  VKS_VULKAN_FUNCTIONS(VKS_RESOLVE_VULKAN_FUNCTION)
#undef VKS_RESOLVE_VULKAN_FUNCTION
  if (!missing.empty()) {
#define VKS_CLEAR_VULKAN_FUNCTION(fn) fn = nullptr;
    VKS_CLEAR_VULKAN_FUNCTION(vkGetInstanceProcAddr)
    VKS_VULKAN_FUNCTIONS(VKS_CLEAR_VULKAN_FUNCTION)
#undef VKS_CLEAR_VULKAN_FUNCTION
    throw NoDeviceError(VK_ERROR_INCOMPATIBLE_DRIVER,
                        "the Vulkan loader " + name + " has no " + missing +
                            " (it predates Vulkan 1.2): " + kInstallLoader);
  }
}

}  // namespace

void load_vulkan() {
  const std::lock_guard lock(load_mutex());
  if (loaded) return;
  const char* override_name = std::getenv("VKSPLINE_VULKAN_LIBRARY");
  const std::string name =
      override_name != nullptr && *override_name != '\0' ? override_name : kDefaultLibrary;
  // RTLD_LOCAL: the loader's symbols stay out of the global namespace; never closed, since
  // handles and pointers from it may be used until the process exits.
  void* library = dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (library == nullptr) {
    const char* why = dlerror();
    throw NoDeviceError(VK_ERROR_INITIALIZATION_FAILED,
                        "the Vulkan loader " + name + " could not be loaded (" +
                            (why != nullptr ? why : "dlopen failed") + "): " + kInstallLoader);
  }
  resolve(library, name);
  loaded = true;
}

bool vulkan_available(std::string* why) {
  try {
    load_vulkan();
    return true;
  } catch (const Error& error) {
    if (why != nullptr) *why = error.what();
    return false;
  }
}

}  // namespace vks::gpu
