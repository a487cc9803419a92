#include "vkspline/gpu/curve_bounds.hpp"

#include <optional>
#include <string>

#include "gpu/commands.hpp"
#include "gpu/detail/stage.hpp"
#include "gpu/detail/vulkan_functions.hpp"
#include "gpu/pipeline.hpp"
#include "spirv/bounds_pieces_comp.h"
#include "vkspline/core/error.hpp"
#include "vkspline/gpu/buffer.hpp"
#include "vkspline/gpu/context.hpp"
#include "vkspline/gpu/resident_pieces.hpp"
#include "vkspline/shaders/spline_layout.h"

namespace vks::gpu {

static_assert(sizeof(GpuSegmentBounds) == 72);
static_assert(sizeof(layout::BoundsPush) == 16);

BoundsPass::BoundsPass(Context& context) : context_(&context) {}
BoundsPass::~BoundsPass() = default;

const ComputePipeline& BoundsPass::pipeline(int degree) {
  if (degree < 1 || degree > VKS_MAX_PIECE_DEGREE) {
    throw SplineError("pieces of degree " + std::to_string(degree) + " are not supported");
  }
  auto& slot = pipelines_[static_cast<std::size_t>(degree)];
  if (!slot) {
    const std::uint32_t specialization[] = {0u, static_cast<std::uint32_t>(degree)};
    slot = std::make_unique<ComputePipeline>(*context_, kBoundsPiecesComp, VKS_BOUNDS_BINDING_COUNT,
                                             sizeof(layout::BoundsPush), specialization);
  }
  return *slot;
}

std::vector<GpuSegmentBounds> BoundsPass::segment_bounds(const CurveSource& source) {
  const detail::Stage stage("computing curve bounds");
  source.check_context(*context_);
  std::optional<ResidentPieces> converted;
  if (!source.is_pieces()) converted.emplace(ResidentPieces::bezier(source));
  const ResidentPieces& pieces = converted ? *converted : source.pieces();
  const std::size_t count = pieces.piece_count();
  const VkDeviceSize bytes = count * sizeof(GpuSegmentBounds);
  if (bytes > context_->limits().maxStorageBufferRange) {
    throw_limit("the bounds of " + std::to_string(count) +
                " segments pass maxStorageBufferRange: split the curve");
  }
  const std::uint64_t groups = (count + VKS_WORKGROUP_SIZE - 1) / VKS_WORKGROUP_SIZE;
  if (groups > context_->limits().maxComputeWorkGroupCount[0]) {
    throw_limit(std::to_string(count) +
                " segments need more workgroups than one dispatch: split the curve");
  }
  const ComputePipeline& pipe = pipeline(pieces.degree());
  Buffer out(*context_, bytes,
             VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
             MemoryUse::DeviceLocal);
  DescriptorPool descriptors(*context_, {&pipe});
  const VkDescriptorSet set = descriptors.allocate(
      pipe,
      {{VKS_BOUNDS_BINDING_PIECES, pieces.pieces_buffer()}, {VKS_BOUNDS_BINDING_OUT, out.get()}});
  layout::BoundsPush push{};
  push.piece_count = static_cast<std::uint32_t>(count);
  context_->submit_and_wait([&](VkCommandBuffer cb) {
    pipe.bind(cb, set, &push);
    vkCmdDispatch(cb, static_cast<std::uint32_t>(groups), 1, 1);
  });
  std::vector<GpuSegmentBounds> rows(count);
  read_device_buffer(*context_, out.get(), rows.data(), bytes);
  return rows;
}

CurveBounds BoundsPass::bounds(const CurveSource& source) {
  const std::vector<GpuSegmentBounds> rows = segment_bounds(source);
  const Vec3 o = source.origin();
  CurveBounds out;
  out.segment_tight.reserve(rows.size());
  out.segment_hull.reserve(rows.size());
  for (const GpuSegmentBounds& r : rows) {
    AxisBox tight{o + Vec3(r.tight_lo[0], r.tight_lo[1], r.tight_lo[2]),
                  o + Vec3(r.tight_hi[0], r.tight_hi[1], r.tight_hi[2])};
    AxisBox hull{o + Vec3(r.hull_lo[0], r.hull_lo[1], r.hull_lo[2]),
                 o + Vec3(r.hull_hi[0], r.hull_hi[1], r.hull_hi[2])};
    out.tight.unite(tight);
    out.hull.unite(hull);
    out.segment_tight.push_back(tight);
    out.segment_hull.push_back(hull);
  }
  return out;
}

}  // namespace vks::gpu
