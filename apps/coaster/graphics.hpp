// The graphics-side Vulkan objects the coaster needs beyond engine/gpu's compute backend:
// images with their memory and view, render passes, graphics pipelines, and the RAII handles
// for them (engine/gpu/unique.hpp's template, more kinds).
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>

#include "gpu/unique.hpp"

namespace vks::gpu {
class Context;
}

namespace vks::coaster {

using UniqueImage = gpu::UniqueHandle<VkImage, vkDestroyImage>;
using UniqueImageView = gpu::UniqueHandle<VkImageView, vkDestroyImageView>;
using UniqueRenderPass = gpu::UniqueHandle<VkRenderPass, vkDestroyRenderPass>;
using UniqueFramebuffer = gpu::UniqueHandle<VkFramebuffer, vkDestroyFramebuffer>;
using UniqueSemaphore = gpu::UniqueHandle<VkSemaphore, vkDestroySemaphore>;

// The formats of every coaster render pass: sRGB colour (the shaders work in linear light)
// and a float depth buffer for reverse-Z.
inline constexpr VkFormat kOffscreenColorFormat = VK_FORMAT_R8G8B8A8_SRGB;
inline constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;

// A 2-D image with its own device-local memory and one view of all of it.
class Image {
 public:
  Image() = default;
  // Throws VulkanError when the device cannot create it (the message names the format).
  Image(gpu::Context& context, VkExtent2D extent, VkFormat format, VkImageUsageFlags usage,
        VkImageAspectFlags aspect);

  VkImage get() const { return image_.get(); }
  VkImageView view() const { return view_.get(); }
  VkExtent2D extent() const { return extent_; }
  VkFormat format() const { return format_; }

 private:
  gpu::UniqueMemory memory_;  // destroyed last: the image and view come after it
  UniqueImage image_;
  UniqueImageView view_;
  VkExtent2D extent_{};
  VkFormat format_ = VK_FORMAT_UNDEFINED;
};

// A view of an image someone else owns (a swapchain image).
UniqueImageView make_image_view(VkDevice device, VkImage image, VkFormat format,
                                VkImageAspectFlags aspect);

// Where a colour attachment goes after the coaster's single-subpass render pass.
enum class ColorDestination {
  Readback,  // TRANSFER_SRC_OPTIMAL, then copied to a buffer (offscreen frames)
  Present,   // PRESENT_SRC_KHR (a swapchain image)
};

// One subpass: colour (cleared, stored) and depth (cleared, discarded), with the external
// dependencies that order this frame's attachment writes after the last frame's (and its
// readback copy), and the copy or the presentation after this frame's.
UniqueRenderPass make_render_pass(VkDevice device, VkFormat color_format,
                                  ColorDestination destination);

UniqueFramebuffer make_framebuffer(VkDevice device, VkRenderPass render_pass, VkImageView color,
                                   VkImageView depth, VkExtent2D extent);

struct GraphicsPipelineSpec {
  std::span<const std::uint32_t> vertex_spirv;
  std::span<const std::uint32_t> fragment_spirv;
  bool track_vertices = false;  // vertex input: layout::TrackVertex (position, normal)
  VkCullModeFlags cull = VK_CULL_MODE_NONE;
  VkCompareOp depth_compare = VK_COMPARE_OP_GREATER;  // reverse-Z: nearer is greater
  bool depth_write = true;
};

// A triangle-list pipeline with dynamic viewport and scissor, so that a resize needs no new
// pipeline (the render pass's formats stay the same).
gpu::UniquePipeline make_graphics_pipeline(VkDevice device, VkPipelineLayout layout,
                                           VkRenderPass render_pass,
                                           const GraphicsPipelineSpec& spec);

// Sets the viewport and scissor to the whole of `extent`.
void set_viewport(VkCommandBuffer commands, VkExtent2D extent);

}  // namespace vks::coaster
