// The window front end: GLFW, a Vulkan swapchain (resize and minimise handled, vsync on or
// off), two frames in flight, and a Dear ImGui panel (Debian's libimgui.a carries the GLFW
// and Vulkan backends).
#include <vulkan/vulkan.h>
// After vulkan.h: GLFW then declares its Vulkan functions (surfaces, presentation support).
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_vulkan.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "camera.hpp"
#include "core/basis.hpp"
#include "gpu/commands.hpp"
#include "gpu/error.hpp"
#include "gpu/graphics.hpp"
#include "offscreen.hpp"
#include "readback.hpp"
#include "renderer.hpp"
#include "session.hpp"

namespace vks::coaster {
namespace {

constexpr std::uint32_t kFramesInFlight = 2;

using UniqueFence = gpu::UniqueFence;
using UniqueSemaphore = gpu::UniqueSemaphore;

UniqueSemaphore make_semaphore(VkDevice device) {
  VkSemaphoreCreateInfo create{};
  create.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO;
  VkSemaphore semaphore = VK_NULL_HANDLE;
  VKS_CHECK(vkCreateSemaphore(device, &create, nullptr, &semaphore));
  return UniqueSemaphore(device, semaphore);
}

UniqueFence make_fence(VkDevice device, bool signalled) {
  VkFenceCreateInfo create{};
  create.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
  create.flags = signalled ? VK_FENCE_CREATE_SIGNALED_BIT : 0;
  VkFence fence = VK_NULL_HANDLE;
  VKS_CHECK(vkCreateFence(device, &create, nullptr, &fence));
  return UniqueFence(device, fence);
}

// GLFW's state, created and destroyed in one place (glfwTerminate destroys every window).
struct Glfw {
  Glfw() {
    glfwSetErrorCallback([](int code, const char* text) {
      std::cerr << "glfw: error " << code << ": " << text << "\n";
    });
    ok = glfwInit() == GLFW_TRUE;
  }
  ~Glfw() {
    if (ok) glfwTerminate();
  }
  Glfw(const Glfw&) = delete;
  Glfw& operator=(const Glfw&) = delete;
  bool ok = false;
};

// The swapchain and what depends on its size: one depth image (the render pass's
// dependency orders its use from frame to frame), a view and a framebuffer per image, and a
// "rendering done" semaphore per image (presentation holds it until the image comes back).
class Swapchain {
 public:
  Swapchain(gpu::Context& context, VkSurfaceKHR surface, bool vsync)
      : context_(&context), surface_(surface), vsync_(vsync) {
    std::uint32_t count = 0;
    VKS_CHECK(
        vkGetPhysicalDeviceSurfaceFormatsKHR(context.physical_device(), surface, &count, nullptr));
    std::vector<VkSurfaceFormatKHR> formats(count);
    VKS_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(context.physical_device(), surface, &count,
                                                   formats.data()));
    // sRGB targets: the shaders light in linear space (as the offscreen frames).
    format_ = formats.front();
    for (const VkSurfaceFormatKHR& f : formats) {
      if ((f.format == VK_FORMAT_B8G8R8A8_SRGB || f.format == VK_FORMAT_R8G8B8A8_SRGB) &&
          f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) {
        format_ = f;
        break;
      }
    }
    VKS_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(context.physical_device(), surface, &count,
                                                        nullptr));
    std::vector<VkPresentModeKHR> modes(count);
    VKS_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(context.physical_device(), surface, &count,
                                                        modes.data()));
    mode_ = VK_PRESENT_MODE_FIFO_KHR;  // always there: vsync
    if (!vsync_) {
      for (VkPresentModeKHR wanted : {VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_IMMEDIATE_KHR}) {
        if (std::find(modes.begin(), modes.end(), wanted) != modes.end()) {
          mode_ = wanted;
          break;
        }
      }
    }
    render_pass_ = gpu::make_render_pass(context.device(), format_.format, kDepthFormat,
                                         gpu::ColorDestination::Present);
  }
  ~Swapchain() { release(); }
  Swapchain(const Swapchain&) = delete;
  Swapchain& operator=(const Swapchain&) = delete;

  VkRenderPass render_pass() const { return render_pass_.get(); }
  VkSwapchainKHR get() const { return swapchain_; }
  VkExtent2D extent() const { return extent_; }
  std::uint32_t image_count() const { return static_cast<std::uint32_t>(images_.size()); }
  std::uint32_t min_image_count() const { return min_images_; }
  VkFramebuffer framebuffer(std::uint32_t image) const { return framebuffers_[image].get(); }
  VkSemaphore rendered(std::uint32_t image) const { return rendered_[image].get(); }
  VkImage image(std::uint32_t index) const { return images_[index]; }
  VkFormat format() const { return format_.format; }
  bool copyable() const { return copyable_; }
  const char* present_mode_name() const {
    switch (mode_) {
      case VK_PRESENT_MODE_MAILBOX_KHR:
        return "mailbox";
      case VK_PRESENT_MODE_IMMEDIATE_KHR:
        return "immediate";
      default:
        return "fifo (vsync)";
    }
  }

  // (Re)creates the swapchain for a framebuffer of `width` x `height` pixels. The caller has
  // waited for the device to be idle.
  void create(int width, int height) {
    VkSurfaceCapabilitiesKHR caps{};
    VKS_CHECK(
        vkGetPhysicalDeviceSurfaceCapabilitiesKHR(context_->physical_device(), surface_, &caps));
    if (caps.currentExtent.width != 0xFFFFFFFFu) {
      extent_ = caps.currentExtent;
    } else {
      extent_.width = std::clamp(static_cast<std::uint32_t>(width), caps.minImageExtent.width,
                                 caps.maxImageExtent.width);
      extent_.height = std::clamp(static_cast<std::uint32_t>(height), caps.minImageExtent.height,
                                  caps.maxImageExtent.height);
    }
    min_images_ = std::max(caps.minImageCount + 1, 2u);
    if (caps.maxImageCount > 0) min_images_ = std::min(min_images_, caps.maxImageCount);

    VkSwapchainCreateInfoKHR create{};
    create.sType = VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR;
    create.surface = surface_;
    create.minImageCount = min_images_;
    create.imageFormat = format_.format;
    create.imageColorSpace = format_.colorSpace;
    create.imageExtent = extent_;
    create.imageArrayLayers = 1;
    // Transfer source too where offered: --screenshot copies the last frame out.
    create.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT |
                        (caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
    copyable_ = (caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT) != 0;
    create.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
    create.preTransform = caps.currentTransform;
    create.compositeAlpha = (caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR)
                                ? VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR
                                : static_cast<VkCompositeAlphaFlagBitsKHR>(
                                      caps.supportedCompositeAlpha & -caps.supportedCompositeAlpha);
    create.presentMode = mode_;
    create.clipped = VK_TRUE;
    create.oldSwapchain = swapchain_;
    VkSwapchainKHR swapchain = VK_NULL_HANDLE;
    VKS_CHECK(vkCreateSwapchainKHR(context_->device(), &create, nullptr, &swapchain));
    release();
    swapchain_ = swapchain;

    std::uint32_t count = 0;
    VKS_CHECK(vkGetSwapchainImagesKHR(context_->device(), swapchain_, &count, nullptr));
    images_.resize(count);
    VKS_CHECK(vkGetSwapchainImagesKHR(context_->device(), swapchain_, &count, images_.data()));
    depth_ = gpu::Image(*context_, extent_, kDepthFormat,
                        VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, VK_IMAGE_ASPECT_DEPTH_BIT);
    for (VkImage image : images_) {
      views_.push_back(gpu::make_image_view(context_->device(), image, format_.format,
                                            VK_IMAGE_ASPECT_COLOR_BIT));
      framebuffers_.push_back(gpu::make_framebuffer(context_->device(), render_pass_.get(),
                                                    {views_.back().get(), depth_.view()}, extent_));
      rendered_.push_back(make_semaphore(context_->device()));
    }
  }

 private:
  void release() {
    rendered_.clear();
    framebuffers_.clear();
    views_.clear();
    depth_ = gpu::Image();
    images_.clear();
    if (swapchain_ != VK_NULL_HANDLE)
      vkDestroySwapchainKHR(context_->device(), swapchain_, nullptr);
    swapchain_ = VK_NULL_HANDLE;
  }

  gpu::Context* context_;
  VkSurfaceKHR surface_;
  bool vsync_;
  VkSurfaceFormatKHR format_{};
  VkPresentModeKHR mode_ = VK_PRESENT_MODE_FIFO_KHR;
  gpu::UniqueRenderPass render_pass_;
  VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
  VkExtent2D extent_{};
  std::uint32_t min_images_ = 2;
  bool copyable_ = false;
  std::vector<VkImage> images_;
  gpu::Image depth_;
  std::vector<gpu::UniqueImageView> views_;
  std::vector<gpu::UniqueFramebuffer> framebuffers_;
  std::vector<UniqueSemaphore> rendered_;
};

