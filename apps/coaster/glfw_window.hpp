// GLFW for the window front end: the library's lifetime, one window without a client API
// (Vulkan draws into it), its Vulkan surface, and what the context needs to present to it.
#pragma once

#include <vulkan/vulkan.h>

#include <memory>
#include <string>

#include "vkspline/gpu/context.hpp"

struct GLFWwindow;

namespace vks::coaster {

// glfwInit in the constructor, glfwTerminate in the destructor (which also destroys any window
// left open). Errors are printed to stderr as GLFW reports them.
class GlfwLibrary {
 public:
  GlfwLibrary();
  ~GlfwLibrary();
  GlfwLibrary(const GlfwLibrary&) = delete;
  GlfwLibrary& operator=(const GlfwLibrary&) = delete;

  bool started() const { return started_; }
  // Whether GLFW found a Vulkan loader with the surface extensions it needs.
  bool vulkan_supported() const;

 private:
  bool started_ = false;
};

// A VkSurfaceKHR, destroyed with its instance's vkDestroySurfaceKHR. Move-only.
class WindowSurface {
 public:
  WindowSurface() = default;
  WindowSurface(VkInstance instance, VkSurfaceKHR surface)
      : instance_(instance), surface_(surface) {}
  WindowSurface(WindowSurface&& other) noexcept;
  WindowSurface& operator=(WindowSurface&& other) noexcept;
  WindowSurface(const WindowSurface&) = delete;
  WindowSurface& operator=(const WindowSurface&) = delete;
  ~WindowSurface() { reset(); }

  VkSurfaceKHR get() const { return surface_; }
  void reset();

 private:
  VkInstance instance_ = VK_NULL_HANDLE;
  VkSurfaceKHR surface_ = VK_NULL_HANDLE;
};

// A resizable window for Vulkan; destroyed with its owner (before the GlfwLibrary).
class GlfwWindow {
 public:
  // `get()` is null when GLFW could not create the window.
  GlfwWindow(std::uint32_t width, std::uint32_t height, const std::string& title);

  GLFWwindow* get() const { return window_.get(); }
  bool should_close() const;
  // The framebuffer's size in pixels; zero while the window is minimised.
  VkExtent2D framebuffer_size() const;
  // Sleeps in glfwWaitEvents while the window is minimised (and not asked to close), then
  // returns the framebuffer's size.
  VkExtent2D wait_until_shown() const;
  void set_size(std::uint32_t width, std::uint32_t height);
  void set_title(const std::string& title);
  // Throws VulkanError when the surface cannot be created.
  WindowSurface create_surface(VkInstance instance) const;

 private:
  struct Destroy {
    void operator()(GLFWwindow* window) const;
  };
  std::unique_ptr<GLFWwindow, Destroy> window_;
};

// Handles the window system's events that have arrived (the callbacks run in here).
void poll_events();
// Sleeps until an event arrives, then handles it.
void wait_events();

// Adds what presenting to a GLFW window needs: GLFW's instance extensions, VK_KHR_swapchain,
// and a queue family that can present.
void add_presentation(gpu::ContextOptions& options);

}  // namespace vks::coaster
