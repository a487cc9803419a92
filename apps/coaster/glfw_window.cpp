#include "glfw_window.hpp"

#include <vulkan/vulkan.h>
// After vulkan.h: GLFW then declares its Vulkan functions (surfaces, presentation support).
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <iostream>
#include <utility>

#include "vkspline/gpu/error.hpp"

namespace vks::coaster {

GlfwLibrary::GlfwLibrary() {
  glfwSetErrorCallback([](int code, const char* text) {
    std::cerr << "glfw: error " << code << ": " << text << "\n";
  });
  started_ = glfwInit() == GLFW_TRUE;
}

GlfwLibrary::~GlfwLibrary() {
  if (started_) glfwTerminate();
}

bool GlfwLibrary::vulkan_supported() const {
  return started_ && glfwVulkanSupported() == GLFW_TRUE;
}

WindowSurface::WindowSurface(WindowSurface&& other) noexcept
    : instance_(other.instance_), surface_(std::exchange(other.surface_, VK_NULL_HANDLE)) {}

WindowSurface& WindowSurface::operator=(WindowSurface&& other) noexcept {
  if (this != &other) {
    reset();
    instance_ = other.instance_;
    surface_ = std::exchange(other.surface_, VK_NULL_HANDLE);
  }
  return *this;
}

void WindowSurface::reset() {
  if (surface_ != VK_NULL_HANDLE) vkDestroySurfaceKHR(instance_, surface_, nullptr);
  surface_ = VK_NULL_HANDLE;
}

GlfwWindow::GlfwWindow(std::uint32_t width, std::uint32_t height, const std::string& title) {
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  window_.reset(glfwCreateWindow(static_cast<int>(width), static_cast<int>(height), title.c_str(),
                                 nullptr, nullptr));
}

void GlfwWindow::Destroy::operator()(GLFWwindow* window) const {
  glfwDestroyWindow(window);
}

bool GlfwWindow::should_close() const {
  return glfwWindowShouldClose(window_.get()) == GLFW_TRUE;
}

VkExtent2D GlfwWindow::framebuffer_size() const {
  int width = 0, height = 0;
  glfwGetFramebufferSize(window_.get(), &width, &height);
  return {static_cast<std::uint32_t>(width), static_cast<std::uint32_t>(height)};
}

VkExtent2D GlfwWindow::wait_until_shown() const {
  VkExtent2D size = framebuffer_size();
  while ((size.width == 0 || size.height == 0) && !should_close()) {
    wait_events();
    size = framebuffer_size();
  }
  return size;
}

void GlfwWindow::set_size(std::uint32_t width, std::uint32_t height) {
  glfwSetWindowSize(window_.get(), static_cast<int>(width), static_cast<int>(height));
}

void GlfwWindow::set_title(const std::string& title) {
  glfwSetWindowTitle(window_.get(), title.c_str());
}

WindowSurface GlfwWindow::create_surface(VkInstance instance) const {
  VkSurfaceKHR surface = VK_NULL_HANDLE;
  VKS_CHECK(glfwCreateWindowSurface(instance, window_.get(), nullptr, &surface));
  return WindowSurface(instance, surface);
}

void poll_events() {
  glfwPollEvents();
}

void wait_events() {
  glfwWaitEvents();
}

void add_presentation(gpu::ContextOptions& options) {
  std::uint32_t count = 0;
  const char** extensions = glfwGetRequiredInstanceExtensions(&count);
  options.instance_extensions.assign(extensions, extensions + count);
  options.device_extensions.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
  options.can_present = [](VkInstance instance, VkPhysicalDevice device, std::uint32_t family) {
    return glfwGetPhysicalDevicePresentationSupport(instance, device, family) == GLFW_TRUE;
  };
}

}  // namespace vks::coaster
