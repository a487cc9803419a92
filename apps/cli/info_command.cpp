#include <cstdio>
#include <stdexcept>

#include "commands.hpp"
#include "vkspline/core/error.hpp"
#ifdef VKSPLINE_HAVE_GPU
#include "vkspline/gpu/context.hpp"
#endif

namespace vks::cli {

int run_info(const InfoOptions& options) {
#ifdef VKSPLINE_HAVE_GPU
  const std::vector<gpu::DeviceInfo> devices = gpu::describe_devices();
  std::printf("%zu Vulkan device(s):\n", devices.size());
  for (const gpu::DeviceInfo& device : devices) {
    std::printf("%s\n", gpu::format_device_info(device).c_str());
  }
  gpu::ContextOptions context_options;
  if (options.device >= 0)
    context_options.device_index = static_cast<std::uint32_t>(options.device);
  const gpu::Context context(context_options);
  std::printf("chosen: %s\n", context.selection().c_str());
  return 0;
#else
  (void)options;
  throw_bad_input("this vkspline was built without the GPU backend");
#endif
}

}  // namespace vks::cli
