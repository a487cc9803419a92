#include "panel.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_vulkan.h>

#include <array>
#include <stdexcept>
#include <vector>

#include "controls.hpp"
#include "glfw_window.hpp"
#include "scene.hpp"
#include "swapchain.hpp"
#include "track_mesh.hpp"
#include "vkspline/core/basis.hpp"
#include "vkspline/gpu/context.hpp"
#include "vkspline/gpu/error.hpp"

namespace vks::coaster {
namespace {

void check_imgui_vk(VkResult result) {
  if (result != VK_SUCCESS)
    gpu::throw_vulkan_error(result, "ImGui Vulkan backend", __FILE__, __LINE__);
}

// Room for ImGui's font texture and a few more images; ImGui frees its own sets.
constexpr VkDescriptorPoolSize kImguiPoolSize{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 16};

// The bases a curve of n points can be ridden as.
std::vector<BasisType> usable_bases(std::size_t n, bool closed) {
  std::vector<BasisType> out;
  for (BasisType b : kAllBases) {
    if (!point_count_error(b, n, closed)) out.push_back(b);
  }
  return out;
}

void draw_ride_status(const Scene& scene, const TrackMesh& mesh, const PanelStatus& status) {
  const Ride& ride = scene.ride();
  ImGui::Text("%s / %s", scene.track_name().c_str(), scene.curve_name().c_str());
  ImGui::Text("speed  %6.1f km/h (%5.1f m/s)", ride.speed() * 3.6, ride.speed());
  ImGui::Text("height %6.1f m   at %6.1f / %.1f m, lap %llu", ride.height(), ride.s(),
              scene.path().length(), static_cast<unsigned long long>(ride.laps()));
  ImGui::Text("%.1f fps (%.2f ms), %s", status.fps, status.frame_ms, status.present_mode);
  ImGui::Text("mesh %u triangles, %zu segments", mesh.triangle_count(), scene.segment_count());
}

// The curve's basis, tension, closure and tolerance: a change asks for a rebuild.
void draw_curve_controls(Controls& c, const Scene& scene, const std::string& error) {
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
}

void draw_ride_controls(Controls& c) {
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
}

}  // namespace

Panel::ImGuiState::ImGuiState() {
  IMGUI_CHECKVERSION();
  context_ = ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini beside wherever it runs
  ImGui::StyleColorsDark();
}

Panel::ImGuiState::~ImGuiState() {
  ImGui::DestroyContext(context_);
}

Panel::PlatformBackend::PlatformBackend(GLFWwindow* window) {
  if (!ImGui_ImplGlfw_InitForVulkan(window, true))
    throw std::runtime_error("Dear ImGui's GLFW backend failed to start");
}

Panel::PlatformBackend::~PlatformBackend() {
  ImGui_ImplGlfw_Shutdown();
}

Panel::RendererBackend::RendererBackend(gpu::Context& context, const Swapchain& swapchain,
                                        VkDescriptorPool pool) {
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
  if (!ImGui_ImplVulkan_Init(&init, swapchain.render_pass()))
    throw std::runtime_error("Dear ImGui's Vulkan backend failed to start");
}

Panel::RendererBackend::~RendererBackend() {
  ImGui_ImplVulkan_Shutdown();
}

Panel::Panel(const GlfwWindow& window, gpu::Context& context, const Swapchain& swapchain)
    : pool_(context, kImguiPoolSize.descriptorCount, std::span(&kImguiPoolSize, 1),
            VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT),
      platform_(window.get()),
      renderer_(context, swapchain, pool_.get()) {
  context.submit_and_wait(
      [](VkCommandBuffer commands) { ImGui_ImplVulkan_CreateFontsTexture(commands); });
  ImGui_ImplVulkan_DestroyFontUploadObjects();
}

void Panel::resize(const Swapchain& swapchain) {
  ImGui_ImplVulkan_SetMinImageCount(swapchain.min_image_count());
}

void Panel::build(Controls& controls, const Scene& scene, const TrackMesh& mesh,
                  const PanelStatus& status) {
  ImGui_ImplVulkan_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  if (controls.show_panel) {
    ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowBgAlpha(0.8f);
    ImGui::Begin("vkspline coaster", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
    draw_ride_status(scene, mesh, status);
    ImGui::Separator();
    draw_curve_controls(controls, scene, status.rebuild_error);
    ImGui::Separator();
    draw_ride_controls(controls);
    ImGui::End();
  }
  ImGui::Render();
}

void Panel::record(VkCommandBuffer commands) const {
  ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), commands);
}

}  // namespace vks::coaster
