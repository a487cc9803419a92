// Continuity analysis: how smoothly consecutive segments of a curve join.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "vkspline/core/spline.hpp"

namespace vks {

// The joint where segment `left` ends (u = 1) and the next segment starts (u = 0). The
// jumps are the lengths of the differences of position, first and second derivative
// (derivatives per unit u, in the curve's units).
struct JointReport {
  std::size_t left = 0;
  std::size_t right = 0;
  double c0_jump = 0.0;
  double c1_jump = 0.0;
  double c2_jump = 0.0;
  double g1_angle_deg = 0.0;  // angle between the two tangents; 0 when either vanishes
  bool zero_tangent = false;  // a tangent at the joint is (numerically) zero
};

struct ContinuityReport {
  std::vector<JointReport> joints;
  // The tolerance a jump is measured against: rel_tolerance times the curve's scale.
  double tolerance = 0.0;
  // Highest order k with every Ck jump within tolerance: -1 (gaps), 0, 1 or 2.
  int parametric_order = -1;
  bool g1 = false;  // positions meet and the tangent directions agree (within 1e-6 rad)
  std::size_t zero_tangents = 0;
  double worst_c0 = 0.0, worst_c1 = 0.0, worst_c2 = 0.0, worst_g1_deg = 0.0;

  // One line: "C1 (not C2: worst second-derivative jump 0.3 at joint 4/5), G1".
  std::string summary() const;
};

// Measures every interior joint (and the closing joint of a closed curve). rel_tolerance is
// relative to the curve's extent (its bounding-box diagonal) for C0, and to the largest
// derivative magnitude at the joints for C1 and C2.
ContinuityReport analyze_continuity(const Spline& spline, double rel_tolerance = 1e-9);

}  // namespace vks
