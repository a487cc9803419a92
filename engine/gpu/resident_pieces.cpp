#include "vkspline/gpu/resident_pieces.hpp"

#include <cmath>
#include <cstring>
#include <glm/vec2.hpp>
#include <stdexcept>
#include <string>

#include "gpu/commands.hpp"
#include "gpu/curve_constants.hpp"
#include "gpu/detail/gather_source.hpp"
#include "gpu/detail/stage.hpp"
#include "gpu/detail/vulkan_functions.hpp"
#include "gpu/natural_solver.hpp"
#include "gpu/pipeline.hpp"
#include "spirv/bezier_pieces_comp.h"
#include "spirv/catmull_rom_pieces_comp.h"
#include "spirv/nurbs_pieces_comp.h"
#include "vkspline/core/basis.hpp"
#include "vkspline/core/error.hpp"
#include "vkspline/gpu/context.hpp"
#include "vkspline/gpu/resident_curve.hpp"
#include "vkspline/shaders/spline_layout.h"

namespace vks::gpu {
namespace {

static_assert(sizeof(layout::PiecesPush) == 16);
static_assert(sizeof(layout::BezierPiecesPush) == 96);
static_assert(VKS_MAX_PIECE_DEGREE == kMaxNurbsDegree,
              "the GPU sizes its per-piece arrays by the largest NURBS degree");
static_assert(VKS_SPEED_BOUND_PIECES == 8, "rational.glsl halves three times");

void check_fits(const Context& context, VkDeviceSize bytes, const std::string& what) {
  if (bytes > context.limits().maxStorageBufferRange) {
    throw_limit(what + " need " + std::to_string(bytes) +
                " bytes, more than this device's maxStorageBufferRange of " +
                std::to_string(context.limits().maxStorageBufferRange) +
                ": split the curve into several, or evaluate it on the CPU");
  }
}

template <typename T>
Buffer upload(Context& context, const std::vector<T>& values, std::uint64_t& counter) {
  const auto bytes = std::as_bytes(std::span(values));
  counter += bytes.size();
  return upload_device_local(context, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
}

// Runs `pipeline` over `pieces` invocations with `buffers` bound, and waits; then the pieces
// are visible to later compute work (submit_and_wait ends with a full wait, and every
// consumer's submission comes later on the same queue).
void run_once(Context& context, const ComputePipeline& pipeline,
              std::initializer_list<BufferBinding> bindings, const layout::PiecesPush& push) {
  DescriptorPool descriptors(context, {&pipeline});
  const VkDescriptorSet set = descriptors.allocate(pipeline, bindings);
  context.submit_and_wait([&](VkCommandBuffer cb) {
    pipeline.bind(cb, set, &push);
    const std::uint32_t groups = (push.piece_count + VKS_WORKGROUP_SIZE - 1) / VKS_WORKGROUP_SIZE;
    vkCmdDispatch(cb, groups, 1, 1);
    memory_barrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                   VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                   VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT);
  });
}

Buffer make_pieces_buffer(Context& context, std::size_t pieces, int degree) {
  const VkDeviceSize bytes = pieces * static_cast<VkDeviceSize>(degree + 1) * sizeof(glm::vec4);
  check_fits(context, bytes,
             std::to_string(pieces) + " pieces of degree " + std::to_string(degree));
  return Buffer(context, bytes,
                VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                MemoryUse::DeviceLocal);
}

}  // namespace

ResidentPieces ResidentPieces::nurbs(Context& context, const NurbsCurve& curve, bool closed,
                                     std::optional<Vec3> origin) {
  const detail::Stage stage("building NURBS pieces");
  ResidentPieces out;
  out.context_ = &context;
  out.degree_ = curve.degree();
  out.closed_ = closed;
  out.rational_ = curve.rational();
  const int p = curve.degree();

  out.origin_ = origin ? *origin : local_origin(curve.points());
  const Vec3 o = out.origin_;
  if (!std::isfinite(o.x) || !std::isfinite(o.y) || !std::isfinite(o.z)) {
    throw SplineError("the local origin of resident pieces must be finite");
  }
  const std::span<const Vec4> homogeneous = curve.homogeneous();
  std::vector<glm::vec4> points(homogeneous.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    // w (P - o) = w P - w o: with o = 0 exactly the curve's own homogeneous point.
    const Vec4& h = homogeneous[i];
    points[i] = glm::vec4(Vec4(Vec3(h) - h.w * o, h.w));
    const glm::vec4& q = points[i];
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z) || !std::isfinite(q.w) ||
        !(q.w > 0.0f)) {
      throw SplineError("control point " + std::to_string(i) +
                        " does not fit float32 in homogeneous form (w P, w): the weight or the "
                        "weighted coordinates overflow or underflow");
    }
  }
  const std::span<const double> knots = curve.knots();
  std::vector<glm::vec2> knot_pairs(knots.size());
  for (std::size_t i = 0; i < knots.size(); ++i) {
    const float hi = static_cast<float>(knots[i]);
    const float lo = static_cast<float>(knots[i] - static_cast<double>(hi));
    if (!std::isfinite(hi)) {
      throw SplineError("knots[" + std::to_string(i) + "] does not fit float32");
    }
    knot_pairs[i] = glm::vec2(hi, lo);
  }
  std::vector<std::uint32_t> spans;
  for (std::size_t k = static_cast<std::size_t>(p); k < curve.point_count(); ++k) {
    if (knots[k] < knots[k + 1]) spans.push_back(static_cast<std::uint32_t>(k));
  }
  out.piece_count_ = spans.size();

  check_fits(context, points.size() * sizeof(glm::vec4),
             std::to_string(points.size()) + " control points");
  check_fits(context, knot_pairs.size() * sizeof(glm::vec2),
             std::to_string(knot_pairs.size()) + " knots");
  out.sources_[0] = upload(context, points, out.uploaded_bytes_);
  out.sources_[1] = upload(context, knot_pairs, out.uploaded_bytes_);
  out.sources_[2] = upload(context, spans, out.uploaded_bytes_);
  out.pieces_ = make_pieces_buffer(context, out.piece_count_, p);

  const std::uint32_t specialization[] = {0u, static_cast<std::uint32_t>(p)};
  const ComputePipeline pipeline(context, kNurbsPiecesComp, VKS_NURBS_BINDING_COUNT,
                                 sizeof(layout::PiecesPush), specialization);
  layout::PiecesPush push{};
  push.piece_count = static_cast<std::uint32_t>(out.piece_count_);
  push.point_count = static_cast<std::uint32_t>(points.size());
  run_once(context, pipeline,
           {{VKS_NURBS_BINDING_POINTS, out.sources_[0].get()},
            {VKS_NURBS_BINDING_KNOTS, out.sources_[1].get()},
            {VKS_NURBS_BINDING_SPANS, out.sources_[2].get()},
            {VKS_NURBS_BINDING_PIECES, out.pieces_.get()}},
           push);
  return out;
}

