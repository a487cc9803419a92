#include "gpu/shader_binaries.hpp"

#include <cstddef>

#include "vkspline/shaders/spline_layout.h"

// The generated headers define internal-linkage arrays: include them in this file only.
#include "spirv/evaluate_comp.h"
#include "spirv/natural_tangents_comp.h"
#include "spirv/write_only_comp.h"

namespace vks::gpu {

std::span<const std::uint32_t> evaluate_spirv() {
  return kEvaluateComp;
}
std::span<const std::uint32_t> natural_tangents_spirv() {
  return kNaturalTangentsComp;
}
std::span<const std::uint32_t> write_only_spirv() {
  return kWriteOnlyComp;
}

// The C++ view of the shared structs must match std430 / push-constant offsets in GLSL.
namespace layout_checks {
using layout::EvaluatePush;
using layout::GpuSample;
using layout::NaturalPush;
static_assert(sizeof(GpuSample) == 24 && offsetof(GpuSample, derivative) == 12);
static_assert(offsetof(EvaluatePush, gather_offsets) == 64);
static_assert(offsetof(EvaluatePush, gather_stride) == 80);
static_assert(offsetof(EvaluatePush, source_count) == 84);
static_assert(offsetof(EvaluatePush, first_segment) == 88);
static_assert(offsetof(EvaluatePush, first_run) == 92);
static_assert(offsetof(EvaluatePush, invocation_count) == 96);
static_assert(offsetof(EvaluatePush, samples_per_segment) == 100);
static_assert(offsetof(EvaluatePush, runs_per_segment) == 104);
static_assert(offsetof(EvaluatePush, final_segment) == 108);
static_assert(offsetof(EvaluatePush, inv_samples) == 112);
static_assert(sizeof(EvaluatePush) == 128, "the guaranteed maxPushConstantsSize");
static_assert(sizeof(NaturalPush) == 16);
static_assert(sizeof(glm::vec4) == 16 && sizeof(glm::uvec4) == 16);
static_assert(VKS_NATURAL_WINDOW_ROWS == 2 * VKS_NATURAL_HALF_WINDOW + VKS_NATURAL_RUN);
}  // namespace layout_checks

}  // namespace vks::gpu
