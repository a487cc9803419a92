// The checks of a gpu::Tessellator tube capture (capture_tube): every tube vertex at its
// profile point's distance from the curve, in the plane normal to the tangent, with a unit
// normal; rings complete and closed; neighbouring segments' end and start rings identical.
#pragma once

#include <cstdint>
#include <string>

#include "vkspline/core/spline.hpp"
#include "vkspline/gpu/tessellator.hpp"

namespace vks::gpu_test {

struct TubeReport {
  std::uint64_t vertices = 0;
  std::uint64_t violations = 0;
  std::string first_violation;
  double radius_error = 0.0;   // worst | |v - c| - |profile| | / |profile|
  double along_tangent = 0.0;  // worst |(v - c) . t| / |v - c|
  void violation(const std::string& text) {
    if (violations++ == 0) first_violation = text;
  }
};

// Every tube vertex at its profile point's distance from the curve, in the plane normal to
// the tangent, with a unit normal; rings complete; neighbouring rings identical.
TubeReport check_tube(const Spline& spline, const gpu::TubeCapture& tube, bool shared_ends,
                      const std::string& label);

}  // namespace vks::gpu_test
