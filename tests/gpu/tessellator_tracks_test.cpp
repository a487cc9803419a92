// gpu::Tessellator on every course track (VKS_USC_TRACKS): Catmull-Rom by max length and by
// flatness within the bound and the guarantees, and a tube along each.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <glm/geometric.hpp>
#include <iostream>
#include <string>

#include "tess_tube_check.hpp"
#include "tessellator_fixture.hpp"
#include "vkspline/core/track.hpp"

namespace vks::gpu_test {
namespace {

namespace fs = std::filesystem;

TEST_F(TessellatorTest, every_course_track_tessellates_within_bound_and_guarantees) {
  const fs::path folder = fs::path(VKS_USC_TRACKS) / "splines";
  if (!fs::is_directory(folder)) {
    if (running_in_ci()) FAIL() << "CI=true and no course tracks at " << folder;
    GTEST_SKIP() << "no course tracks at " << folder;
  }
  std::size_t tracks = 0;
  CaptureReport worst;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.path().extension() != ".sp") continue;
    const Track track = load_track(entry.path());
    ++tracks;
    for (const Curve& curve_data : track.curves) {
      // Catmull-Rom, the course's basis, by max length (a 200th of the track's extent) and by
      // flatness; a tube along it.
      Vec3 lo(curve_data.points.front()), hi(lo);
      for (const Vec3& p : curve_data.points) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
      }
      const double extent = std::max(glm::length(hi - lo), 1e-3);
      const CurveSpec spec{BasisType::CatmullRom, 0.5, false};
      if (point_count_error(spec.basis, curve_data.points.size(), false)) continue;
      const std::string name = entry.path().filename().string();
      for (const SubdivisionOptions& options :
           {max_length(extent / 200), flatness(extent / 2000)}) {
        worst.merge(capture_and_check(curve_data.points, spec, options, name));
      }
      const Spline spline(curve_data.points, spec);
      const gpu::ResidentCurve curve(context(), curve_data.points);
      gpu::TubeOptions tube;
      tube.radius = extent / 300;
      const gpu::TubeCapture capture =
          tessellator().capture_tube({curve, spec}, max_length(extent / 100), tube);
      const TubeReport tube_report = check_tube(spline, capture, true, name + " tube");
      EXPECT_EQ(tube_report.violations, 0u) << tube_report.first_violation;
    }
  }
  EXPECT_GE(tracks, 1u);
  std::cout << "[ tess     ] " << tracks << " course tracks: " << worst.summary() << "\n";
  RecordProperty("tracks", worst.summary());
}

}  // namespace
}  // namespace vks::gpu_test
