#include "vkspline/core/continuity.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>
#include <sstream>

#include "vkspline/core/reference.hpp"

namespace vks {

ContinuityReport analyze_continuity(const Spline& spline, double rel_tolerance) {
  ContinuityReport report;
  const ReferenceEvaluator ref(spline);
  const std::size_t segments = ref.segment_count();
  const std::size_t joints = spline.spec().closed ? segments : segments - 1;

  Vec3 lo(INFINITY), hi(-INFINITY);
  for (const Vec3& p : spline.points()) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const double extent = std::max(glm::length(hi - lo), 1e-300);

  double d1_scale = 0.0, d2_scale = 0.0;
  std::vector<std::pair<CurvePoint, CurvePoint>> ends;
  for (std::size_t j = 0; j < joints; ++j) {
    const CurvePoint a = ref.at(j, 1.0);
    const CurvePoint b = ref.at((j + 1) % segments, 0.0);
    ends.emplace_back(a, b);
    d1_scale = std::max({d1_scale, glm::length(a.d1), glm::length(b.d1)});
    d2_scale = std::max({d2_scale, glm::length(a.d2), glm::length(b.d2)});
  }
  const double tol0 = rel_tolerance * extent;
  const double tol1 = rel_tolerance * std::max(d1_scale, extent);
  const double tol2 = rel_tolerance * std::max(d2_scale, extent);
  report.tolerance = tol0;

  bool c0 = true, c1 = true, c2 = true, g1 = true;
  for (std::size_t j = 0; j < joints; ++j) {
    const auto& [a, b] = ends[j];
    JointReport joint;
    joint.left = j;
    joint.right = (j + 1) % segments;
    joint.c0_jump = glm::length(a.position - b.position);
    joint.c1_jump = glm::length(a.d1 - b.d1);
    joint.c2_jump = glm::length(a.d2 - b.d2);
    const double la = glm::length(a.d1), lb = glm::length(b.d1);
    joint.zero_tangent = la <= tol1 || lb <= tol1;
    if (!joint.zero_tangent) {
      const double cosine = std::clamp(glm::dot(a.d1, b.d1) / (la * lb), -1.0, 1.0);
      // atan2 of the cross and dot keeps precision for tiny angles, where acos does not.
      const double angle = std::atan2(glm::length(glm::cross(a.d1, b.d1)) / (la * lb), cosine);
      joint.g1_angle_deg = angle * 180.0 / std::numbers::pi;
    }
    c0 = c0 && joint.c0_jump <= tol0;
    c1 = c1 && joint.c1_jump <= tol1;
    c2 = c2 && joint.c2_jump <= tol2;
    g1 = g1 && joint.c0_jump <= tol0 && !joint.zero_tangent &&
         joint.g1_angle_deg * std::numbers::pi / 180.0 <= 1e-6;
    report.zero_tangents += joint.zero_tangent ? 1 : 0;
    report.worst_c0 = std::max(report.worst_c0, joint.c0_jump);
    report.worst_c1 = std::max(report.worst_c1, joint.c1_jump);
    report.worst_c2 = std::max(report.worst_c2, joint.c2_jump);
    report.worst_g1_deg = std::max(report.worst_g1_deg, joint.g1_angle_deg);
    report.joints.push_back(joint);
  }
  report.parametric_order = !c0 ? -1 : !c1 ? 0 : !c2 ? 1 : 2;
  report.g1 = g1;
  return report;
}

std::string ContinuityReport::summary() const {
  std::ostringstream out;
  if (joints.empty()) return "one segment: no joints (a single cubic is C-infinity)";
  auto worst_joint = [&](double JointReport::*field) {
    const auto it =
        std::max_element(joints.begin(), joints.end(),
                         [&](const auto& a, const auto& b) { return a.*field < b.*field; });
    return std::to_string(it->left) + "/" + std::to_string(it->right);
  };
  switch (parametric_order) {
    case -1:
      out << "not C0 (worst gap " << worst_c0 << " at joint " << worst_joint(&JointReport::c0_jump)
          << ")";
      break;
    case 0:
      out << "C0 (not C1: worst first-derivative jump " << worst_c1 << " at joint "
          << worst_joint(&JointReport::c1_jump) << ")";
      break;
    case 1:
      out << "C1 (not C2: worst second-derivative jump " << worst_c2 << " at joint "
          << worst_joint(&JointReport::c2_jump) << ")";
      break;
    default:
      out << "C2";
  }
  if (g1) {
    out << ", G1";
  } else if (parametric_order >= 0) {
    out << ", not G1 (worst tangent angle " << worst_g1_deg << " deg";
    if (zero_tangents > 0) out << ", " << zero_tangents << " joint(s) with a zero tangent";
    out << ")";
  }
  return out.str();
}

}  // namespace vks
