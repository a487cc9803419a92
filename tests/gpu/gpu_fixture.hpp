// The shared GPU test fixture: one validated Context (Khronos validation + synchronization
// validation, enabled through the instance create info) and one Evaluator for the whole
// binary. Every test fails if any validation message arrived while it ran. Without a
// Vulkan device the tests skip, except under CI=true, where they fail.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "vkspline/gpu/context.hpp"
#include "vkspline/gpu/evaluator.hpp"

namespace vks::gpu_test {

// True when the environment says this is a CI run (CI=true or CI=1).
bool running_in_ci();

class GpuTest : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;

  static gpu::Context& context();
  static gpu::Evaluator& evaluator();
};

}  // namespace vks::gpu_test
