#include "gpu/tessellator.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <glm/matrix.hpp>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include "core/basis.hpp"
#include "core/error.hpp"
#include "gpu/buffer.hpp"
#include "gpu/commands.hpp"
#include "gpu/context.hpp"
#include "gpu/curve_constants.hpp"
#include "gpu/error.hpp"
#include "gpu/graphics.hpp"
#include "gpu/memory.hpp"
#include "gpu/natural_solver.hpp"
#include "gpu/pipeline.hpp"
#include "gpu/resident_curve.hpp"
#include "gpu/unique.hpp"

// The generated headers define internal-linkage arrays: include them in this file only.
#include "spirv/tess_count_comp.h"
#include "spirv/tess_curve_capture_tese.h"
#include "spirv/tess_curve_render_tese.h"
#include "spirv/tess_curve_tesc.h"
#include "spirv/tess_gather_vert.h"
#include "spirv/tess_shade_frag.h"
#include "spirv/tess_tube_capture_tese.h"
#include "spirv/tess_tube_render_tese.h"
#include "spirv/tess_tube_tesc.h"

namespace vks::gpu {

// The C++ view of the shared structs must match their std430 layout in GLSL.
namespace tess_layout_checks {
using layout::TessBatch;
using layout::TessParams;
using layout::TessSegment;
static_assert(offsetof(TessParams, bezier_rows) == 64);
static_assert(offsetof(TessParams, screen_view_projection) == 128);
static_assert(offsetof(TessParams, view_projection) == 192);
static_assert(offsetof(TessParams, gather_offsets) == 256);
static_assert(offsetof(TessParams, up) == 272);
static_assert(offsetof(TessParams, color) == 288);
static_assert(offsetof(TessParams, gather_stride) == 304);
static_assert(offsetof(TessParams, mode) == 320);
static_assert(offsetof(TessParams, screen_half_width) == 336);
static_assert(offsetof(TessParams, max_level) == 348);
static_assert(offsetof(TessParams, tube) == 364);
static_assert(offsetof(TessParams, piece_lines) == 368);
static_assert(sizeof(TessParams) == 384, "std430 rounds the struct to 16 bytes");
static_assert(sizeof(TessSegment) == 8);
static_assert(sizeof(TessBatch) == 32 && offsetof(TessBatch, slot_count) == 16);
static_assert(sizeof(TessVertex) == 32 && offsetof(TessVertex, derivative) == 20);
static_assert(sizeof(TubeVertex) == 36 && offsetof(TubeVertex, normal) == 24);
static_assert(sizeof(glm::mat4) == 64);
// The first four fields of a batch are its indirect draw.
static_assert(sizeof(VkDrawIndirectCommand) == 16);
static_assert(VKS_SPEED_BOUND_PIECES == kSpeedBoundPieces, "bounds.glsl mirrors subdivision.hpp");
}  // namespace tess_layout_checks

namespace {

constexpr std::uint32_t kMinProfileVertices = 3;

// Set 0 of the graphics pipelines, binding by binding (VKS_TESS_BINDING_*).
using TessBindings = std::array<VkDescriptorBufferInfo, VKS_TESS_BINDING_COUNT>;
constexpr VkFormat kColorFormat = VK_FORMAT_R8G8B8A8_UNORM;

// Every shader stage that reads the tessellation buffers.
constexpr VkShaderStageFlags kGraphicsStages =
    VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT |
    VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
constexpr VkPipelineStageFlags kGeometryStages =
    VK_PIPELINE_STAGE_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_TESSELLATION_CONTROL_SHADER_BIT |
    VK_PIPELINE_STAGE_TESSELLATION_EVALUATION_SHADER_BIT;

// The control and evaluation shaders of one domain and mode.
struct StageCode {
  std::span<const std::uint32_t> control;
  std::span<const std::uint32_t> evaluation;
};

// A patch pipeline: vertex pulling, 4-point patches, one of the two domains. Capture
// pipelines discard rasterization (their evaluation shader writes the capture buffer).
UniquePipeline create_patch_pipeline(VkDevice device, VkPipelineLayout layout, VkRenderPass pass,
                                     const StageCode& code, bool capture) {
  GraphicsPipelineSpec spec;
  spec.vertex_spirv = kTessGatherVert;
  spec.tess_control_spirv = code.control;
  spec.tess_evaluation_spirv = code.evaluation;
  spec.patch_control_points = 4;  // the four rows of G
  spec.rasterizer_discard = capture;
  if (!capture) spec.fragment_spirv = kTessShadeFrag;  // none when nothing is rasterized
  spec.cull = VK_CULL_MODE_NONE;  // tubes are seen from inside near the camera too
  spec.depth_compare = VK_COMPARE_OP_LESS_OR_EQUAL;
  return make_graphics_pipeline(device, layout, pass, spec);
}

VkFormat choose_depth_format(VkPhysicalDevice physical) {
  // D32_SFLOAT where it can be a depth attachment; D16_UNORM always can.
  VkFormatProperties properties{};
  vkGetPhysicalDeviceFormatProperties(physical, VK_FORMAT_D32_SFLOAT, &properties);
  if (properties.optimalTilingFeatures & VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT) {
    return VK_FORMAT_D32_SFLOAT;
  }
  return VK_FORMAT_D16_UNORM;
}

std::uint64_t align_up(std::uint64_t value, std::uint64_t alignment) {
  return (value + alignment - 1) / alignment * alignment;
}

// A float32 copy of a positive length or tolerance; refuses values float cannot hold, which
// would divide by zero or infinity on the GPU.
float positive_float(double value, const char* what) {
  const auto f = static_cast<float>(value);
  if (!(f > 0.0f) || !std::isfinite(f)) {
    throw std::invalid_argument(std::string(what) + " " + std::to_string(value) +
                                " is not a positive float32 (the GPU computes in float)");
  }
  return f;
}

// Each corner twice, once per face, with that face's outward normal (hard edges).
std::vector<glm::dvec4> polygon_profile(const std::vector<glm::dvec2>& corners) {
  std::vector<glm::dvec4> out;
  for (std::size_t e = 0; e < corners.size(); ++e) {
    const glm::dvec2 a = corners[e];
    const glm::dvec2 b = corners[(e + 1) % corners.size()];
    const glm::dvec2 edge = b - a;
    const glm::dvec2 normal = glm::dvec2(edge.y, -edge.x) / std::hypot(edge.x, edge.y);
    out.emplace_back(a, normal);
    out.emplace_back(b, normal);
  }
  return out;
}

}  // namespace

std::vector<glm::dvec4> tube_profile(const TubeOptions& tube) {
  if (!(tube.radius > 0.0) || !std::isfinite(tube.radius)) {
    throw std::invalid_argument("the tube radius must be a positive finite number");
  }
  if (!std::isfinite(tube.offset.x) || !std::isfinite(tube.offset.y)) {
    throw std::invalid_argument("the tube offset must be finite");
  }
  const double r = tube.radius;
  std::vector<glm::dvec4> out;
  switch (tube.shape) {
    case ProfileShape::Circle:
      if (tube.sides < kMinProfileVertices) {
        throw std::invalid_argument("a circular tube needs at least 3 sides");
      }
      for (std::uint32_t j = 0; j < tube.sides; ++j) {
        const double angle = 2.0 * std::numbers::pi * j / tube.sides;
        out.emplace_back(r * std::cos(angle), r * std::sin(angle), std::cos(angle),
                         std::sin(angle));
      }
      break;
    case ProfileShape::Square:
      out = polygon_profile({{r, -r}, {r, r}, {-r, r}, {-r, -r}});
      break;
    case ProfileShape::Rail: {
      // A T: the head (2r wide, r/2 thick) on top, the web (r/2 wide) below, 2r tall,
      // counter-clockwise in (side, up).
      const double web = 0.25 * r;
      const double under_head = 0.5 * r;
      out = polygon_profile({{web, -r},
                             {web, under_head},
                             {r, under_head},
                             {r, r},
                             {-r, r},
                             {-r, under_head},
                             {-web, under_head},
                             {-web, -r}});
      break;
    }
  }
  for (glm::dvec4& v : out) {
    v.x += tube.offset.x;
    v.y += tube.offset.y;
  }
  return out;
}

std::vector<TessVertex> CurveCapture::polyline() const {
  std::vector<TessVertex> out;
  for (std::size_t k = 0; k < counts.size(); ++k) {
    for (std::uint32_t i = 0; i < counts[k]; ++i) out.push_back(at(k, i));
  }
  if (!closed && !counts.empty()) out.push_back(at(counts.size() - 1, counts.back()));
  return out;
}

struct Tessellator::Pipelines {
  ComputePipeline count;
  NaturalSolver natural;
  VkFormat depth_format = VK_FORMAT_UNDEFINED;
  UniqueDescriptorSetLayout set_layout;
  UniquePipelineLayout layout;
  UniqueRenderPass capture_pass;
  UniqueRenderPass render_pass;
  UniquePipeline curve_capture;
  UniquePipeline tube_capture;
  UniquePipeline curve_render;
  UniquePipeline tube_render;
  Buffer dummy;  // bound where a call has no profile, frames or capture buffer