// What the keyboard and the mouse change; the panel shows and changes the same.
struct Controls {
  bool paused = false;
  bool restart = false;
  bool show_panel = true;
  bool rebuild = false;  // basis, tension, closed or tolerance changed
  double time_scale = 1.0;
  CameraMode camera = CameraMode::Ride;
  OrbitCamera orbit;
  CurveSpec spec;
  double tolerance = 0.004;
  bool dragging = false;
  double last_x = 0.0, last_y = 0.0;
  bool resized = false;
};

Controls* controls_of(GLFWwindow* window) {
  return static_cast<Controls*>(glfwGetWindowUserPointer(window));
}

BasisType next_basis(BasisType basis) {
  const auto it = std::find(kAllBases.begin(), kAllBases.end(), basis);
  return kAllBases[(static_cast<std::size_t>(it - kAllBases.begin()) + 1) % kAllBases.size()];
}

// Installed before ImGui's, which chain to them; each checks whether ImGui wants the input.
void on_key(GLFWwindow* window, int key, int, int action, int) {
  if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
  if (ImGui::GetCurrentContext() != nullptr && ImGui::GetIO().WantCaptureKeyboard) return;
  Controls& c = *controls_of(window);
  switch (key) {
    case GLFW_KEY_ESCAPE:
    case GLFW_KEY_Q:
      glfwSetWindowShouldClose(window, GLFW_TRUE);
      break;
    case GLFW_KEY_SPACE:
      c.paused = !c.paused;
      break;
    case GLFW_KEY_R:
      c.restart = true;
      break;
    case GLFW_KEY_C:
      c.camera = c.camera == CameraMode::Ride ? CameraMode::Orbit : CameraMode::Ride;
      break;
    case GLFW_KEY_H:
      c.show_panel = !c.show_panel;
      break;
    case GLFW_KEY_B:
      c.spec.basis = next_basis(c.spec.basis);
      c.rebuild = true;
      break;
    case GLFW_KEY_LEFT_BRACKET:
    case GLFW_KEY_RIGHT_BRACKET:
      c.spec.tension =
          std::clamp(c.spec.tension + (key == GLFW_KEY_LEFT_BRACKET ? -0.05 : 0.05), 0.0, 1.5);
      c.rebuild = c.spec.basis == BasisType::CatmullRom;
      break;
    case GLFW_KEY_EQUAL:
    case GLFW_KEY_KP_ADD:
      c.time_scale = std::min(c.time_scale * 1.25, 8.0);
      break;
    case GLFW_KEY_MINUS:
    case GLFW_KEY_KP_SUBTRACT:
      c.time_scale = std::max(c.time_scale / 1.25, 0.05);
      break;
    default:
      break;
  }
}

