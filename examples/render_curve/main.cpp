// render_curve: vkspline inside someone else's renderer. The application creates its own
// Vulkan instance, device, image, render pass and line pipeline; the engine subdivides a curve
// by screen-space flatness into the application's vertex buffer and writes the indirect draw
// command; the application draws it with vkCmdDrawIndirect and writes a PNG. Headless: no
// window, so it runs on lavapipe.
//
//   render_curve TRACK OUT.png [WIDTH HEIGHT]
//
// The view: the first uniform cubic curve seen from above (+z up): the x-y box of its CPU
// reference at 64 samples a segment (the rows of `vkspline sample -n 64`) centred and scaled to
// 90% of the image; pixel (px, py) = (W/2 + s (x - cx), H/2 - s (y - cy)).
// VKSPLINE_EXAMPLE_VALIDATION=1 turns on the Khronos validation layer: any message it reports
// makes the exit status 3.
#include <vulkan/vulkan.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>
#include <vkspline/vkspline.hpp>

#include "line_frag.h"
#include "line_vert.h"
#include "png.hpp"

namespace {

int validation_messages = 0;

VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT,
                                          VkDebugUtilsMessageTypeFlagsEXT,
                                          const VkDebugUtilsMessengerCallbackDataEXT* data, void*) {
  std::fprintf(stderr, "validation: %s\n", data->pMessage);
  ++validation_messages;
  return VK_FALSE;
}

void check(VkResult result, const char* what) {
  if (result != VK_SUCCESS) {
    std::fprintf(stderr, "render_curve: %s failed (VkResult %d)\n", what, result);
    std::exit(1);
  }
}

// The application's device: the first physical device with a queue family that draws and
// computes (the engine records compute work into the same command buffer as the draw).
struct AppDevice {
  VkInstance instance = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  std::uint32_t family = 0;
  VkQueue queue = VK_NULL_HANDLE;
  VkPhysicalDeviceMemoryProperties memory{};

  explicit AppDevice(bool validation) {
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "render_curve";
    app.apiVersion = VK_API_VERSION_1_2;
    const char* layer = "VK_LAYER_KHRONOS_validation";
    const char* extension = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
    VkDebugUtilsMessengerCreateInfoEXT messages{
        VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    messages.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    messages.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                           VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT;
    messages.pfnUserCallback = on_message;
    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    info.pApplicationInfo = &app;
    if (validation) {
      info.enabledLayerCount = 1;
      info.ppEnabledLayerNames = &layer;
      info.enabledExtensionCount = 1;
      info.ppEnabledExtensionNames = &extension;
    }
    check(vkCreateInstance(&info, nullptr, &instance), "vkCreateInstance");
    if (validation) {
      auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
          vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
      check(create(instance, &messages, nullptr, &messenger), "vkCreateDebugUtilsMessengerEXT");
    }
    std::uint32_t count = 0;
    vkEnumeratePhysicalDevices(instance, &count, nullptr);
    std::vector<VkPhysicalDevice> devices(count);
    vkEnumeratePhysicalDevices(instance, &count, devices.data());
    for (VkPhysicalDevice candidate : devices) {
      std::uint32_t families = 0;
      vkGetPhysicalDeviceQueueFamilyProperties(candidate, &families, nullptr);
      std::vector<VkQueueFamilyProperties> properties(families);
      vkGetPhysicalDeviceQueueFamilyProperties(candidate, &families, properties.data());
      for (std::uint32_t f = 0; f < families && physical == VK_NULL_HANDLE; ++f) {
        const VkQueueFlags both = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
        if ((properties[f].queueFlags & both) == both) physical = candidate, family = f;
      }
      if (physical != VK_NULL_HANDLE) break;
    }
    if (physical == VK_NULL_HANDLE) {
      std::fprintf(stderr, "render_curve: no Vulkan device draws and computes\n");
      std::exit(1);
    }
    const float priority = 1.0f;
    VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queue_info.queueFamilyIndex = family;
    queue_info.queueCount = 1;
    queue_info.pQueuePriorities = &priority;
    VkDeviceCreateInfo device_info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    device_info.queueCreateInfoCount = 1;
    device_info.pQueueCreateInfos = &queue_info;
    check(vkCreateDevice(physical, &device_info, nullptr, &device), "vkCreateDevice");
    vkGetDeviceQueue(device, family, 0, &queue);
    vkGetPhysicalDeviceMemoryProperties(physical, &memory);
  }
  ~AppDevice() {
    vkDestroyDevice(device, nullptr);
    if (messenger != VK_NULL_HANDLE) {
      auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
          vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
      destroy(instance, messenger, nullptr);
    }
    vkDestroyInstance(instance, nullptr);
  }

  VkDeviceMemory allocate(VkMemoryRequirements needs, VkMemoryPropertyFlags flags) const {
    for (std::uint32_t i = 0; i < memory.memoryTypeCount; ++i) {
      if ((needs.memoryTypeBits & (1u << i)) &&
          (memory.memoryTypes[i].propertyFlags & flags) == flags) {
        VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
        info.allocationSize = needs.size;
        info.memoryTypeIndex = i;
        VkDeviceMemory out = VK_NULL_HANDLE;
        check(vkAllocateMemory(device, &info, nullptr, &out), "vkAllocateMemory");
        return out;
      }
    }
    std::fprintf(stderr, "render_curve: no memory type fits\n");
    std::exit(1);
  }
};

struct AppBuffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
};

