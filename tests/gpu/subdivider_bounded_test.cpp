// The bounded modes of gpu::Subdivider (MaxLength, Flatness, ScreenFlatness: count -> scan
// -> emit) against the CPU reference (vks::subdivide) under the ambiguity policy of
// docs/SUBDIVISION.md (subdivision_comparison.hpp), and their guarantees checked on the GPU
// output itself, independently of the method.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <iostream>
#include <vector>

#include "gpu/detail/subdivision_modes.hpp"
#include "mode_examples.hpp"
#include "random_points.hpp"
#include "screen_geometry.hpp"
#include "subdivider_fixture.hpp"
#include "subdivision_comparison.hpp"
#include "vkspline/core/reference.hpp"

namespace vks::gpu_test {
namespace {

using vks::testing::perspective_camera;
using vks::testing::random_points;

TEST_F(SubdividerTest, bounded_modes_match_the_cpu_and_keep_their_guarantees) {
  SubdivisionReport max_length, flatness, screen;
  for_each_sweep_curve(7, [&](const CurveCase& c, double extent, const Spline& spline,
                              const gpu::ResidentCurve& curve) {
    for (double fraction : {0.3, 0.02}) {
      SubdivisionOptions options;
      options.mode = SubdivisionMode::MaxLength;
      options.length = fraction * extent;
      const Checked r = run_and_compare(curve, spline, options, describe(c, "max-length"));
      EXPECT_EQ(r.run.summary.vertex_count, r.run.vertices.size());
      max_length.merge(r.report);
    }
    for (double fraction : {1e-2, 1e-4}) {
      SubdivisionOptions options;
      options.mode = SubdivisionMode::Flatness;
      options.tolerance = fraction * extent;
      flatness.merge(run_and_compare(curve, spline, options, describe(c, "flatness")).report);
    }
    SubdivisionOptions options;
    options.mode = SubdivisionMode::ScreenFlatness;
    options.tolerance = 0.5;
    options.screen = perspective_camera(6.0 * extent, 1920, 1080);
    options.screen.fallback_tolerance = 1e-3 * extent;
    const Checked r = run_and_compare(curve, spline, options, describe(c, "screen"));
    EXPECT_EQ(r.run.summary.segments_behind_camera, 0u);
    screen.merge(r.report);
  });
  std::cout << "[ subdiv   ] max-length: " << max_length.summary() << "\n"
            << "[ subdiv   ] flatness:   " << flatness.summary() << "\n"
            << "[ subdiv   ] screen:     " << screen.summary() << "\n";
  // An ambiguous segment is excused from matching the CPU: their number is capped.
  for (const SubdivisionReport* r : {&max_length, &flatness, &screen}) {
    EXPECT_LE(r->ambiguous, ambiguity_cap(r->expected_ambiguous)) << r->summary();
  }
  RecordProperty("max_length", max_length.summary());
  RecordProperty("flatness", flatness.summary());
  RecordProperty("screen", screen.summary());
}

// Every row of the GPU's mode table (gpu/detail/subdivision_modes.hpp) runs on the subdivider
// and matches the CPU reference on every sweep curve: a mode without its shader code (the count
// pass flags it and the run throws), its float32 mirror (subdivision_comparison.cpp) or its CPU
// reference fails here.
TEST_F(SubdividerTest, every_mode_of_the_table_matches_the_cpu) {
  for (const gpu::ModeInfo& info : gpu::kSubdivisionModes) {
    SubdivisionReport report;
    const std::string name = vks::testing::mode_spelling(info.mode);
    for_each_sweep_curve(23, [&](const CurveCase& c, double extent, const Spline& spline,
                                 const gpu::ResidentCurve& curve) {
      SubdivisionOptions options = vks::testing::example_options(info.mode, extent);
      options.max_depth = 8;
      const Checked r = run_and_compare(curve, spline, options, describe(c, name));
      EXPECT_EQ(r.run.summary.vertex_count, r.run.vertices.size()) << name;
      EXPECT_GT(r.run.vertices.size(), 0u) << name;
      report.merge(r.report);
    });
    std::cout << "[ subdiv   ] " << name << ": " << report.summary() << "\n";
    EXPECT_LE(report.ambiguous, ambiguity_cap(report.expected_ambiguous)) << name;
  }
}

TEST_F(SubdividerTest, max_length_count_stays_within_twice_the_ideal) {
  for (const CurveCase& c : kCurveCases) {
    const auto points = random_points(c.n, 10.0, 11);
    const CurveSpec spec{c.basis, 0.5, c.closed};
    const Spline spline(points, spec);
    const ReferenceEvaluator ref(spline);
    double arc = 0.0;
    for (std::size_t k = 0; k < ref.segment_count(); ++k) {
      Vec3 prev = ref.at(k, 0.0).position;
      for (int i = 1; i <= 4000; ++i) {
        const Vec3 p = ref.at(k, i / 4000.0).position;
        arc += glm::length(p - prev);
        prev = p;
      }
    }
    const gpu::ResidentCurve curve(context(), points);
    SubdivisionOptions options;
    options.mode = SubdivisionMode::MaxLength;
    options.length = arc / 2000.0;
    const RunResult r = run_gpu(subdivider(), curve, spec, options);
    const double lines = static_cast<double>(r.vertices.size() - (c.closed ? 0 : 1));
    const double ideal = arc / options.length;
    EXPECT_GE(lines, ideal * 0.999) << describe(c, "");
    EXPECT_LE(lines, 2.0 * ideal) << describe(c, "");
  }
}

TEST_F(SubdividerTest, screen_flatness_falls_back_behind_the_camera_like_the_cpu) {
  ScreenSpace screen;
  screen.view_projection = glm::perspective(glm::radians(60.0), 1.0, 0.1, 100.0) *
                           glm::lookAt(glm::dvec3(0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1));
  screen.viewport_width = 1000;
  screen.viewport_height = 1000;
  screen.fallback_tolerance = 0.01;
  const std::vector<Vec3> points = {{-1, 5, 0}, {0, 6, 0},  {1, 5, 0},  {1, 2, 0},
                                    {1, -3, 0}, {0, -4, 0}, {-1, -3, 0}};
  const CurveSpec spec{BasisType::Bezier, 0.5, false};
  const Spline spline(points, spec);
  const gpu::ResidentCurve curve(context(), points);
  SubdivisionOptions options;
  options.mode = SubdivisionMode::ScreenFlatness;
  options.tolerance = 1.0;
  options.screen = screen;
  const Checked r = run_and_compare(curve, spline, options, "behind the camera");
  EXPECT_EQ(r.run.summary.segments_behind_camera, 1u);
}

}  // namespace
}  // namespace vks::gpu_test