void on_mouse_button(GLFWwindow* window, int button, int action, int) {
  Controls& c = *controls_of(window);
  if (button != GLFW_MOUSE_BUTTON_LEFT) return;
  if (action == GLFW_PRESS && !ImGui::GetIO().WantCaptureMouse) {
    c.dragging = true;
    glfwGetCursorPos(window, &c.last_x, &c.last_y);
  } else if (action == GLFW_RELEASE) {
    c.dragging = false;
  }
}

void on_cursor(GLFWwindow* window, double x, double y) {
  Controls& c = *controls_of(window);
  if (!c.dragging) return;
  c.orbit.yaw -= 0.005 * (x - c.last_x);
  c.orbit.pitch = std::clamp(c.orbit.pitch + 0.005 * (y - c.last_y), -0.2, 1.5);
  c.last_x = x;
  c.last_y = y;
  c.camera = CameraMode::Orbit;  // dragging means looking round from outside
}

void on_scroll(GLFWwindow* window, double, double dy) {
  if (ImGui::GetIO().WantCaptureMouse) return;
  Controls& c = *controls_of(window);
  c.orbit.distance = std::max(5.0, c.orbit.distance * std::pow(0.9, dy));
}

void on_resize(GLFWwindow* window, int, int) {
  controls_of(window)->resized = true;
}

