#include "gpu/scan.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "gpu/commands.hpp"
#include "vkspline/core/error.hpp"
#include "vkspline/gpu/context.hpp"
#include "vkspline/shaders/spline_layout.h"

// The generated headers define internal-linkage arrays: only this file includes these two.
#include "gpu/detail/vulkan_functions.hpp"
#include "spirv/scan_add_comp.h"
#include "spirv/scan_blocks_comp.h"

namespace vks::gpu {
namespace {

static_assert(sizeof(layout::ScanPush) == 16);
static_assert(VKS_SCAN_BLOCK == 256, "the scan tests cross the block size 256 and 256^2");

std::uint64_t block_count(std::uint64_t count) {
  return (count + VKS_SCAN_BLOCK - 1) / VKS_SCAN_BLOCK;
}

}  // namespace

ExclusiveScan::ExclusiveScan(Context& context)
    : context_(&context),
      blocks_(context, kScanBlocksComp, VKS_SCAN_BINDING_COUNT, sizeof(layout::ScanPush)),
      add_(context, kScanAddComp, VKS_SCAN_BINDING_COUNT, sizeof(layout::ScanPush)) {
  max_count_ = std::min<std::uint64_t>(
      context.limits().maxStorageBufferRange / sizeof(std::uint32_t), std::uint64_t{0xFFFFFFFFu});
  max_groups_ = context.limits().maxComputeWorkGroupCount[0];
}

ExclusiveScan::~ExclusiveScan() = default;

ExclusiveScan::Recording::Recording(Context& context, std::uint32_t sets)
    : descriptors_(std::make_unique<DescriptorPool>(context, sets, 2 * sets)),
      total_(context, 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::Readback) {}

std::uint32_t ExclusiveScan::Recording::read_total() const {
  total_.invalidate_for_host_reads();
  std::uint32_t total = 0;
  std::memcpy(&total, total_.mapped(), sizeof(total));
  return total;
}

std::unique_ptr<ExclusiveScan::Recording> ExclusiveScan::record(VkCommandBuffer commands,
                                                                VkBuffer data,
                                                                std::uint64_t count) const {
  if (count > max_count_) {
    throw_limit("a scan of " + std::to_string(count) +
                " values exceeds one storage buffer on this device (at most " +
                std::to_string(max_count_) +
                "): use a larger length or tolerance, or split the curve");
  }
  // Level j scans counts[j] values of buffer data_of(j) and writes its block sums into
  // level j+1's buffer; the last level fits one block and writes the grand total.
  std::vector<std::uint64_t> counts{count};
  while (counts.back() > VKS_SCAN_BLOCK) counts.push_back(block_count(counts.back()));
  const auto levels = static_cast<std::uint32_t>(counts.size());

  std::unique_ptr<Recording> out(new Recording(*context_, 2 * levels));
  for (std::uint32_t j = 1; j < levels; ++j) {
    out->sums_.emplace_back(*context_,
                            std::max<VkDeviceSize>(counts[j] * sizeof(std::uint32_t), 16),
                            VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::DeviceLocal);
  }
  auto data_of = [&](std::uint32_t j) { return j == 0 ? data : out->sums_[j - 1].get(); };
  auto sums_of = [&](std::uint32_t j) {
    return j + 1 < levels ? out->sums_[j].get() : out->total_.get();
  };
  std::vector<VkDescriptorSet> block_sets, add_sets;
  for (std::uint32_t j = 0; j < levels; ++j) {
    const std::initializer_list<BufferBinding> bindings = {{VKS_SCAN_BINDING_DATA, data_of(j)},
                                                           {VKS_SCAN_BINDING_SUMS, sums_of(j)}};
    block_sets.push_back(out->descriptors_->allocate(blocks_, bindings));
    if (j + 1 < levels) add_sets.push_back(out->descriptors_->allocate(add_, bindings));
  }

  // One level's blocks, in dispatches of at most maxComputeWorkGroupCount[0] groups (at
  // least one group, so that count 0 still writes its total of 0).
  auto dispatch_blocks = [&](const ComputePipeline& pipeline, VkDescriptorSet set,
                             std::uint64_t values) {
    const std::uint64_t blocks = std::max<std::uint64_t>(block_count(values), 1);
    for (std::uint64_t first = 0; first < blocks; first += max_groups_) {
      const layout::ScanPush push{static_cast<std::uint32_t>(values),
                                  static_cast<std::uint32_t>(first), 0, 0};
      pipeline.bind(commands, set, &push);
      vkCmdDispatch(
          commands,
          static_cast<std::uint32_t>(std::min<std::uint64_t>(blocks - first, max_groups_)), 1, 1);
    }
  };

  // Up: block scans of every level, each level's sums feeding the next.
  for (std::uint32_t j = 0; j < levels; ++j) {
    dispatch_blocks(blocks_, block_sets[j], counts[j]);
    compute_barrier(commands);
  }
  // Down: add the scanned sums of level j+1 to the blocks of level j.
  for (std::uint32_t j = levels - 1; j-- > 0;) {
    dispatch_blocks(add_, add_sets[j], counts[j]);
    compute_barrier(commands);
  }
  // Results to their readers beyond compute: the indirect commands built from them and the
  // host, which reads the total after the fence.
  VkMemoryBarrier barrier{};
  barrier.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
  barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
  barrier.dstAccessMask = VK_ACCESS_HOST_READ_BIT | VK_ACCESS_INDIRECT_COMMAND_READ_BIT;
  vkCmdPipelineBarrier(commands, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                       VK_PIPELINE_STAGE_HOST_BIT | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT, 0, 1,
                       &barrier, 0, nullptr, 0, nullptr);
  return out;
}

}  // namespace vks::gpu
