#include "gpu/detail/stage.hpp"

#include <array>
#include <filesystem>

#include "vkspline/gpu/error.hpp"

namespace vks::gpu::detail {
namespace {

struct Frame {
  const char* name = nullptr;
  std::uint64_t index = 0;
  std::uint64_t count = 0;  // 0: no number
};

// Deeper stages than this are counted but not named (the engine nests three at most).
constexpr int kMaxFrames = 8;
thread_local std::array<Frame, kMaxFrames> frames;
thread_local int depth = 0;

void push(const Frame& frame) noexcept {
  if (depth < kMaxFrames) frames[static_cast<std::size_t>(depth)] = frame;
  ++depth;
}

}  // namespace

Stage::Stage(const char* name) noexcept {
  push({name, 0, 0});
}

Stage::Stage(const char* name, std::uint64_t index, std::uint64_t count) noexcept {
  push({name, index, count});
}

Stage::~Stage() {
  --depth;
}

std::string current_stage() {
  std::string out;
  for (int i = 0; i < depth && i < kMaxFrames; ++i) {
    const Frame& frame = frames[static_cast<std::size_t>(i)];
    if (!out.empty()) out += ", ";
    out += frame.name;
    if (frame.count > 0) {
      out += " " + std::to_string(frame.index + 1) + " of " + std::to_string(frame.count);
    }
  }
  return out;
}

void throw_call_failed(VkResult result, const char* call, const char* file, int line,
                       const std::string& details) {
  const std::string stage = current_stage();
  std::string message = stage.empty() ? std::string() : stage + ": ";
  message += result_name(result) + " from " + call + " at " +
             std::filesystem::path(file).filename().string() + ":" + std::to_string(line);
  if (!details.empty()) message += " (" + details + ")";
  throw VulkanError(result, message);
}

}  // namespace vks::gpu::detail