void check_imgui_vk(VkResult result) {
  if (result != VK_SUCCESS)
    gpu::throw_vulkan_error(result, "ImGui Vulkan backend", __FILE__, __LINE__);
}

// Dear ImGui's lifetime: the context, then both backends, torn down in reverse.
struct ImGuiSession {
  ImGuiSession(GLFWwindow* window, gpu::Context& context, const Swapchain& swapchain,
               VkDescriptorPool pool) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini beside wherever it runs
    ImGui::StyleColorsDark();
    glfw_ok = ImGui_ImplGlfw_InitForVulkan(window, true);
    ImGui_ImplVulkan_InitInfo init{};
    init.Instance = context.instance();
    init.PhysicalDevice = context.physical_device();
    init.Device = context.device();
    init.QueueFamily = context.queue_family();
    init.Queue = context.queue();
    init.DescriptorPool = pool;
    init.Subpass = 0;
    init.MinImageCount = swapchain.min_image_count();
    init.ImageCount = swapchain.image_count();
    init.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    init.CheckVkResultFn = &check_imgui_vk;
    vulkan_ok = ImGui_ImplVulkan_Init(&init, swapchain.render_pass());
    if (!glfw_ok || !vulkan_ok) throw std::runtime_error("Dear ImGui's backends failed to start");
    context.submit_and_wait(
        [](VkCommandBuffer commands) { ImGui_ImplVulkan_CreateFontsTexture(commands); });
    ImGui_ImplVulkan_DestroyFontUploadObjects();
  }
  ~ImGuiSession() {
    if (vulkan_ok) ImGui_ImplVulkan_Shutdown();
    if (glfw_ok) ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
  ImGuiSession(const ImGuiSession&) = delete;
  ImGuiSession& operator=(const ImGuiSession&) = delete;
  bool glfw_ok = false;
  bool vulkan_ok = false;
};

// The bases a curve of n points can be ridden as.
std::vector<BasisType> usable_bases(std::size_t n, bool closed) {
  std::vector<BasisType> out;
  for (BasisType b : kAllBases) {
    if (!point_count_error(b, n, closed)) out.push_back(b);
  }
  return out;
}

