// The recursive mode of gpu::Subdivider (breadth-first midpoint splits) against the CPU
// reference: the same u set outside ambiguous split decisions (subdivision_comparison.hpp),
// the depth limit reported like the CPU's, and the classic test's flaw reproduced.
#include <gtest/gtest.h>

#include <iostream>
#include <string>
#include <vector>

#include "expect_error.hpp"
#include "random_points.hpp"
#include "subdivider_fixture.hpp"
#include "subdivision_comparison.hpp"

namespace vks::gpu_test {
namespace {

using vks::testing::random_points;

TEST_F(SubdividerTest, recursive_gives_the_cpu_u_set_outside_ambiguous_decisions) {
  // Lines of 1/2 to 1/250 of the points' extent: the shorter the line against the
  // coordinates, the wider the float32 window around L (the evaluator's bound is relative
  // to the coordinates), the more decisions are ambiguous.
  const double fractions[] = {0.5, 0.05, 0.004};
  SubdivisionReport per_fraction[3];
  for_each_sweep_curve(3, [&](const CurveCase& c, double extent, const Spline& spline,
                              const gpu::ResidentCurve& curve) {
    for (int f = 0; f < 3; ++f) {
      SubdivisionOptions options;
      options.mode = SubdivisionMode::Recursive;
      options.length = fractions[f] * extent;
      const Checked r = run_and_compare(curve, spline, options, describe(c, "recursive"));
      EXPECT_GT(r.run.summary.levels, 0u);
      per_fraction[f].merge(r.report);
    }
  });
  for (int f = 0; f < 3; ++f) {
    const std::string name =
        "recursive L = " + std::to_string(fractions[f]).substr(0, 5) + " extent";
    std::cout << "[ subdiv   ] " << name << ": " << per_fraction[f].summary() << "\n";
    RecordProperty(name, per_fraction[f].summary());
  }
}

TEST_F(SubdividerTest, recursive_reports_the_depth_limit_like_the_cpu) {
  const auto points = random_points(6, 10.0, 3);
  const CurveSpec spec{BasisType::CatmullRom, 0.5, false};
  const Spline spline(points, spec);
  const gpu::ResidentCurve curve(context(), points);
  SubdivisionOptions options;
  options.mode = SubdivisionMode::Recursive;
  options.length = 1e-6;
  options.max_depth = 4;
  const RunResult r = run_gpu(subdivider(), curve, spec, options);
  EXPECT_EQ(r.summary.segments_at_depth_limit, spline.segment_count());
  EXPECT_EQ(r.summary.levels, 5u);
  EXPECT_EQ(r.vertices.size(), spline.segment_count() * 16 + 1);
  const SubdivisionReport rep =
      compare_recursive(spline, options, r.vertices, r.summary, "depth limit");
  EXPECT_TRUE(rep.passed()) << rep.first_failure;
  // The deepest level the GPU represents exactly, and one more refused.
  options.max_depth = gpu::Subdivider::kMaxDepth;
  options.length = 0.5;
  EXPECT_NO_THROW(run_gpu(subdivider(), curve, spec, options));
  options.max_depth = gpu::Subdivider::kMaxDepth + 1;
  EXPECT_ERROR(run_gpu(subdivider(), curve, spec, options), vks::ErrorCode::BadInput);
}

TEST_F(SubdividerTest, recursive_flaw_draws_a_loop_segment_as_one_line_on_the_gpu_too) {
  const std::vector<Vec3> loop = {{0, 0, 0}, {3, 3, 0}, {-3, 3, 0}, {0, 0, 0}};
  const CurveSpec spec{BasisType::Bezier, 0.5, false};
  const gpu::ResidentCurve curve(context(), loop);
  SubdivisionOptions options;
  options.mode = SubdivisionMode::Recursive;
  options.length = 0.01;
  const RunResult recursive = run_gpu(subdivider(), curve, spec, options);
  EXPECT_EQ(recursive.vertices.size(), 2u) << "the classic test sees |p(1) - p(0)| = 0 and stops";
  options.mode = SubdivisionMode::MaxLength;
  const RunResult bounded = run_gpu(subdivider(), curve, spec, options);
  EXPECT_GT(bounded.vertices.size(), 200u) << "the guaranteed mode follows the loop";
}

}  // namespace
}  // namespace vks::gpu_test
