#include <cstdio>

#include "commands.hpp"
#include "vkspline/core/continuity.hpp"

namespace vks::cli {

int run_check(const CheckOptions& options) {
  const LoadedTrack loaded = load_curves(options.curve);
  for (std::size_t c = 0; c < loaded.curves.size(); ++c) {
    const Spline& spline = loaded.curves[c].spline;
    const ContinuityReport report = analyze_continuity(spline);
    std::printf(
        "curve %zu '%s': %s, %s, %zu points, %zu segments\n", c,
        loaded.curves[c].curve->name.c_str(), std::string(basis_name(spline.spec().basis)).c_str(),
        spline.spec().closed ? "closed" : "open", spline.points().size(), spline.segment_count());
    std::printf("  continuity: %s\n", report.summary().c_str());
    std::printf(
        "  worst jumps: C0 %.3g, C1 %.3g, C2 %.3g, tangent angle %.3g deg "
        "(tolerance %.3g)\n",
        report.worst_c0, report.worst_c1, report.worst_c2, report.worst_g1_deg, report.tolerance);
    for (const JointReport& joint : report.joints) {
      const bool notable = joint.zero_tangent || joint.c0_jump > report.tolerance;
      if (!options.joints && !notable) continue;
      std::printf("  joint %zu/%zu: C0 %.3g  C1 %.3g  C2 %.3g  angle %.3g deg%s\n", joint.left,
                  joint.right, joint.c0_jump, joint.c1_jump, joint.c2_jump, joint.g1_angle_deg,
                  joint.zero_tangent ? "  ZERO TANGENT" : "");
    }
  }
  return 0;
}

}  // namespace vks::cli
