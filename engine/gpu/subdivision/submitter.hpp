// Records one command buffer at a time, submits it and waits; with timestamps around each
// submission's work when timed (the benchmarks' hooks). Internal to engine/gpu.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <functional>

#include "gpu/commands.hpp"
#include "gpu/detail/timestamps.hpp"

namespace vks::gpu {

class Context;

class Submitter {
 public:
  Submitter(Context& context, bool timed)
      : timestamps_(context, timed ? 2 : 0), commands_(context) {}

  void submit(const std::function<void(VkCommandBuffer)>& record) {
    commands_.begin();
    const VkCommandBuffer cb = commands_.get();
    timestamps_.reset(cb);
    timestamps_.write(cb, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, 0);
    record(cb);
    timestamps_.write(cb, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, 1);
    commands_.submit();
    commands_.wait();
    ++submissions_;
    if (timestamps_.enabled()) gpu_ns_ += timestamps_.intervals_ns()[0];
  }

  bool timed() const { return timestamps_.enabled(); }
  double gpu_ns() const { return gpu_ns_; }
  std::uint32_t submissions() const { return submissions_; }

 private:
  Timestamps timestamps_;
  CommandBuffer commands_;  // declared after the pool: destroyed first, waiting for its work
  double gpu_ns_ = 0.0;
  std::uint32_t submissions_ = 0;
};

}  // namespace vks::gpu
