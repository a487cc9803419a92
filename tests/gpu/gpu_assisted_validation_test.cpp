// Proof that scripts/gpu_assisted_validation.sh runs with GPU-assisted validation on: a shader
// that writes past the end of its buffer is reported. Without GPU-AV (the ordinary run) the
// test skips: the write would then really happen.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "gpu/detail/vulkan_functions.hpp"
#include "gpu/pipeline.hpp"
#include "gpu_fixture.hpp"
#include "spirv/gpu_av_probe_comp.h"
#include "vkspline/gpu/buffer.hpp"

namespace vks::gpu_test {
namespace {

class GpuAssistedValidation : public GpuTest {};

bool gpu_assisted_validation_on() {
  const char* enables = std::getenv("VK_LAYER_ENABLES");
  return enables != nullptr &&
         std::string(enables).find("VK_VALIDATION_FEATURE_ENABLE_GPU_ASSISTED_EXT") !=
             std::string::npos;
}

TEST_F(GpuAssistedValidation, reports_a_shader_write_past_the_end_of_its_buffer) {
  if (!gpu_assisted_validation_on()) {
    GTEST_SKIP() << "GPU-assisted validation is off (scripts/gpu_assisted_validation.sh)";
  }
  gpu::ComputePipeline probe(context(), kGpuAvProbeComp, 1, sizeof(std::uint32_t));
  const gpu::Buffer values(context(), 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                           gpu::MemoryUse::DeviceLocal);
  gpu::DescriptorPool pool(context(), {&probe});
  const VkDescriptorSet set = pool.allocate(probe, {{0, values.get()}});
  const std::uint32_t index = 1024;  // 4 KiB past a buffer of four values
  context().submit_and_wait([&](VkCommandBuffer commands) {
    probe.bind(commands, set, &index);
    vkCmdDispatch(commands, 1, 1, 1);
  });
  const std::vector<std::string> messages = context().validation_messages();
  std::string text;
  for (const std::string& message : messages) text += "\n  " + message;
  ASSERT_EQ(messages.size(), 1u) << "expected GPU-AV's one report of the write:" << text;
  EXPECT_NE(messages[0].find("out of bounds"), std::string::npos) << messages[0];
  // The report is this test's purpose, not a finding.
  context().clear_validation_messages();
}

}  // namespace
}  // namespace vks::gpu_test
