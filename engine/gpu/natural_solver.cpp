#include "gpu/natural_solver.hpp"

#include <array>
#include <glm/vec4.hpp>
#include <stdexcept>
#include <string>

#include "gpu/commands.hpp"
#include "gpu/detail/stage.hpp"
#include "gpu/detail/vulkan_functions.hpp"
#include "gpu/shader_binaries.hpp"
#include "vkspline/core/error.hpp"
#include "vkspline/gpu/context.hpp"
#include "vkspline/gpu/resident_curve.hpp"
#include "vkspline/shaders/spline_layout.h"

namespace vks::gpu {
namespace {

constexpr std::size_t kRows = VKS_NATURAL_WINDOW_ROWS;
using PivotTables = std::array<float, VKS_NATURAL_PIVOT_TABLES * kRows>;

// Thomas' pivots of a window: m_0 = first diagonal, m_k = 4 - 1/m_k-1 for an interior row,
// 2 - 1/m_k-1 for the true last row of an open curve. Computed in double and rounded once,
// so each reciprocal is within half a float ulp of the exact one (docs/GPU_ERROR_BOUND.md).
PivotTables pivot_tables() {
  PivotTables tables{};
  for (std::size_t start = 0; start < 2; ++start) {  // 0: truncated row (4), 1: true start (2)
    double m = start == 1 ? 2.0 : 4.0;
    float* interior = &tables[(VKS_NATURAL_PIVOT_INTERIOR + start) * kRows];
    float* end = &tables[(VKS_NATURAL_PIVOT_END + start) * kRows];
    interior[0] = static_cast<float>(1.0 / m);
    end[0] = interior[0];  // a one-row window never occurs (open Natural needs 2 points)
    for (std::size_t k = 1; k < kRows; ++k) {
      end[k] = static_cast<float>(1.0 / (2.0 - 1.0 / m));
      m = 4.0 - 1.0 / m;
      interior[k] = static_cast<float>(1.0 / m);
    }
  }
  return tables;
}

}  // namespace

NaturalSolver::NaturalSolver(Context& context)
    : context_(&context),
      pipeline_(context, natural_tangents_spirv(), VKS_NATURAL_BINDING_COUNT,
                sizeof(layout::NaturalPush)) {
  const detail::Stage stage("uploading the natural tangent solver's pivot tables");
  const PivotTables tables = pivot_tables();
  pivots_ = upload_device_local(context, std::as_bytes(std::span(tables)),
                                VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
}

VkBuffer NaturalSolver::prepare(VkCommandBuffer commands, const ResidentCurve& curve, bool closed,
                                DescriptorPool& descriptors) {
  ResidentCurve::NaturalCache& cache = curve.natural_cache();
  if (cache.closed == closed) return cache.source.get();

  const std::size_t n = curve.point_count();
  const VkDeviceSize bytes = 2 * n * sizeof(glm::vec4);
  if (bytes > context_->limits().maxStorageBufferRange) {
    throw_limit("a natural curve of " + std::to_string(n) + " points needs a " +
                std::to_string(bytes) +
                "-byte tangent buffer, more than this device's maxStorageBufferRange of " +
                std::to_string(context_->limits().maxStorageBufferRange) +
                ": a natural spline is global and cannot be split; evaluate it on the CPU, "
                "or choose a basis with local support (catmull-rom, bspline)");
  }
  if (cache.source.size() != bytes) {
    cache.source =
        Buffer(*context_, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::DeviceLocal);
  }
  cache.closed.reset();  // invalid until the recorded work has run

  // Earlier evaluations may still read the old tangents in submission order: the solve's
  // writes wait for them (write-after-read needs only an execution dependency).
  vkCmdPipelineBarrier(commands, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                       VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 0, nullptr, 0, nullptr, 0, nullptr);

  const layout::NaturalPush push{static_cast<std::uint32_t>(n), closed ? 1u : 0u, 0u, 0u};
  const VkDescriptorSet set =
      descriptors.allocate(pipeline_, {{VKS_NATURAL_BINDING_POINTS, curve.points_buffer()},
                                       {VKS_NATURAL_BINDING_SOURCE, cache.source.get()},
                                       {VKS_NATURAL_BINDING_PIVOTS, pivots_.get()}});
  pipeline_.bind(commands, set, &push);
  const std::size_t invocations = (n + VKS_NATURAL_RUN - 1) / VKS_NATURAL_RUN;
  const auto groups =
      static_cast<std::uint32_t>((invocations + VKS_WORKGROUP_SIZE - 1) / VKS_WORKGROUP_SIZE);
  vkCmdDispatch(commands, groups, 1, 1);

  // The evaluate dispatches read the tangents: make the solve's writes visible to them.
  memory_barrier(commands, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                 VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
  cache.closed = closed;  // the caller submits and waits before anyone reads the cache
  return cache.source.get();
}

}  // namespace vks::gpu