AppBuffer make_buffer(const AppDevice& app, VkDeviceSize size, VkBufferUsageFlags usage,
                      VkMemoryPropertyFlags flags) {
  AppBuffer out;
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = size;
  info.usage = usage;
  check(vkCreateBuffer(app.device, &info, nullptr, &out.buffer), "vkCreateBuffer");
  VkMemoryRequirements needs;
  vkGetBufferMemoryRequirements(app.device, out.buffer, &needs);
  out.memory = app.allocate(needs, flags);
  vkBindBufferMemory(app.device, out.buffer, out.memory, 0);
  return out;
}

VkShaderModule make_shader(VkDevice device, const std::uint32_t* code, std::size_t bytes) {
  VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  info.codeSize = bytes;
  info.pCode = code;
  VkShaderModule module = VK_NULL_HANDLE;
  check(vkCreateShaderModule(device, &info, nullptr, &module), "vkCreateShaderModule");
  return module;
}

// The line-strip pipeline over GpuVertex (position at byte 8 of 20), one push-constant matrix.
VkPipeline make_pipeline(VkDevice device, VkRenderPass pass, VkPipelineLayout layout,
                         std::uint32_t width, std::uint32_t height) {
  const VkShaderModule vert = make_shader(device, kLine_vert, sizeof(kLine_vert));
  const VkShaderModule frag = make_shader(device, kLine_frag, sizeof(kLine_frag));
  VkPipelineShaderStageCreateInfo stages[2] = {
      {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO},
      {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
  stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  stages[0].module = vert;
  stages[0].pName = "main";
  stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  stages[1].module = frag;
  stages[1].pName = "main";
  const VkVertexInputBindingDescription binding{0, sizeof(vks::gpu::GpuVertex),
                                                VK_VERTEX_INPUT_RATE_VERTEX};
  const VkVertexInputAttributeDescription attribute{
      0, 0, VK_FORMAT_R32G32B32_SFLOAT,
      static_cast<std::uint32_t>(offsetof(vks::gpu::GpuVertex, position))};
  VkPipelineVertexInputStateCreateInfo input{
      VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  input.vertexBindingDescriptionCount = 1;
  input.pVertexBindingDescriptions = &binding;
  input.vertexAttributeDescriptionCount = 1;
  input.pVertexAttributeDescriptions = &attribute;
  VkPipelineInputAssemblyStateCreateInfo assembly{
      VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  assembly.topology = VK_PRIMITIVE_TOPOLOGY_LINE_STRIP;
  const VkViewport viewport{0, 0, float(width), float(height), 0, 1};
  const VkRect2D scissor{{0, 0}, {width, height}};
  VkPipelineViewportStateCreateInfo view{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  view.viewportCount = 1;
  view.pViewports = &viewport;
  view.scissorCount = 1;
  view.pScissors = &scissor;
  VkPipelineRasterizationStateCreateInfo raster{
      VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  raster.polygonMode = VK_POLYGON_MODE_FILL;
  raster.cullMode = VK_CULL_MODE_NONE;
  raster.lineWidth = 1.0f;
  VkPipelineMultisampleStateCreateInfo multisample{
      VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineColorBlendAttachmentState blend{};
  blend.colorWriteMask = 0xF;
  VkPipelineColorBlendStateCreateInfo color{
      VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  color.attachmentCount = 1;
  color.pAttachments = &blend;
  VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  info.stageCount = 2;
  info.pStages = stages;
  info.pVertexInputState = &input;
  info.pInputAssemblyState = &assembly;
  info.pViewportState = &view;
  info.pRasterizationState = &raster;
  info.pMultisampleState = &multisample;
  info.pColorBlendState = &color;
  info.layout = layout;
  info.renderPass = pass;
  VkPipeline pipeline = VK_NULL_HANDLE;
  check(vkCreateGraphicsPipelines(device, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline),
        "vkCreateGraphicsPipelines");
  vkDestroyShaderModule(device, vert, nullptr);
  vkDestroyShaderModule(device, frag, nullptr);
  return pipeline;
}

// The documented top view (see the header comment), as a Vulkan clip transform:
// x_ndc = 2 s (x - cx) / W, y_ndc = -2 s (y - cy) / H, z_ndc = 0.5.
glm::dmat4 top_view(const vks::Curve& curve, const vks::CurveSpec& spec, std::uint32_t width,
                    std::uint32_t height) {
  const vks::ReferenceEvaluator reference(vks::make_spline(curve, spec));
  vks::Vec3 lo = reference.at(0, 0.0).position, hi = lo;
  for (std::size_t k = 0; k < reference.segment_count(); ++k) {
    for (int j = 0; j <= 64; ++j) {
      const vks::Vec3 p = reference.at(k, j / 64.0).position;
      lo = glm::min(lo, p), hi = glm::max(hi, p);
    }
  }
  const double extent_x = std::max(hi.x - lo.x, 1e-12), extent_y = std::max(hi.y - lo.y, 1e-12);
  const double s = 0.9 * std::min(width / extent_x, height / extent_y);
  const double cx = 0.5 * (lo.x + hi.x), cy = 0.5 * (lo.y + hi.y);
  glm::dmat4 m(0.0);
  m[0][0] = 2.0 * s / width;
  m[1][1] = -2.0 * s / height;
  m[3][0] = -2.0 * s * cx / width;
  m[3][1] = 2.0 * s * cy / height;
  m[3][2] = 0.5;
  m[3][3] = 1.0;
  return m;
}

}  // namespace

int main(int argc, char** argv) try {
  if (argc < 3) return std::fprintf(stderr, "usage: render_curve TRACK OUT.png [W H]\n"), 2;
  const std::uint32_t width = argc > 4 ? std::stoul(argv[3]) : 512;
  const std::uint32_t height = argc > 4 ? std::stoul(argv[4]) : 512;
  const vks::Track track = vks::load_track(argv[1]);
  const auto curve = std::find_if(track.curves.begin(), track.curves.end(),
                                  [](const vks::Curve& c) { return c.as<vks::UniformCubic>(); });
  if (curve == track.curves.end())
    throw vks::Error(vks::ErrorCode::BadInput, "no uniform cubic curve");
  const vks::CurveSpec spec = curve->as<vks::UniformCubic>()->spec;

  const char* validation_env = std::getenv("VKSPLINE_EXAMPLE_VALIDATION");
  AppDevice app(validation_env != nullptr && std::string(validation_env) == "1");
  {
    // The engine on the application's device: it creates a command pool and its pipelines,
    // nothing else of the device is its own.
    vks::gpu::Context engine(vks::gpu::ExternalDevice{.instance = app.instance,
                                                      .physical_device = app.physical,
                                                      .device = app.device,
                                                      .queue_family = app.family,
                                                      .queue = app.queue});
    const vks::gpu::ResidentCurve points(engine, curve->points);  // uploaded once
    vks::gpu::Subdivider subdivider(engine);

    // The application's buffers and image.
    const std::uint64_t capacity = 1 << 16;
    const AppBuffer vertices =
        make_buffer(app, vks::gpu::Subdivider::vertex_buffer_bytes(capacity),
                    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT,
                    VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    const VkDeviceSize image_bytes = VkDeviceSize{width} * height * 4;
    const AppBuffer pixels =
        make_buffer(app, image_bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                    VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
    VkImageCreateInfo image_info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    image_info.imageType = VK_IMAGE_TYPE_2D;
    image_info.format = VK_FORMAT_R8G8B8A8_UNORM;
    image_info.extent = {width, height, 1};
    image_info.mipLevels = 1;
    image_info.arrayLayers = 1;
    image_info.samples = VK_SAMPLE_COUNT_1_BIT;
    image_info.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    VkImage image = VK_NULL_HANDLE;
    check(vkCreateImage(app.device, &image_info, nullptr, &image), "vkCreateImage");
    VkMemoryRequirements image_needs;
    vkGetImageMemoryRequirements(app.device, image, &image_needs);
    const VkDeviceMemory image_memory =
        app.allocate(image_needs, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    vkBindImageMemory(app.device, image, image_memory, 0);
    VkImageViewCreateInfo view_info{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    view_info.image = image;
    view_info.viewType = VK_IMAGE_VIEW_TYPE_2D;
    view_info.format = image_info.format;
    view_info.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VkImageView view = VK_NULL_HANDLE;
    check(vkCreateImageView(app.device, &view_info, nullptr, &view), "vkCreateImageView");

    // Render pass: clear, draw, then the image is ready to copy (final layout TRANSFER_SRC).
    VkAttachmentDescription attachment{};
    attachment.format = image_info.format;
    attachment.samples = VK_SAMPLE_COUNT_1_BIT;
    attachment.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    attachment.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    attachment.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    attachment.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    attachment.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    attachment.finalLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    const VkAttachmentReference color_ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription subpass{};
    subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    subpass.colorAttachmentCount = 1;
    subpass.pColorAttachments = &color_ref;
    // The attachment's writes before the copy that follows the pass.
    VkSubpassDependency after{};
    after.srcSubpass = 0;
    after.dstSubpass = VK_SUBPASS_EXTERNAL;
    after.srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    after.srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    after.dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
    after.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
    VkRenderPassCreateInfo pass_info{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    pass_info.attachmentCount = 1;
    pass_info.pAttachments = &attachment;
    pass_info.subpassCount = 1;
    pass_info.pSubpasses = &subpass;
    pass_info.dependencyCount = 1;
    pass_info.pDependencies = &after;
    VkRenderPass pass = VK_NULL_HANDLE;
    check(vkCreateRenderPass(app.device, &pass_info, nullptr, &pass), "vkCreateRenderPass");
    VkFramebufferCreateInfo framebuffer_info{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    framebuffer_info.renderPass = pass;
    framebuffer_info.attachmentCount = 1;
    framebuffer_info.pAttachments = &view;
    framebuffer_info.width = width;
    framebuffer_info.height = height;
    framebuffer_info.layers = 1;
    VkFramebuffer framebuffer = VK_NULL_HANDLE;
    check(vkCreateFramebuffer(app.device, &framebuffer_info, nullptr, &framebuffer),
          "vkCreateFramebuffer");
    const VkPushConstantRange push{VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof(float) * 16};
    VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layout_info.pushConstantRangeCount = 1;
    layout_info.pPushConstantRanges = &push;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    check(vkCreatePipelineLayout(app.device, &layout_info, nullptr, &layout),
          "vkCreatePipelineLayout");
    const VkPipeline pipeline = make_pipeline(app.device, pass, layout, width, height);

    // One command buffer: the engine's subdivision, then the application's draw and copy.
    VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool_info.queueFamilyIndex = app.family;
    VkCommandPool pool = VK_NULL_HANDLE;
    check(vkCreateCommandPool(app.device, &pool_info, nullptr, &pool), "vkCreateCommandPool");
    VkCommandBufferAllocateInfo allocate{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    allocate.commandPool = pool;
    allocate.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    allocate.commandBufferCount = 1;
    VkCommandBuffer cb = VK_NULL_HANDLE;
    check(vkAllocateCommandBuffers(app.device, &allocate, &cb), "vkAllocateCommandBuffers");
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    check(vkBeginCommandBuffer(cb, &begin), "vkBeginCommandBuffer");

    const glm::dmat4 view_projection = top_view(*curve, spec, width, height);
    vks::SubdivisionOptions options;
    options.mode = vks::SubdivisionMode::ScreenFlatness;
    options.tolerance = 0.25;  // pixels
    options.screen.view_projection = view_projection;
    options.screen.viewport_width = width;
    options.screen.viewport_height = height;
    // Recorded, not run: its barriers make the vertices and the draw command visible to the draw.
    const vks::gpu::RecordedPolyline polyline = subdivider.record(
        cb, {points, spec}, options, {.vertices = vertices.buffer, .capacity = capacity});

    const VkClearValue clear{{{0.04f, 0.05f, 0.08f, 1.0f}}};
    VkRenderPassBeginInfo pass_begin{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    pass_begin.renderPass = pass;
    pass_begin.framebuffer = framebuffer;
    pass_begin.renderArea = {{0, 0}, {width, height}};
    pass_begin.clearValueCount = 1;
    pass_begin.pClearValues = &clear;
    vkCmdBeginRenderPass(cb, &pass_begin, VK_SUBPASS_CONTENTS_INLINE);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
    // The vertices are relative to the curve's origin: fold it into the matrix in double.
    const glm::mat4 matrix(vks::relative_to_origin(view_projection, polyline.origin()));
    vkCmdPushConstants(cb, layout, VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof(matrix), &matrix);
    const VkDeviceSize offset = 0;
    vkCmdBindVertexBuffers(cb, 0, 1, &vertices.buffer, &offset);
    vkCmdDrawIndirect(cb, polyline.indirect_buffer(), 0, 1, 0);
    vkCmdEndRenderPass(cb);
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {width, height, 1};
    vkCmdCopyImageToBuffer(cb, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, pixels.buffer, 1,
                           &copy);
    VkMemoryBarrier to_host{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    to_host.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    to_host.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1,
                         &to_host, 0, nullptr, 0, nullptr);
    check(vkEndCommandBuffer(cb), "vkEndCommandBuffer");

    VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence fence = VK_NULL_HANDLE;
    check(vkCreateFence(app.device, &fence_info, nullptr, &fence), "vkCreateFence");
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cb;
    check(vkQueueSubmit(app.queue, 1, &submit, fence), "vkQueueSubmit");
    check(vkWaitForFences(app.device, 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");

    const vks::gpu::layout::SubdivideHeader header = polyline.read_header();
    std::vector<std::uint8_t> rgba(image_bytes);
    void* mapped = nullptr;
    check(vkMapMemory(app.device, pixels.memory, 0, image_bytes, 0, &mapped), "vkMapMemory");
    std::memcpy(rgba.data(), mapped, image_bytes);
    vkUnmapMemory(app.device, pixels.memory);
    if (!write_png(argv[2], width, height, rgba)) {
      throw vks::Error(vks::ErrorCode::BadInput, std::string("cannot write ") + argv[2]);
    }
    std::printf(
        "render_curve: %s: %u vertices drawn (of %llu) at %.2f px flatness, %ux%u, wrote %s\n",
        curve->name.c_str(), header.vertex_count, static_cast<unsigned long long>(header.total),
        options.tolerance, width, height, argv[2]);

    vkDestroyFence(app.device, fence, nullptr);
    vkDestroyCommandPool(app.device, pool, nullptr);
    vkDestroyPipeline(app.device, pipeline, nullptr);
    vkDestroyPipelineLayout(app.device, layout, nullptr);
    vkDestroyFramebuffer(app.device, framebuffer, nullptr);
    vkDestroyRenderPass(app.device, pass, nullptr);
    vkDestroyImageView(app.device, view, nullptr);
    vkDestroyImage(app.device, image, nullptr);
    vkFreeMemory(app.device, image_memory, nullptr);
    for (const AppBuffer& b : {vertices, pixels}) {
      vkDestroyBuffer(app.device, b.buffer, nullptr);
      vkFreeMemory(app.device, b.memory, nullptr);
    }
  }  // the engine's objects go before the application's device
  return validation_messages == 0 ? 0 : 3;
} catch (const vks::Error& error) {
  std::fprintf(stderr, "render_curve: %s\n", error.what());
  return vks::exit_status(error.code());  // 2: bad input or a limit, 1: the rest
}
