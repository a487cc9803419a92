// The window's frames in flight: per slot a command pool with its one command buffer, a fence
// for the slot's last submission and an "image acquired" semaphore; the recording of a frame
// (the scene, the panel, the screenshot's copy) and its submission.
#pragma once

#include <vulkan/vulkan.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "gpu/graphics.hpp"
#include "vkspline/gpu/buffer.hpp"
#include "vkspline/gpu/unique.hpp"

namespace vks::gpu {
class Context;
}

namespace vks::coaster {

class Panel;
class Renderer;
class Swapchain;
class TrackMesh;
struct FrameRequest;

inline constexpr std::uint32_t kFramesInFlight = 2;

// One frame being drawn: the slot that records it and the swapchain image it draws into.
struct AcquiredFrame {
  std::uint32_t slot = 0;
  std::uint32_t image = 0;
};

class FrameRecorder {
 public:
  FrameRecorder(gpu::Context& context, std::uint32_t image_count);
  // Waits for the device to be idle first, so that nothing a frame in flight uses is freed
  // under it: make the recorder after the swapchain, the renderer, the mesh and the panel.
  ~FrameRecorder();
  FrameRecorder(const FrameRecorder&) = delete;
  FrameRecorder& operator=(const FrameRecorder&) = delete;

  // Waits for the next slot's last submission and acquires a swapchain image for it (waiting
  // too for the other slot where that one drew into the image last). Empty when the swapchain
  // is out of date: recreate it, call forget_images, and begin again.
  std::optional<AcquiredFrame> begin(Swapchain& swapchain);
  // Writes the frame's uniforms, records `request`'s scene, then the panel's draw data (with
  // `capture`, a copy of the image for write_capture), and submits it: after the image is
  // acquired, signalling swapchain.rendered(frame.image).
  void submit(const AcquiredFrame& frame, const Swapchain& swapchain, Renderer& renderer,
              const TrackMesh& mesh, const FrameRequest& request, const Panel& panel, bool capture);
  // After the swapchain is recreated: no slot has drawn into the new images.
  void forget_images(std::uint32_t image_count);
  // Once the device is idle: writes the captured frame as a PNG. False when none was captured.
  bool write_capture(const std::filesystem::path& file) const;

 private:
  struct Slot {
    gpu::UniqueCommandPool pool;  // frees `commands` with it
    VkCommandBuffer commands = VK_NULL_HANDLE;
    gpu::UniqueFence done;
    gpu::UniqueSemaphore acquired;
  };
  void record(const Slot& slot, const AcquiredFrame& frame, const Swapchain& swapchain,
              const Renderer& renderer, const TrackMesh& mesh, const FrameRequest& request,
              const Panel& panel, bool capture);

  gpu::Context* context_;
  std::array<Slot, kFramesInFlight> slots_;
  // Which slot's submission last drew into each swapchain image.
  std::vector<std::optional<std::uint32_t>> image_owner_;
  std::uint64_t submitted_ = 0;
  gpu::Buffer capture_;  // --screenshot in a window: the last frame, as presented
  VkExtent2D capture_extent_{};
  VkFormat capture_format_ = VK_FORMAT_UNDEFINED;
};

}  // namespace vks::coaster
