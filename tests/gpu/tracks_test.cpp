// Every course track through every basis its point count allows, GPU against the reference.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <map>

#include "compare.hpp"
#include "gpu_fixture.hpp"
#include "vkspline/core/track.hpp"

namespace vks::gpu_test {
namespace {

namespace fs = std::filesystem;

class UscTracks : public GpuTest {};

TEST_F(UscTracks, every_course_track_matches_reference_in_every_applicable_basis) {
  const fs::path folder = fs::path(VKS_USC_TRACKS) / "splines";
  if (!fs::is_directory(folder)) {
    if (running_in_ci()) FAIL() << "CI=true and no course tracks at " << folder;
    GTEST_SKIP() << "no course tracks at " << folder;
  }
  std::map<std::string, Accuracy> per_basis;
  std::size_t tracks = 0;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.path().extension() != ".sp") continue;
    const Track track = load_track(entry.path());
    ++tracks;
    for (const Curve& curve : track.curves) {
      for (BasisType basis : kAllBases) {
        for (bool closed : {false, true}) {
          // catmull-rom, bspline and natural apply to every track long enough; bezier and
          // hermite when the count has their form (3m+1 / even).
          if (point_count_error(basis, curve.points.size(), closed)) continue;
          const std::string label = entry.path().filename().string() + " " +
                                    std::string(basis_name(basis)) + (closed ? " closed" : " open");
          for (std::uint32_t samples : {1u, 64u}) {
            const CurveSpec spec{basis, kDefaultTension, closed};
            const Accuracy accuracy =
                compare_with_reference(context(), evaluator(), curve.points, spec, samples, label);
            EXPECT_EQ(accuracy.violations, 0u) << accuracy.first_violation;
            per_basis[std::string(basis_name(basis))].merge(accuracy);
          }
        }
      }
    }
  }
  EXPECT_GE(tracks, 1u);
  for (const auto& [name, accuracy] : per_basis) {
    std::cout << "[ tracks   ] " << name << ": " << accuracy.summary() << "\n";
    RecordProperty(name, accuracy.summary());
  }
  // Every track is long enough for the three bases that always apply.
  EXPECT_TRUE(per_basis.count("catmull-rom") && per_basis.count("bspline") &&
              per_basis.count("natural"));
}

}  // namespace
}  // namespace vks::gpu_test
