// gpu::Subdivider on degenerate segments (a point, collinear and backtracking control
// points, a cusp, huge and tiny curves, a tiny curve far from the origin): minimal, correct
// output in every mode, checked against the CPU reference like any other curve.
#include <gtest/gtest.h>

#include <algorithm>
#include <glm/geometric.hpp>
#include <vector>

#include "local_frame.hpp"
#include "subdivider_fixture.hpp"
#include "subdivision_comparison.hpp"

namespace vks::gpu_test {
namespace {

TEST_F(SubdividerTest, degenerate_segments_give_correct_minimal_output) {
  struct Shape {
    const char* name;
    std::vector<Vec3> points;
  };
  const Shape shapes[] = {
      {"one point", {{1, 2, 3}, {1, 2, 3}, {1, 2, 3}, {1, 2, 3}}},
      {"collinear", {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}}},
      {"collinear backtrack", {{0, 0, 0}, {3, 0, 0}, {-1, 0, 0}, {2, 0, 0}}},
      {"cusp", {{0, 0, 0}, {2, 2, 0}, {0, 2, 0}, {2, 0, 0}}},
      {"huge", {{1e6, -1e6, 5e5}, {-1e6, 1e6, 1e6}, {1e6, 1e6, -1e6}, {-1e6, -1e6, 0}}},
      {"tiny", {{1e-3, 0, 0}, {0, 1e-3, 0}, {-1e-3, 0, 1e-3}, {0, -1e-3, 0}}},
      {"tiny far away",
       {{1e4, 1e4, 0}, {1e4 + 1e-3, 1e4, 0}, {1e4, 1e4 + 1e-3, 0}, {1e4, 1e4, 1e-3}}},
  };
  const CurveSpec spec{BasisType::Bezier, 0.5, false};
  for (const Shape& shape : shapes) {
    const Spline spline(shape.points, spec);
    const gpu::ResidentCurve curve(context(), shape.points);
    double extent = 0.0;
    for (const Vec3& p : shape.points) extent = std::max(extent, glm::length(p - shape.points[0]));
    const double scale = extent > 0.0 ? extent : 1.0;
    for (auto mode :
         {SubdivisionMode::MaxLength, SubdivisionMode::Flatness, SubdivisionMode::Recursive}) {
      SubdivisionOptions options;
      options.mode = mode;
      options.length = 0.05 * scale;
      options.tolerance = 1e-3 * scale;
      const RunResult r = run_gpu(subdivider(), curve, spec, options);
      ASSERT_GE(r.vertices.size(), 2u) << shape.name;
      EXPECT_EQ(r.vertices.back().u, 1.0f) << shape.name;
      // In the GPU's frame: relative to the curve's origin.
      const Spline local = local_spline(spline, curve.origin());
      const SubdivisionReport rep =
          mode == SubdivisionMode::Recursive
              ? compare_recursive(local, options, r.vertices, r.summary, shape.name)
              : compare_bounded(local, options, r.vertices, shape.name);
      EXPECT_TRUE(rep.passed()) << rep.first_failure;
      if (extent == 0.0) {
        EXPECT_EQ(r.vertices.size(), 2u) << shape.name << ": a point is one line";
      }
    }
  }
}

}  // namespace
}  // namespace vks::gpu_test