  explicit Pipelines(Context& context)
      : count(context, kTessCountComp, VKS_TESS_BINDING_COUNT, 0), natural(context) {}
};

// What one call draws, decided on the host.
struct Tessellator::Plan {
  layout::TessParams params{};
  std::uint32_t segments = 0;
  std::uint32_t batches = 0;
  bool natural = false;
  bool closed = false;
  bool tube = false;
  std::uint32_t ring = 1;               // records per capture slot: R + 1 for tubes
  std::vector<glm::dvec4> profile;      // tubes
  std::vector<glm::vec4> knot_normals;  // tubes with the engine's frame
  std::uint64_t max_vertices = 0;
};

// The per-call buffers: parameters, the count pass's outputs, the tube's inputs.
struct Tessellator::Prepared {
  Buffer params;
  Buffer segments;  // TessSegment[S], host-readable for capture
  Buffer batches;   // TessBatch[B]: the indirect draws
  Buffer profile;
  Buffer frames;
  DescriptorPool compute_descriptors;  // the count pass's set and the natural solve's
  VkDescriptorSet compute_set = VK_NULL_HANDLE;
  const ResidentCurve* curve = nullptr;
  VkBuffer source = VK_NULL_HANDLE;
  bool solved = false;  // the source is current (after the first recorded count pass)

