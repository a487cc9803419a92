// GPU versus the double reference, each sample against its own derived bound.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "vkspline/core/spline.hpp"
#include "vkspline/gpu/context.hpp"
#include "vkspline/gpu/evaluator.hpp"

namespace vks::gpu_test {

struct Accuracy {
  // The worst error over all samples and coordinates, in units of that sample's bound (<= 1
  // passes) and in float ulps of the reference value's magnitude (max |coordinate|).
  double position_bound_units = 0.0;
  double derivative_bound_units = 0.0;
  double position_ulps = 0.0;
  double derivative_ulps = 0.0;
  // The same errors in ulps of the sample's scale sum_r W_r |G_r| (see error_bound.hpp):
  // unlike ulps of the value, these stay meaningful where the value cancels to near zero.
  double position_scale_ulps = 0.0;
  double derivative_scale_ulps = 0.0;
  double position_error = 0.0;  // the worst absolute error of a coordinate (world units)
  std::uint64_t samples = 0;
  std::uint64_t violations = 0;  // samples with a coordinate outside its bound
  std::string first_violation;

  void merge(const Accuracy& other);
  std::string summary() const;
};

// Uploads `points`, evaluates them as `spec` with N samples per segment on the GPU, and
// checks every row. `label` names the case in the violation text.
Accuracy compare_with_reference(gpu::Context& context, gpu::Evaluator& evaluator,
                                std::span<const Vec3> points, const CurveSpec& spec,
                                std::uint32_t samples_per_segment, const std::string& label);

}  // namespace vks::gpu_test