ResidentPieces ResidentPieces::catmull_rom(const ResidentCurve& points, double alpha, bool closed) {
  const detail::Stage stage("building Catmull-Rom pieces");
  if (!(alpha > 0.0 && alpha <= 1.0)) {
    throw SplineError(
        "the GPU's parameterized Catmull-Rom takes alpha in (0, 1] (0 is the uniform "
        "basis), got " +
        std::to_string(alpha));
  }
  const std::size_t n = points.point_count();
  if (auto error = point_count_error(BasisType::CatmullRom, n, closed)) throw SplineError(*error);
  if (points.roles() != PointRoles::Positions && points.origin() != Vec3(0.0)) {
    throw SplineError(
        "Catmull-Rom pieces need every entry a position, but these points are held as Hermite "
        "pairs relative to a local origin: upload them with ResidentOptions::roles = "
        "PointRoles::Positions");
  }
  Context& context = points.context();
  ResidentPieces out;
  out.context_ = &context;
  out.origin_ = points.origin();
  out.degree_ = 3;
  out.closed_ = closed;
  out.piece_count_ = closed ? n : n - 3;
  out.pieces_ = make_pieces_buffer(context, out.piece_count_, 3);

  const ComputePipeline pipeline(context, kCatmullRomPiecesComp, VKS_CR_BINDING_COUNT,
                                 sizeof(layout::PiecesPush));
  layout::PiecesPush push{};
  push.piece_count = static_cast<std::uint32_t>(out.piece_count_);
  push.point_count = static_cast<std::uint32_t>(n);
  push.closed = closed ? 1u : 0u;
  push.alpha = static_cast<float>(alpha);
  run_once(
      context, pipeline,
      {{VKS_CR_BINDING_POINTS, points.points_buffer()}, {VKS_CR_BINDING_PIECES, out.pieces_.get()}},
      push);
  return out;
}