  explicit Prepared(Context& context) : compute_descriptors(context, 2, 2 * 8) {}

  // The graphics set's buffers, whole, with `dummy` for those this call has none of (the
  // capture binding too: allocate_graphics_sets puts each draw's range there). Call once the
  // source is current.
  TessBindings bindings(VkBuffer dummy) const {
    const auto whole = [](VkBuffer buffer) {
      return VkDescriptorBufferInfo{buffer, 0, VK_WHOLE_SIZE};
    };
    return {whole(source),
            whole(params.get()),
            whole(segments.get()),
            whole(batches.get()),
            whole(dummy),
            whole(profile.get() ? profile.get() : dummy),
            whole(frames.get() ? frames.get() : dummy)};
  }
};

Tessellator::Tessellator(Context& context, const TessellatorOptions& options) : context_(&context) {
  VkPhysicalDeviceFeatures features{};
  vkGetPhysicalDeviceFeatures(context.physical_device(), &features);
  if (!features.tessellationShader || !features.vertexPipelineStoresAndAtomics) {
    throw NoDeviceError(VK_ERROR_FEATURE_NOT_PRESENT,
                        "the tessellation path needs tessellationShader and "
                        "vertexPipelineStoresAndAtomics, which " +
                            context.device_info().name + " lacks: use the compute backend");
  }
  std::uint32_t family_count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(context.physical_device(), &family_count, nullptr);
  std::vector<VkQueueFamilyProperties> families(family_count);
  vkGetPhysicalDeviceQueueFamilyProperties(context.physical_device(), &family_count,
                                           families.data());
  if (context.queue_family() >= family_count ||
      (families[context.queue_family()].queueFlags & VK_QUEUE_GRAPHICS_BIT) == 0) {
    throw NoDeviceError(VK_ERROR_FEATURE_NOT_PRESENT,
                        "the context's queue family " + std::to_string(context.queue_family()) +
                            " cannot draw (no VK_QUEUE_GRAPHICS_BIT): the tessellation path "
                            "needs a graphics queue");
  }
  const std::uint32_t device_level = context.limits().maxTessellationGenerationLevel;
  max_level_ = options.max_level == 0 ? device_level : std::min(options.max_level, device_level);
  if (max_level_ < 2) throw std::invalid_argument("TessellatorOptions::max_level must be >= 2");
  max_patch_vertices_ = options.max_patch_vertices;
  if (max_patch_vertices_ == 0 && context.device_info().type == VK_PHYSICAL_DEVICE_TYPE_CPU) {
    max_patch_vertices_ = kCpuPatchVertices;
  }

  const VkDevice device = context.device();
  pipelines_ = std::make_unique<Pipelines>(context);
  Pipelines& p = *pipelines_;
  p.depth_format = choose_depth_format(context.physical_device());

  p.set_layout = make_set_layout(device, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VKS_TESS_BINDING_COUNT,
                                 kGraphicsStages);
  p.layout = make_pipeline_layout(device, p.set_layout.get());
  const VkPipelineLayout pipeline_layout = p.layout.get();

  p.capture_pass = make_attachmentless_render_pass(device);
  // Colour (cleared, then read back by a copy) and depth (cleared, discarded).
  p.render_pass =
      make_render_pass(device, kColorFormat, p.depth_format, ColorDestination::Readback);
  const VkRenderPass capture = p.capture_pass.get();
  const VkRenderPass render = p.render_pass.get();
  p.curve_capture = create_patch_pipeline(device, pipeline_layout, capture,
                                          {kTessCurveTesc, kTessCurveCaptureTese}, true);
  p.tube_capture = create_patch_pipeline(device, pipeline_layout, capture,
                                         {kTessTubeTesc, kTessTubeCaptureTese}, true);
  p.curve_render = create_patch_pipeline(device, pipeline_layout, render,
                                         {kTessCurveTesc, kTessCurveRenderTese}, false);
  p.tube_render = create_patch_pipeline(device, pipeline_layout, render,
                                        {kTessTubeTesc, kTessTubeRenderTese}, false);
  p.dummy = Buffer(context, 64, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::DeviceLocal);
}

Tessellator::~Tessellator() = default;

Tessellator::Plan Tessellator::plan(const ResidentCurve& curve, const CurveSpec& spec,
                                    const SubdivisionOptions& options,
                                    const TubeOptions* tube) const {
  if (&curve.context() != context_) {
    throw std::invalid_argument("the resident curve belongs to another gpu::Context");
  }
  const std::size_t n = curve.point_count();
  if (auto error = point_count_error(spec.basis, n, spec.closed)) throw SplineError(*error);
  if (!std::isfinite(spec.tension)) throw SplineError("the tension must be a finite number");
  if (options.mode == SubdivisionMode::Recursive) {
    throw std::invalid_argument(
        "the tessellation path has no recursive mode (a patch's level is chosen in closed "
        "form): use --max-length or --tolerance, or the cpu/gpu backends for --recursive");
  }
  validate(options);

  Plan p;
  const std::size_t segments = segment_count(spec.basis, n, spec.closed);
  // gl_VertexIndex = 4 k + r must fit in 32 bits.
  if (segments > (std::numeric_limits<std::uint32_t>::max() >> 2)) {
    throw std::length_error("too many segments for one tessellated draw list");
  }
  p.segments = static_cast<std::uint32_t>(segments);
  p.batches = (p.segments + VKS_TESS_BATCH_SEGMENTS - 1) / VKS_TESS_BATCH_SEGMENTS;
  if (p.batches > context_->limits().maxComputeWorkGroupCount[0]) {
    throw std::length_error(std::to_string(segments) +
                            " segments need more count-pass workgroups than the device allows");
  }
  p.natural = spec.basis == BasisType::Natural;
  p.closed = spec.closed;
  p.tube = tube != nullptr;
  p.max_vertices = options.max_vertices;

  layout::TessParams& t = p.params;
  // The same constants as gpu::Subdivider, so both GPU paths see the same Bezier points and
  // count alike.
  write_curve_constants(t, curve_constants(spec, n));
  t.segment_count = p.segments;
  t.closed = spec.closed ? 1u : 0u;
  t.max_level = max_level_;
  // Isolines per patch: as many as the budget allows at the longest line (max_level steps).
  t.piece_lines = max_level_;
  if (max_patch_vertices_ > 0) {
    t.piece_lines = std::clamp(max_patch_vertices_ / (max_level_ + 1), 1u, max_level_);
  }
  t.piece_steps = max_level_;
  t.screen_view_projection = glm::mat4(1.0f);
  t.view_projection = glm::mat4(1.0f);
  t.screen_half_width = t.screen_half_height = 1.0f;
  t.max_length = t.tolerance = t.fallback_tolerance = 1.0f;
  switch (options.mode) {
    case SubdivisionMode::MaxLength:
      t.mode = VKS_TESS_MODE_MAX_LENGTH;
      t.max_length = positive_float(options.length, "the maximum line length");
      break;
    case SubdivisionMode::Flatness:
      t.mode = VKS_TESS_MODE_FLATNESS;
      t.tolerance = positive_float(options.tolerance, "the tolerance");
      break;
    case SubdivisionMode::ScreenFlatness:
      t.mode = VKS_TESS_MODE_SCREEN_FLATNESS;
      t.tolerance = positive_float(options.tolerance, "the screen tolerance (pixels)");
      t.fallback_tolerance =
          positive_float(options.screen.fallback_tolerance, "the fallback tolerance");
      t.screen_view_projection = glm::mat4(options.screen.view_projection);
      // As the subdivider rounds them, so both paths count alike.
      t.screen_half_width =
          positive_float(0.5 * options.screen.viewport_width, "half the viewport width");
      t.screen_half_height =
          positive_float(0.5 * options.screen.viewport_height, "half the viewport height");
      t.min_w = static_cast<float>(options.screen.min_w);
      break;
    case SubdivisionMode::Recursive:
      break;  // refused above
  }

  if (tube) {
    p.profile = tube_profile(*tube);
    if (p.profile.size() > max_level_) {
      throw std::invalid_argument(
          "the tube's cross-section has " + std::to_string(p.profile.size()) +
          " vertices, more than the patch limit of " + std::to_string(max_level_));
    }
    p.ring = static_cast<std::uint32_t>(p.profile.size()) + 1;
    if (max_patch_vertices_ > 0) {
      // (steps + 1) rings of R + 1 vertices per patch; a piece takes at least 2 steps.
      t.piece_steps = std::clamp(max_patch_vertices_ / p.ring, 3u, max_level_ + 1) - 1;
    }
    t.tube = 1;
    t.profile_count = static_cast<std::uint32_t>(p.profile.size());
    // Every basis but Bezier shares its tangent at a knot by construction (Catmull-Rom,
    // B-spline and Natural are C1 or C2, Hermite reads the same tangent point).
    t.shared_end_tangent = spec.basis == BasisType::Bezier ? 0u : 1u;
    const glm::dvec3 up = tube->up;
    if (!std::isfinite(up.x) || !std::isfinite(up.y) || !std::isfinite(up.z) ||
        glm::dot(up, up) == 0.0) {
      throw std::invalid_argument("the tube's up vector must be finite and non-zero");
    }
    t.up = glm::vec4(glm::vec3(up), 0.0f);
    t.frame_mode = VKS_TESS_FRAME_UP;
    if (!tube->knot_normals.empty()) {
      const std::size_t knots = p.segments + (spec.closed ? 0 : 1);
      if (tube->knot_normals.size() != knots) {
        throw std::invalid_argument("a tube of " + std::to_string(p.segments) + " segments needs " +
                                    std::to_string(knots) + " knot normals, got " +
                                    std::to_string(tube->knot_normals.size()));
      }
      for (const Vec3& normal : tube->knot_normals) {
        if (!std::isfinite(normal.x) || !std::isfinite(normal.y) || !std::isfinite(normal.z)) {
          throw std::invalid_argument("the knot normals must be finite");
        }
        p.knot_normals.emplace_back(glm::vec3(normal), 0.0f);
      }
      t.frame_mode = VKS_TESS_FRAME_KNOT_NORMALS;
    }
  }
  return p;
}

Tessellator::Prepared Tessellator::prepare(const ResidentCurve& curve, const Plan& plan,
                                           bool host_reads) {
  Context& context = *context_;
  Prepared out(context);
  // Small host-written inputs live in host-visible memory: the submission makes the writes
  // visible, no staging copy (and nothing counted as uploaded: the points stay resident).
  auto host_buffer = [&](const void* data, VkDeviceSize bytes) {
    Buffer buffer(context, std::max<VkDeviceSize>(bytes, 16), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                  MemoryUse::Upload);
    std::memcpy(buffer.mapped(), data, bytes);
    buffer.flush_host_writes();
    return buffer;
  };
  out.params = host_buffer(&plan.params, sizeof(plan.params));
  std::vector<glm::vec4> profile;
  for (const glm::dvec4& v : plan.profile) profile.emplace_back(v);
  if (!profile.empty())
    out.profile = host_buffer(profile.data(), profile.size() * sizeof(glm::vec4));
  if (!plan.knot_normals.empty()) {
    out.frames =
        host_buffer(plan.knot_normals.data(), plan.knot_normals.size() * sizeof(glm::vec4));
  }
  // Capture reads the counts back to size its buffer; a frame never does.
  const MemoryUse plan_memory = host_reads ? MemoryUse::Readback : MemoryUse::DeviceLocal;
  out.segments = Buffer(context, std::uint64_t{plan.segments} * sizeof(layout::TessSegment),
                        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, plan_memory);
  out.batches =
      Buffer(context, std::uint64_t{plan.batches} * sizeof(layout::TessBatch),
             VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT, plan_memory);
  out.curve = &curve;
  out.source = curve.points_buffer();
  return out;
}

namespace {

// Everything earlier in the queue (uploads, earlier frames' draws and copies) before
// anything this command buffer does: the inputs' writes visible to every stage that reads
// them, and no write here overtakes an earlier read (the buffers are reused across frames).
void prologue_barrier(VkCommandBuffer commands) {
  memory_barrier(commands,
                 VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT |
                     VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT | kGeometryStages |
                     VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT,
                 VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_SHADER_WRITE_BIT,
                 VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | kGeometryStages |
                     VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT,
                 VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
}

// The count pass's outputs feed the indirect draws and the evaluation shaders.
void count_to_draw_barrier(VkCommandBuffer commands) {
  memory_barrier(commands, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                 VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT | kGeometryStages,
                 VK_ACCESS_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_SHADER_READ_BIT);
}

struct GraphicsSets {
  UniqueDescriptorPool pool;
  std::vector<VkDescriptorSet> sets;
};

// One set per capture range (or one with the dummy when nothing is captured).
GraphicsSets allocate_graphics_sets(VkDevice device, VkDescriptorSetLayout layout,
                                    const std::vector<VkDescriptorBufferInfo>& captures,
                                    const TessBindings& fixed) {
  GraphicsSets out;
  const auto count = static_cast<std::uint32_t>(captures.size());
  const VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                  count * VKS_TESS_BINDING_COUNT};
  VkDescriptorPoolCreateInfo create{};
  create.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
  create.maxSets = count;
  create.poolSizeCount = 1;
  create.pPoolSizes = &size;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  VKS_CHECK(vkCreateDescriptorPool(device, &create, nullptr, &pool));
  out.pool = UniqueDescriptorPool(device, pool);

  const std::vector<VkDescriptorSetLayout> layouts(count, layout);
  out.sets.resize(count);
  VkDescriptorSetAllocateInfo allocate{};
  allocate.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
  allocate.descriptorPool = pool;
  allocate.descriptorSetCount = count;
  allocate.pSetLayouts = layouts.data();
  VKS_CHECK(vkAllocateDescriptorSets(device, &allocate, out.sets.data()));

  std::vector<VkWriteDescriptorSet> writes;
  writes.reserve(std::size_t{count} * VKS_TESS_BINDING_COUNT);
  for (std::uint32_t s = 0; s < count; ++s) {
    for (std::uint32_t b = 0; b < VKS_TESS_BINDING_COUNT; ++b) {
      VkWriteDescriptorSet write{};
      write.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
      write.dstSet = out.sets[s];
      write.dstBinding = b;
      write.descriptorCount = 1;
      write.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
      write.pBufferInfo = b == VKS_TESS_BINDING_CAPTURE ? &captures[s] : &fixed[b];
      writes.push_back(write);
    }
  }
  vkUpdateDescriptorSets(device, static_cast<std::uint32_t>(writes.size()), writes.data(), 0,
                         nullptr);
  return out;
}

}  // namespace

// What a capture read back, before it is typed: the records of every batch packed in
// segment order.
struct Tessellator::Captured {
  std::vector<std::byte> records;
  std::vector<std::uint32_t> counts;
  std::vector<std::uint64_t> first_slot;  // packed slot index of each segment's i = 0
  std::uint32_t draws = 0;
  std::uint32_t max_instances = 0;
  std::size_t clamped = 0;
};

void Tessellator::record_count_pass(VkCommandBuffer commands, Prepared& prepared,
                                    const Plan& plan) {
  Pipelines& p = *pipelines_;
  if (!prepared.solved) {
    if (plan.natural) {
      // Records the tangent solve unless the curve's cache already holds it (the evaluator
      // shares the cache); its barrier covers the count pass, and count_to_draw_barrier's
      // compute-write scope covers the vertex shader's reads.
      prepared.source =
          p.natural.prepare(commands, *prepared.curve, plan.closed, prepared.compute_descriptors);
    }
    const VkBuffer dummy = p.dummy.get();
    prepared.compute_set = prepared.compute_descriptors.allocate(
        p.count,
        {prepared.source, prepared.params.get(), prepared.segments.get(), prepared.batches.get(),
         dummy, prepared.profile.get() ? prepared.profile.get() : dummy,
         prepared.frames.get() ? prepared.frames.get() : dummy});
    prepared.solved = true;
  }
  p.count.bind(commands, prepared.compute_set, nullptr);
  vkCmdDispatch(commands, plan.batches, 1, 1);
}

namespace {

// The smallest memory heap: the budget any one allocation must stay well inside.
VkDeviceSize smallest_heap(const Context& context) {
  const VkPhysicalDeviceMemoryProperties& memory = context.memory_properties();
  VkDeviceSize smallest = std::numeric_limits<VkDeviceSize>::max();
  for (std::uint32_t h = 0; h < memory.memoryHeapCount; ++h) {
    smallest = std::min(smallest, memory.memoryHeaps[h].size);
  }
  return smallest;
}

}  // namespace

Tessellator::Captured Tessellator::capture(Prepared& prepared, const Plan& plan,
                                           VkDeviceSize record_bytes) {
  Context& context = *context_;
  Pipelines& p = *pipelines_;
  const VkDevice device = context.device();
  const VkDeviceSize slot_bytes = record_bytes * plan.ring;

  // Pass 1: the counts, each batch's slots and indirect draw; read back to size the capture.
  CommandBuffer commands(context);
  commands.begin();
  VkCommandBuffer cb = commands.get();
  prologue_barrier(cb);
  record_count_pass(cb, prepared, plan);
  memory_barrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                 VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
  commands.submit();
  commands.wait();
  prepared.segments.invalidate_for_host_reads();
  prepared.batches.invalidate_for_host_reads();
  const auto* segments = reinterpret_cast<const layout::TessSegment*>(prepared.segments.mapped());
  const auto* batches = reinterpret_cast<const layout::TessBatch*>(prepared.batches.mapped());

  // Each batch's records start at a multiple of minStorageBufferOffsetAlignment: each draw
  // gets its own descriptor range, so the validation layer (and the GPU) sees draws that
  // write disjoint memory and need no barrier between them.
  Captured out;
  out.draws = plan.batches;
  const VkDeviceSize alignment =
      std::max<VkDeviceSize>(context.limits().minStorageBufferOffsetAlignment, 4);
  const VkDeviceSize max_range = context.limits().maxStorageBufferRange;
  std::vector<VkDeviceSize> offsets(plan.batches);
  std::vector<std::uint64_t> slot_base(plan.batches);
  VkDeviceSize bytes = 0;
  std::uint64_t slots = 0;
  for (std::uint32_t b = 0; b < plan.batches; ++b) {
    offsets[b] = align_up(bytes, alignment);
    const VkDeviceSize range = batches[b].slot_count * slot_bytes;
    if (range > max_range) {
      throw std::length_error("one draw of the tessellation would capture " +
                              std::to_string(range) + " bytes, more than maxStorageBufferRange (" +
                              std::to_string(max_range) + "); use a larger length or tolerance");
    }
    bytes = offsets[b] + range;
    slot_base[b] = slots;
    slots += batches[b].slot_count;
    out.max_instances = std::max(out.max_instances, batches[b].instance_count);
  }
  const std::uint64_t vertices = slots * plan.ring;
  if (vertices > plan.max_vertices) {
    throw std::length_error("the tessellation would emit " + std::to_string(vertices) +
                            " vertices, more than " + std::to_string(plan.max_vertices) +
                            "; use a larger length or tolerance");
  }
  if (bytes > smallest_heap(context) / 4) {
    throw std::length_error("capturing " + std::to_string(vertices) + " vertices needs " +
                            std::to_string(bytes) +
                            " bytes, more than a quarter of the smallest memory heap; use a "
                            "larger length or tolerance");
  }
  out.counts.resize(plan.segments);
  out.first_slot.resize(plan.segments);
  for (std::uint32_t k = 0; k < plan.segments; ++k) {
    out.counts[k] = segments[k].count;
    out.first_slot[k] = slot_base[k / VKS_TESS_BATCH_SEGMENTS] + segments[k].slot_offset;
    if (segments[k].count >= VKS_MAX_SEGMENT_COUNT) ++out.clamped;
  }

  // Pass 2: every batch's draw, the evaluation shader writing its slots.
  const Buffer captured(context, std::max<VkDeviceSize>(bytes, 16),
                        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                        MemoryUse::Readback);
  const VkBuffer dummy = p.dummy.get();
  std::vector<VkDescriptorBufferInfo> ranges;
  for (std::uint32_t b = 0; b < plan.batches; ++b) {
    ranges.push_back({captured.get(), offsets[b], batches[b].slot_count * slot_bytes});
  }
  const GraphicsSets sets =
      allocate_graphics_sets(device, p.set_layout.get(), ranges, prepared.bindings(dummy));
  const UniqueFramebuffer framebuffer = make_framebuffer(device, p.capture_pass.get(), {}, {1, 1});

  commands.begin();
  cb = commands.get();
  count_to_draw_barrier(cb);
  // Unwritten slots read as VKS_TESS_UNWRITTEN (and NaN): a test sees any vertex the
  // tessellator failed to produce.
  vkCmdFillBuffer(cb, captured.get(), 0, VK_WHOLE_SIZE, 0xFFFFFFFFu);
  memory_barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                 VK_PIPELINE_STAGE_TESSELLATION_EVALUATION_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT);
  begin_render_pass(cb, p.capture_pass.get(), framebuffer.get(), {1, 1});
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS,
                    plan.tube ? p.tube_capture.get() : p.curve_capture.get());
  for (std::uint32_t b = 0; b < plan.batches; ++b) {
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, p.layout.get(), 0, 1,
                            &sets.sets[b], 0, nullptr);
    vkCmdDrawIndirect(cb, prepared.batches.get(), VkDeviceSize{b} * sizeof(layout::TessBatch), 1,
                      sizeof(layout::TessBatch));
  }
  vkCmdEndRenderPass(cb);
  memory_barrier(cb, VK_PIPELINE_STAGE_TESSELLATION_EVALUATION_SHADER_BIT,
                 VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
  commands.submit();
  commands.wait();

  captured.invalidate_for_host_reads();
  out.records.resize(slots * slot_bytes);
  for (std::uint32_t b = 0; b < plan.batches; ++b) {
    std::memcpy(out.records.data() + slot_base[b] * slot_bytes, captured.mapped() + offsets[b],
                batches[b].slot_count * slot_bytes);
  }
  return out;
}

