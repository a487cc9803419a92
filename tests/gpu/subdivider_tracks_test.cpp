// gpu::Subdivider on every course track (VKS_USC_TRACKS), read as the three bases every track
// allows, in every mode, against the CPU reference under the ambiguity policy.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <glm/geometric.hpp>
#include <iostream>
#include <string>

#include "screen_geometry.hpp"
#include "subdivider_fixture.hpp"
#include "subdivision_comparison.hpp"
#include "vkspline/core/track.hpp"

namespace vks::gpu_test {
namespace {

namespace fs = std::filesystem;
using vks::testing::perspective_camera;

// Every course track, read as the three bases every track allows, in every mode.
TEST_F(SubdividerTest, every_course_track_in_every_mode) {
  const fs::path folder = fs::path(VKS_USC_TRACKS) / "splines";
  if (!fs::is_directory(folder)) {
    if (running_in_ci()) FAIL() << "CI=true and no course tracks at " << folder;
    GTEST_SKIP() << "no course tracks at " << folder;
  }
  SubdivisionReport per_mode[4];
  std::size_t tracks = 0;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.path().extension() != ".sp") continue;
    const Track track = load_track(entry.path());
    ++tracks;
    for (const Curve& c : track.curves) {
      const gpu::ResidentCurve curve(context(), c.points);
      double extent = 0.0;
      for (const Vec3& p : c.points) extent = std::max(extent, glm::length(p - c.points[0]));
      for (BasisType basis : {BasisType::CatmullRom, BasisType::BSpline, BasisType::Natural}) {
        const CurveSpec spec{basis, kDefaultTension, false};
        if (point_count_error(basis, c.points.size(), false)) continue;
        const Spline spline(c.points, spec);
        const std::string label =
            entry.path().filename().string() + " " + std::string(basis_name(basis));
        for (int m = 0; m < 4; ++m) {
          SubdivisionOptions options;
          options.mode = static_cast<SubdivisionMode>(m);
          options.length = 0.02 * std::max(extent, 1.0);
          options.tolerance = 1e-3 * std::max(extent, 1.0);
          if (options.mode == SubdivisionMode::ScreenFlatness) {
            options.tolerance = 0.5;
            options.screen = perspective_camera(3.0 * std::max(extent, 1.0), 1920, 1080);
            options.screen.fallback_tolerance = 1e-3 * std::max(extent, 1.0);
          }
          per_mode[m].merge(run_and_compare(curve, spline, options, label).report);
        }
      }
    }
  }
  EXPECT_GE(tracks, 14u);
  const char* names[] = {"recursive", "max-length", "flatness", "screen"};
  for (int m = 0; m < 4; ++m) {
    std::cout << "[ tracks   ] " << names[m] << ": " << per_mode[m].summary() << "\n";
    RecordProperty(names[m], per_mode[m].summary());
    if (static_cast<SubdivisionMode>(m) != SubdivisionMode::Recursive) {
      EXPECT_LE(per_mode[m].ambiguous, ambiguity_cap(per_mode[m].expected_ambiguous))
          << names[m] << ": " << per_mode[m].summary();
    }
  }
}

}  // namespace
}  // namespace vks::gpu_test
