// gpu::ExclusiveScan, the prefix sum under the subdivider's offsets: a CPU prefix sum across
// the block boundaries of its one, two and three levels, and saturation instead of wrap-around
// (an overflow anywhere shows as a saturated total).
#include "gpu/scan.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <random>
#include <span>
#include <vector>

#include "gpu_fixture.hpp"
#include "vkspline/gpu/buffer.hpp"

namespace vks::gpu_test {
namespace {

class GpuScan : public GpuTest {};

std::vector<std::uint32_t> run_scan(gpu::Context& context, const gpu::ExclusiveScan& scan,
                                    const std::vector<std::uint32_t>& values,
                                    std::uint32_t& total) {
  const gpu::Buffer data = gpu::upload_device_local(
      context, std::as_bytes(std::span(values)),
      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
  const VkDeviceSize bytes = std::max<VkDeviceSize>(values.size() * 4, 16);
  const gpu::Buffer readback(context, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                             gpu::MemoryUse::Readback);
  std::unique_ptr<gpu::ExclusiveScan::Recording> recording;
  context.submit_and_wait([&](VkCommandBuffer cb) {
    recording = scan.record(cb, data.get(), values.size());
    VkMemoryBarrier barrier{};
    barrier.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
    barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    barrier.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                         0, 1, &barrier, 0, nullptr, 0, nullptr);
    if (!values.empty()) {
      const VkBufferCopy copy{0, 0, values.size() * 4};
      vkCmdCopyBuffer(cb, data.get(), readback.get(), 1, &copy);
    }
    barrier.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    barrier.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1,
                         &barrier, 0, nullptr, 0, nullptr);
  });
  total = recording->read_total();
  readback.invalidate_for_host_reads();
  std::vector<std::uint32_t> out(values.size());
  if (!out.empty()) std::memcpy(out.data(), readback.mapped(), values.size() * 4);
  return out;
}

TEST_F(GpuScan, matches_a_cpu_prefix_sum_across_block_boundaries) {
  const gpu::ExclusiveScan scan(context());
  std::mt19937 rng(42);
  // Blocks are 256 values: one level up to 256, two up to 65536, three beyond.
  for (std::size_t n :
       {std::size_t{0}, std::size_t{1}, std::size_t{255}, std::size_t{256}, std::size_t{257},
        std::size_t{65535}, std::size_t{65536}, std::size_t{65537}, std::size_t{1000003}}) {
    std::uniform_int_distribution<std::uint32_t> d(0, 1000);
    std::vector<std::uint32_t> values(n);
    for (auto& v : values) v = d(rng);
    std::uint32_t total = 0;
    const auto scanned = run_scan(context(), scan, values, total);
    std::uint64_t sum = 0;
    std::size_t wrong = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (scanned[i] != sum) ++wrong;
      sum += values[i];
    }
    EXPECT_EQ(wrong, 0u) << "n = " << n;
    EXPECT_EQ(total, sum) << "n = " << n;
  }
}

TEST_F(GpuScan, saturates_instead_of_wrapping) {
  const gpu::ExclusiveScan scan(context());
  std::vector<std::uint32_t> values(1000, 0);
  values[10] = 0x80000000u;
  values[700] = 0x80000000u;  // the sum passes 2^32 here
  values[900] = 5;
  std::uint32_t total = 0;
  const auto scanned = run_scan(context(), scan, values, total);
  EXPECT_EQ(total, VKS_SCAN_SATURATED);
  EXPECT_EQ(scanned[11], 0x80000000u);
  EXPECT_EQ(scanned[700], 0x80000000u);
  EXPECT_EQ(scanned[701], VKS_SCAN_SATURATED);
  EXPECT_EQ(scanned[999], VKS_SCAN_SATURATED);
}

}  // namespace
}  // namespace vks::gpu_test