namespace {

// `raw`'s records as Capture's vertices, with what every capture reports of its draws.
template <typename Capture, typename Raw>
Capture typed_capture(Raw& raw, bool closed) {
  Capture out;
  out.vertices.resize(raw.records.size() / sizeof(out.vertices[0]));
  std::memcpy(out.vertices.data(), raw.records.data(), raw.records.size());
  out.counts = std::move(raw.counts);
  out.closed = closed;
  out.draws = raw.draws;
  out.max_instances = raw.max_instances;
  out.clamped_segments = raw.clamped;
  return out;
}

}  // namespace

CurveCapture Tessellator::capture_curve(const ResidentCurve& curve, const CurveSpec& spec,
                                        const SubdivisionOptions& options) {
  const Plan p = plan(curve, spec, options, nullptr);
  Prepared prepared = prepare(curve, p, true);
  Captured raw;
  try {
    raw = capture(prepared, p, sizeof(TessVertex));
  } catch (...) {
    if (p.natural) curve.natural_cache().closed.reset();  // the solve may not have run
    throw;
  }
  CurveCapture out = typed_capture<CurveCapture>(raw, spec.closed);
  out.first = std::move(raw.first_slot);
  return out;
}

TubeCapture Tessellator::capture_tube(const ResidentCurve& curve, const CurveSpec& spec,
                                      const SubdivisionOptions& options, const TubeOptions& tube) {
  const Plan p = plan(curve, spec, options, &tube);
  Prepared prepared = prepare(curve, p, true);
  Captured raw;
  try {
    raw = capture(prepared, p, sizeof(TubeVertex));
  } catch (...) {
    if (p.natural) curve.natural_cache().closed.reset();
    throw;
  }
  TubeCapture out = typed_capture<TubeCapture>(raw, spec.closed);
  out.ring = p.ring;
  for (std::uint64_t slot : raw.first_slot) out.first.push_back(slot * p.ring);
  out.profile = p.profile;
  return out;
}