void draw_panel(Controls& c, const Scene& scene, const TrackMesh& mesh, double fps, double frame_ms,
                const std::string& error, const char* present_mode) {
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowBgAlpha(0.8f);
  ImGui::Begin("vkspline coaster", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  const Ride& ride = scene.ride();
  ImGui::Text("%s / %s", scene.track_name().c_str(), scene.curve_name().c_str());
  ImGui::Text("speed  %6.1f km/h (%5.1f m/s)", ride.speed() * 3.6, ride.speed());
  ImGui::Text("height %6.1f m   at %6.1f / %.1f m, lap %llu", ride.height(), ride.s(),
              scene.path().length(), static_cast<unsigned long long>(ride.laps()));
  ImGui::Text("%.1f fps (%.2f ms), %s", fps, frame_ms, present_mode);
  ImGui::Text("mesh %u triangles, %zu segments", mesh.triangle_count(), scene.segment_count());
  ImGui::Separator();

  const auto bases = usable_bases(scene.points().size(), c.spec.closed);
  const std::string current(basis_name(c.spec.basis));
  if (ImGui::BeginCombo("basis", current.c_str())) {
    for (BasisType b : bases) {
      const std::string name(basis_name(b));
      if (ImGui::Selectable(name.c_str(), b == c.spec.basis) && b != c.spec.basis) {
        c.spec.basis = b;
        c.rebuild = true;
      }
    }
    ImGui::EndCombo();
  }
  if (c.spec.basis == BasisType::CatmullRom) {
    float tension = static_cast<float>(c.spec.tension);
    if (ImGui::SliderFloat("tension", &tension, 0.0f, 1.5f, "%.2f")) {
      c.spec.tension = tension;
      c.rebuild = true;
    }
  }
  if (ImGui::Checkbox("closed", &c.spec.closed)) c.rebuild = true;
  float tolerance_mm = static_cast<float>(c.tolerance * 1000.0);
  if (ImGui::SliderFloat("tolerance (mm)", &tolerance_mm, 0.5f, 100.0f, "%.1f",
                         ImGuiSliderFlags_Logarithmic)) {
    c.tolerance = tolerance_mm / 1000.0;
    c.rebuild = true;
  }
  if (!error.empty()) ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.3f, 1.0f), "%s", error.c_str());
  ImGui::Separator();
  ImGui::Checkbox("pause (space)", &c.paused);
  ImGui::SameLine();
  if (ImGui::Button("restart (R)")) c.restart = true;
  int camera = c.camera == CameraMode::Ride ? 0 : 1;
  ImGui::RadioButton("ride", &camera, 0);
  ImGui::SameLine();
  ImGui::RadioButton("orbit (C, drag)", &camera, 1);
  c.camera = camera == 0 ? CameraMode::Ride : CameraMode::Orbit;
  float scale = static_cast<float>(c.time_scale);
  if (ImGui::SliderFloat("time scale", &scale, 0.05f, 8.0f, "%.2fx",
                         ImGuiSliderFlags_Logarithmic)) {
    c.time_scale = scale;
  }
  ImGui::TextDisabled("H hides this panel, Esc quits");
  ImGui::End();
}

}  // namespace

