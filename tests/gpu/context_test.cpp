// The context: device choice, clear errors, and a clean teardown under validation.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "gpu/detail/timing.hpp"
#include "gpu_fixture.hpp"
#include "vkspline/gpu/error.hpp"
#include "vkspline/gpu/resident_curve.hpp"

namespace vks::gpu_test {
namespace {

class ContextTest : public GpuTest {};

TEST_F(ContextTest, a_bad_device_index_is_a_clear_error) {
  gpu::ContextOptions options;
  options.device_index = 999;
  try {
    gpu::Context bad(options);
    FAIL() << "device 999 was accepted";
  } catch (const gpu::NoDeviceError& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find("999"), std::string::npos) << what;
    EXPECT_NE(what.find(context().device_info().name), std::string::npos)
        << "the message should list the devices there are: " << what;
  }
}

TEST_F(ContextTest, a_bad_environment_device_is_a_clear_error) {
  const char* saved = std::getenv("VKSPLINE_DEVICE");
  const std::string previous = saved ? saved : "";
  setenv("VKSPLINE_DEVICE", "gpu-please", 1);
  EXPECT_THROW(gpu::Context{}, gpu::NoDeviceError);
  setenv("VKSPLINE_DEVICE", "4000000", 1);
  EXPECT_THROW(gpu::Context{}, gpu::NoDeviceError);
  if (saved) {
    setenv("VKSPLINE_DEVICE", previous.c_str(), 1);
  } else {
    unsetenv("VKSPLINE_DEVICE");
  }
}

TEST_F(ContextTest, describes_every_device_for_info) {
  const auto devices = gpu::describe_devices();
  ASSERT_FALSE(devices.empty());
  const gpu::DeviceInfo& chosen = context().device_info();
  ASSERT_LT(chosen.index, devices.size());
  EXPECT_EQ(devices[chosen.index].name, chosen.name);
  EXPECT_GE(chosen.api_version, VK_API_VERSION_1_2);
  EXPECT_GT(chosen.max_storage_buffer_range, 0u);
  EXPECT_FALSE(chosen.heaps.empty());
  const std::string text = gpu::format_device_info(chosen);
  for (const char* field : {"maxStorageBufferRange", "maxComputeWorkGroupSize", "timestamps",
                            "maxTessellationGenerationLevel", "memory heap"}) {
    EXPECT_NE(text.find(field), std::string::npos) << field << " missing from:\n" << text;
  }
}

TEST_F(ContextTest, vulkan_errors_name_the_result_and_the_call) {
  try {
    VKS_CHECK(VK_ERROR_OUT_OF_DEVICE_MEMORY);
    FAIL();
  } catch (const gpu::VulkanError& error) {
    const std::string what = error.what();
    EXPECT_EQ(error.result(), VK_ERROR_OUT_OF_DEVICE_MEMORY);
    EXPECT_NE(what.find("VK_ERROR_OUT_OF_DEVICE_MEMORY"), std::string::npos) << what;
    EXPECT_NE(what.find("context_test.cpp"), std::string::npos) << what;
  }
  EXPECT_EQ(gpu::result_name(static_cast<VkResult>(-123456)), "VkResult(-123456)");
}

TEST_F(ContextTest, a_whole_session_tears_down_without_validation_messages) {
  // Its own context, so that messages from vkDestroyDevice (leaked objects) are seen too.
  std::size_t messages = 0;
  {
    gpu::ContextOptions options;
    options.validation = true;
    options.on_validation_message = [&](const std::string&) { ++messages; };
    gpu::Context own(options);
    gpu::Evaluator evaluator(own);
    const std::vector<Vec3> points = {{0, 0, 0}, {1, 2, 0}, {3, 1, 1}, {4, 4, 2}, {6, 2, 3}};
    const gpu::ResidentCurve curve(own, points);
    EXPECT_EQ(gpu::sample_all(evaluator, {curve, {BasisType::Natural, 0.5, true}}, 9).size(), 45u);
    EXPECT_GT(
        gpu::detail::time_sampling(evaluator, {curve, {BasisType::CatmullRom, 0.5, false}}, 64)
            .samples,
        0u);
  }
  EXPECT_EQ(messages, 0u);
}

}  // namespace
}  // namespace vks::gpu_test