RenderedFrame Tessellator::render(const ResidentCurve& curve, const CurveSpec& spec,
                                  const SubdivisionOptions& options, const RenderOptions& view,
                                  const TubeOptions* tube) {
  constexpr std::uint32_t kMaxSide = 8192;
  if (view.width == 0 || view.height == 0 || view.width > kMaxSide || view.height > kMaxSide) {
    throw std::invalid_argument("the render target must be 1..8192 pixels on each side");
  }
  Plan p = plan(curve, spec, options, tube);
  p.params.view_projection = glm::mat4(view.view_projection);
  p.params.color = glm::vec4(view.color);
  Context& context = *context_;
  Pipelines& pipes = *pipelines_;
  const VkDevice device = context.device();
  Prepared prepared = prepare(curve, p, false);

  // The offscreen target: colour (read back) and depth (cleared each frame, never stored).
  const VkExtent2D extent{view.width, view.height};
  const Image color(context, extent, kColorFormat,
                    VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                    VK_IMAGE_ASPECT_COLOR_BIT);
  const Image depth(context, extent, pipes.depth_format,
                    VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, VK_IMAGE_ASPECT_DEPTH_BIT);
  const UniqueFramebuffer framebuffer =
      make_framebuffer(device, pipes.render_pass.get(), {color.view(), depth.view()}, extent);
  const VkDeviceSize pixel_bytes = VkDeviceSize{view.width} * view.height * 4;
  const Buffer pixels =
      view.read_pixels
          ? Buffer(context, pixel_bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUse::Readback)
          : Buffer();

  const VkBuffer dummy = pipes.dummy.get();
  // The render modules declare no capture buffer: one set serves every draw.
  std::optional<GraphicsSets> sets;  // allocated once the source is known (Natural: solved)

  const bool timestamps = context.device_info().compute_timestamps;
  UniqueQueryPool queries;
  if (timestamps) {
    VkQueryPoolCreateInfo create{};
    create.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
    create.queryType = VK_QUERY_TYPE_TIMESTAMP;
    create.queryCount = 3;
    VkQueryPool pool = VK_NULL_HANDLE;
    VKS_CHECK(vkCreateQueryPool(device, &create, nullptr, &pool));
    queries = UniqueQueryPool(device, pool);
  }

  RenderedFrame frame;
  frame.width = view.width;
  frame.height = view.height;
  frame.draws = p.batches;
  CommandBuffer commands(context);
  const int repetitions = std::max(view.repetitions, 1);
  try {
    for (int rep = 0; rep < repetitions; ++rep) {
      commands.begin();
      const VkCommandBuffer cb = commands.get();
      if (queries) {
        vkCmdResetQueryPool(cb, queries.get(), 0, 3);
        vkCmdWriteTimestamp(cb, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, queries.get(), 0);
      }
      prologue_barrier(cb);
      record_count_pass(cb, prepared, p);
      if (queries) vkCmdWriteTimestamp(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, queries.get(), 1);
      count_to_draw_barrier(cb);
      if (!sets) {
        sets = allocate_graphics_sets(device, pipes.set_layout.get(), {{dummy, 0, VK_WHOLE_SIZE}},
                                      prepared.bindings(dummy));
      }

      VkClearValue background{};
      background.color = {{0.05f, 0.07f, 0.12f, 1.0f}};
      VkClearValue depth_clear{};
      depth_clear.depthStencil = {1.0f, 0};
      begin_render_pass(cb, pipes.render_pass.get(), framebuffer.get(), extent,
                        {background, depth_clear});
      set_viewport(cb, extent);
      vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS,
                        tube ? pipes.tube_render.get() : pipes.curve_render.get());
      vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pipes.layout.get(), 0, 1,
                              &sets->sets[0], 0, nullptr);
      for (std::uint32_t b = 0; b < p.batches; ++b) {
        vkCmdDrawIndirect(cb, prepared.batches.get(), VkDeviceSize{b} * sizeof(layout::TessBatch),
                          1, sizeof(layout::TessBatch));
      }
      vkCmdEndRenderPass(cb);
      if (queries) vkCmdWriteTimestamp(cb, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries.get(), 2);
      if (view.read_pixels && rep + 1 == repetitions) {
        VkBufferImageCopy copy{};
        copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        copy.imageExtent = {view.width, view.height, 1};
        vkCmdCopyImageToBuffer(cb, color.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, pixels.get(),
                               1, &copy);
        memory_barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                       VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
      }
      const auto start = std::chrono::steady_clock::now();
      commands.submit();
      commands.wait();
      FrameTiming timing;
      timing.wall_ns =
          std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start)
              .count();
      if (queries) {
        std::uint64_t stamps[3] = {0, 0, 0};
        VKS_CHECK(vkGetQueryPoolResults(device, queries.get(), 0, 3, sizeof(stamps), stamps,
                                        sizeof(std::uint64_t),
                                        VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
        const double period = context.device_info().timestamp_period;
        timing.has_timestamps = true;
        timing.count_ns = static_cast<double>(stamps[1] - stamps[0]) * period;
        timing.draw_ns = static_cast<double>(stamps[2] - stamps[1]) * period;
      }
      if (rep == 0 || timing.frame_ns() < frame.timing.frame_ns()) frame.timing = timing;
    }
  } catch (...) {
    if (p.natural) curve.natural_cache().closed.reset();
    throw;
  }
  if (view.read_pixels) {
    pixels.invalidate_for_host_reads();
    frame.rgba.assign(reinterpret_cast<const std::uint8_t*>(pixels.mapped()),
                      reinterpret_cast<const std::uint8_t*>(pixels.mapped()) + pixel_bytes);
  }
  return frame;
}

}  // namespace vks::gpu