int run_window(const CoasterOptions& options, Scene& scene) {
  Glfw glfw;
  if (!glfw.ok || !glfwVulkanSupported()) {
    std::cout << "could not open a window (GLFW "
              << (glfw.ok ? "found no Vulkan loader" : "failed to start")
              << "): rendering off screen instead\n";
    return run_headless(options, scene);
  }
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  const std::string title = "vkspline coaster - " + scene.track_name();
  GLFWwindow* window =
      glfwCreateWindow(static_cast<int>(options.width), static_cast<int>(options.height),
                       title.c_str(), nullptr, nullptr);
  if (window == nullptr) {
    std::cout << "could not create a window: rendering off screen instead\n";
    return run_headless(options, scene);
  }
  Controls controls;
  controls.camera = options.camera;
  controls.spec = scene.spec();
  controls.tolerance = scene.tolerance();
  glfwSetWindowUserPointer(window, &controls);
  glfwSetKeyCallback(window, on_key);
  glfwSetMouseButtonCallback(window, on_mouse_button);
  glfwSetCursorPosCallback(window, on_cursor);
  glfwSetScrollCallback(window, on_scroll);
  glfwSetFramebufferSizeCallback(window, on_resize);

  auto counter = std::make_shared<ValidationCounter>();
  gpu::ContextOptions context_opts = context_options(options, counter);
  std::uint32_t extension_count = 0;
  const char** extensions = glfwGetRequiredInstanceExtensions(&extension_count);
  context_opts.instance_extensions.assign(extensions, extensions + extension_count);
  context_opts.device_extensions.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
  context_opts.can_present = [](VkInstance instance, VkPhysicalDevice device,
                                std::uint32_t family) {
    return glfwGetPhysicalDevicePresentationSupport(instance, device, family) == GLFW_TRUE;
  };

  std::uint64_t frames = 0;
  {
    gpu::Context context(context_opts);
    std::cout << "vulkan: " << context.selection() << "\n";
    VkSurfaceKHR surface = VK_NULL_HANDLE;
    VKS_CHECK(glfwCreateWindowSurface(context.instance(), window, nullptr, &surface));
    struct SurfaceOwner {
      VkInstance instance;
      VkSurfaceKHR surface;
      ~SurfaceOwner() { vkDestroySurfaceKHR(instance, surface, nullptr); }
    } surface_owner{context.instance(), surface};
    VkBool32 supported = VK_FALSE;
    VKS_CHECK(vkGetPhysicalDeviceSurfaceSupportKHR(context.physical_device(),
                                                   context.queue_family(), surface, &supported));
    if (!supported) {
      throw gpu::NoDeviceError(VK_ERROR_FEATURE_NOT_PRESENT,
                               "the Vulkan queue cannot present to this window's surface");
    }

    const gpu::ResidentCurve curve(context, scene.points());
    TrackMesh mesh(context);
    mesh.build(curve, scene);
    std::cout << describe(mesh) << "\n";

    Swapchain swapchain(context, surface, options.vsync);
    int width = 0, height = 0;
    glfwGetFramebufferSize(window, &width, &height);
    swapchain.create(width, height);
    Renderer renderer(context, swapchain.render_pass(), kFramesInFlight);

    // ImGui's font texture and per-frame buffers.
    const std::array<VkDescriptorPoolSize, 1> pool_sizes{
        VkDescriptorPoolSize{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 16}};
    VkDescriptorPoolCreateInfo pool_create{};
    pool_create.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
    pool_create.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
    pool_create.maxSets = 16;
    pool_create.poolSizeCount = static_cast<std::uint32_t>(pool_sizes.size());
    pool_create.pPoolSizes = pool_sizes.data();
    VkDescriptorPool pool = VK_NULL_HANDLE;
    VKS_CHECK(vkCreateDescriptorPool(context.device(), &pool_create, nullptr, &pool));
    const gpu::UniqueDescriptorPool pool_owner(context.device(), pool);
    std::optional<ImGuiSession> imgui;
    imgui.emplace(window, context, swapchain, pool);

    struct FrameSlot {
      VkCommandBuffer commands = VK_NULL_HANDLE;
      UniqueFence done;
      UniqueSemaphore acquired;
    };
    std::array<FrameSlot, kFramesInFlight> slots;
    for (FrameSlot& slot : slots) {
      VkCommandBufferAllocateInfo allocate{};
      allocate.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
      allocate.commandPool = context.command_pool();
      allocate.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
      allocate.commandBufferCount = 1;
      VKS_CHECK(vkAllocateCommandBuffers(context.device(), &allocate, &slot.commands));
      slot.done = make_fence(context.device(), true);
      slot.acquired = make_semaphore(context.device());
    }
    // Which slot's submission last drew into each swapchain image.
    std::vector<std::optional<std::uint32_t>> image_owner(swapchain.image_count());

    const std::uint64_t uploaded_at_load = context.bytes_uploaded();
    gpu::Buffer capture_buffer;  // --screenshot in a window: the last frame, as presented
    VkExtent2D capture_extent{};
    std::string rebuild_error;
    double time = 0.0;
    auto last = std::chrono::steady_clock::now();
    double fps = 0.0, frame_ms = 0.0;
    int recreated = 0;

    auto recreate = [&] {
      glfwGetFramebufferSize(window, &width, &height);
      while ((width == 0 || height == 0) && !glfwWindowShouldClose(window)) {
        glfwWaitEvents();  // minimised: sleep until the window comes back
        glfwGetFramebufferSize(window, &width, &height);
      }
      VKS_CHECK(vkDeviceWaitIdle(context.device()));
      swapchain.create(width, height);
      ImGui_ImplVulkan_SetMinImageCount(swapchain.min_image_count());
      image_owner.assign(swapchain.image_count(), std::nullopt);
      controls.resized = false;
      ++recreated;
    };

    while (!glfwWindowShouldClose(window)) {
      if (options.frames && options.test_resize_width > 0 && frames == *options.frames / 2) {
        glfwSetWindowSize(window, static_cast<int>(options.test_resize_width),
                          static_cast<int>(options.test_resize_height));
      }
      glfwPollEvents();
      if (options.frames && frames >= *options.frames) break;
      glfwGetFramebufferSize(window, &width, &height);
      if (width == 0 || height == 0) {
        glfwWaitEvents();
        continue;
      }
      if (controls.resized) recreate();

      const auto now = std::chrono::steady_clock::now();
      const double dt = std::min(std::chrono::duration<double>(now - last).count(), 0.1);
      last = now;
      frame_ms = 0.9 * frame_ms + 0.1 * dt * 1000.0;
      fps = frame_ms > 0.0 ? 1000.0 / frame_ms : 0.0;

      if (controls.rebuild) {
        controls.rebuild = false;
        VKS_CHECK(vkDeviceWaitIdle(context.device()));  // no frame draws the old mesh
        try {
          scene.rebuild(controls.spec, controls.tolerance);
          mesh.build(curve, scene);
          rebuild_error.clear();
        } catch (const std::exception& error) {
          rebuild_error = error.what();
          controls.spec = scene.spec();  // keep what works
        }
      }
      if (controls.restart) {
        controls.restart = false;
        scene.ride().restart();
      }
      if (!controls.paused) {
        scene.ride().advance(dt * controls.time_scale);
        time += dt * controls.time_scale;
      }

      FrameSlot& slot = slots[frames % kFramesInFlight];
      const auto slot_index = static_cast<std::uint32_t>(frames % kFramesInFlight);
      const VkFence done = slot.done.get();
      VKS_CHECK(vkWaitForFences(context.device(), 1, &done, VK_TRUE, UINT64_MAX));

      std::uint32_t image = 0;
      const VkResult acquired = vkAcquireNextImageKHR(context.device(), swapchain.get(), UINT64_MAX,
                                                      slot.acquired.get(), VK_NULL_HANDLE, &image);
      if (acquired == VK_ERROR_OUT_OF_DATE_KHR) {
        recreate();
        continue;
      }
      if (acquired != VK_SUCCESS && acquired != VK_SUBOPTIMAL_KHR) {
        gpu::throw_vulkan_error(acquired, "vkAcquireNextImageKHR", __FILE__, __LINE__);
      }
      // The image may still be drawn by the other slot's submission: wait for it.
      if (image_owner[image] && *image_owner[image] != slot_index) {
        const VkFence other = slots[*image_owner[image]].done.get();
        VKS_CHECK(vkWaitForFences(context.device(), 1, &other, VK_TRUE, UINT64_MAX));
      }
      image_owner[image] = slot_index;
      VKS_CHECK(vkResetFences(context.device(), 1, &done));

      ImGui_ImplVulkan_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      if (controls.show_panel) {
        draw_panel(controls, scene, mesh, fps, frame_ms, rebuild_error,
                   swapchain.present_mode_name());
      }
      ImGui::Render();

      const VkExtent2D extent = swapchain.extent();
      const double aspect = static_cast<double>(extent.width) / extent.height;
      if (controls.orbit.distance <= 0.0) controls.orbit.distance = 1.25 * scene.radius();
      const CameraPose pose = controls.camera == CameraMode::Ride
                                  ? ride_pose(scene)
                                  : orbit_pose(scene, controls.orbit);
      const FrameRequest request = prepare_frame(scene, mesh, pose, aspect, time);
      renderer.set_uniforms(slot_index, request.uniforms);

      VKS_CHECK(vkResetCommandBuffer(slot.commands, 0));
      VkCommandBufferBeginInfo begin{};
      begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
      begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
      VKS_CHECK(vkBeginCommandBuffer(slot.commands, &begin));
      gpu::begin_render_pass(slot.commands, swapchain.render_pass(), swapchain.framebuffer(image),
                             extent, {kFrameClearColor, kFrameClearDepth});
      renderer.draw(slot.commands, slot_index, extent, mesh, request.draws);
      ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), slot.commands);
      vkCmdEndRenderPass(slot.commands);
      const bool last_frame = options.frames && frames + 1 == *options.frames;
      const bool capture = last_frame && !options.screenshot.empty() && swapchain.copyable();
      if (capture) {
        capture_buffer = gpu::Buffer(context, VkDeviceSize{extent.width} * extent.height * 4,
                                     VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryUse::Readback);
        capture_extent = extent;
        record_presentable_readback(slot.commands, swapchain.image(image), extent,
                                    capture_buffer.get());
      }
      VKS_CHECK(vkEndCommandBuffer(slot.commands));

      // Colour output waits for the acquire; presentation waits for this submission.
      const VkPipelineStageFlags wait_stage = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
      const VkSemaphore wait = slot.acquired.get();
      const VkSemaphore signal = swapchain.rendered(image);
      VkSubmitInfo submit{};
      submit.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
      submit.waitSemaphoreCount = 1;
      submit.pWaitSemaphores = &wait;
      submit.pWaitDstStageMask = &wait_stage;
      submit.commandBufferCount = 1;
      submit.pCommandBuffers = &slot.commands;
      submit.signalSemaphoreCount = 1;
      submit.pSignalSemaphores = &signal;
      VKS_CHECK(vkQueueSubmit(context.queue(), 1, &submit, done));

      const VkSwapchainKHR chain = swapchain.get();
      VkPresentInfoKHR present{};
      present.sType = VK_STRUCTURE_TYPE_PRESENT_INFO_KHR;
      present.waitSemaphoreCount = 1;
      present.pWaitSemaphores = &signal;
      present.swapchainCount = 1;
      present.pSwapchains = &chain;
      present.pImageIndices = &image;
      const VkResult presented = vkQueuePresentKHR(context.queue(), &present);
      ++frames;
      if (presented == VK_ERROR_OUT_OF_DATE_KHR || presented == VK_SUBOPTIMAL_KHR) {
        controls.resized = true;
      } else if (presented != VK_SUCCESS) {
        gpu::throw_vulkan_error(presented, "vkQueuePresentKHR", __FILE__, __LINE__);
      }
      if (frames % 30 == 0) {
        char text[256];
        std::snprintf(text, sizeof(text), "%s - %.0f fps, %.0f km/h", title.c_str(), fps,
                      scene.ride().speed() * 3.6);
        glfwSetWindowTitle(window, text);
      }
    }
    VKS_CHECK(vkDeviceWaitIdle(context.device()));
    if (capture_buffer.get() != VK_NULL_HANDLE) {
      capture_buffer.invalidate_for_host_reads();
      std::vector<std::uint8_t> rgba(std::size_t{capture_extent.width} * capture_extent.height * 4);
      std::memcpy(rgba.data(), capture_buffer.mapped(), rgba.size());
      if (swapchain.format() == VK_FORMAT_B8G8R8A8_SRGB) {
        for (std::size_t i = 0; i < rgba.size(); i += 4) std::swap(rgba[i], rgba[i + 2]);
      }
      write_png(options.screenshot, rgba, capture_extent.width, capture_extent.height);
      std::cout << "screenshot of the window: "
                << std::filesystem::absolute(options.screenshot).lexically_normal().string()
                << "\n";
    } else if (!options.screenshot.empty()) {
      std::cout << "no screenshot: pass --frames N (the window's last frame is captured)"
                << (swapchain.copyable() ? "" : ", and this swapchain cannot be copied") << "\n";
    }
    std::cout << "window: " << frames << " frames, " << swapchain.present_mode_name() << ", "
              << swapchain.extent().width << "x" << swapchain.extent().height << " at the end, "
              << recreated << " swapchain re-creation(s); "
              << context.bytes_uploaded() - uploaded_at_load
              << " bytes of points or geometry uploaded after loading (mesh rebuilds only)\n";
    imgui.reset();
    for (FrameSlot& slot : slots) {
      vkFreeCommandBuffers(context.device(), context.command_pool(), 1, &slot.commands);
    }
  }
  glfwDestroyWindow(window);
  return validation_status(options, *counter);
}

}  // namespace vks::coaster
