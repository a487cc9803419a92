// What the calling thread's engine call is doing, for the messages of the Vulkan errors it
// throws: a pass names itself ("sampling"), the shared plumbing adds where it is inside it
// ("chunk 2 of 3"), and a failed call's message opens with "sampling, chunk 2 of 3: ". A
// stack of frames per thread, formatted only when an error is thrown: two stores a scope
// when nothing fails. Internal to engine/gpu.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <string>

namespace vks::gpu::detail {

class Stage {
 public:
  // `name` must outlive the scope (a string literal): it is not copied.
  explicit Stage(const char* name) noexcept;
  // "name index+1 of count": `index` counts from 0.
  Stage(const char* name, std::uint64_t index, std::uint64_t count) noexcept;
  ~Stage();
  Stage(const Stage&) = delete;
  Stage& operator=(const Stage&) = delete;
};

// The calling thread's stages, outermost first: "sampling, chunk 2 of 3"; "" outside any.
std::string current_stage();

// Throws VulkanError(result): "<stage>: <result> from <call> at <file>:<line> (<details>)",
// without the stage outside any and without the parentheses when `details` is empty.
[[noreturn]] void throw_call_failed(VkResult result, const char* call, const char* file, int line,
                                    const std::string& details);

}  // namespace vks::gpu::detail