ResidentPieces ResidentPieces::bezier(const CurveSource& source) {
  const detail::Stage stage("building Bezier pieces");
  if (source.is_pieces()) {
    throw_bad_input("ResidentPieces::bezier takes a uniform cubic; these already are pieces");
  }
  Context& context = source.context();
  ResidentPieces out;
  out.context_ = &context;
  out.origin_ = source.origin();
  out.degree_ = 3;
  out.closed_ = source.closed();
  out.piece_count_ = source.segment_count();
  out.pieces_ = make_pieces_buffer(context, out.piece_count_, 3);

  const CurveConstants constants = source_constants(source);
  layout::BezierPiecesPush push{};
  for (int j = 0; j < 4; ++j) push.bezier_rows[j] = constants.bezier_rows[j];
  push.gather_offsets = constants.gather_offsets;
  push.gather_stride = constants.gather_stride;
  push.source_count = constants.source_count;
  push.segment_count = static_cast<std::uint32_t>(out.piece_count_);

  const ComputePipeline pipeline(context, kBezierPiecesComp, VKS_BEZIER_BINDING_COUNT,
                                 sizeof(layout::BezierPiecesPush));
  const std::uint64_t group_count =
      (static_cast<std::uint64_t>(out.piece_count_) + VKS_WORKGROUP_SIZE - 1) / VKS_WORKGROUP_SIZE;
  const auto groups = static_cast<std::uint32_t>(group_count);
  if (group_count > context.limits().maxComputeWorkGroupCount[0]) {
    throw_limit(std::to_string(out.piece_count_) +
                " segments need more workgroups than this device dispatches at once: split the "
                "curve into several");
  }
  DescriptorPool descriptors(context, {&pipeline});
  auto convert = [&](VkCommandBuffer cb, VkBuffer points) {
    const VkDescriptorSet set = descriptors.allocate(
        pipeline,
        {{VKS_BEZIER_BINDING_SOURCE, points}, {VKS_BEZIER_BINDING_PIECES, out.pieces_.get()}});
    pipeline.bind(cb, set, &push);
    vkCmdDispatch(cb, groups, 1, 1);
    memory_barrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                   VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                   VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT);
  };
  if (!source.natural()) {
    context.submit_and_wait(
        [&](VkCommandBuffer cb) { convert(cb, source.curve().points_buffer()); });
    return out;
  }
  // A Natural curve gathers from its tangents, solved on the GPU first (or cached).
  NaturalSolver natural(context);
  DescriptorPool natural_sets(context, 1, VKS_NATURAL_BINDING_COUNT);
  GatherSource gather(source, natural);
  context.submit_and_wait(
      [&](VkCommandBuffer cb) { convert(cb, gather.record(cb, natural_sets)); });
  gather.keep();
  return out;
}

std::vector<glm::vec4> ResidentPieces::read_pieces() const {
  std::vector<glm::vec4> out(piece_count_ * static_cast<std::size_t>(degree_ + 1));
  read_device_buffer(*context_, pieces_.get(), out.data(), out.size() * sizeof(glm::vec4));
  return out;
}

}  // namespace vks::gpu
