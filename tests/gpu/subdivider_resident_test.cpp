// gpu::Subdivider on resident data: the resident polyline (subdivide_resident), whose
// header is the draw command and whose vertices are the streamed ones, and the resident curve,
// which no subdivision uploads again.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "expect_error.hpp"
#include "random_points.hpp"
#include "screen_geometry.hpp"
#include "subdivider_fixture.hpp"
#include "vkspline/core/error.hpp"

namespace vks::gpu_test {
namespace {

using gpu::GpuVertex;

using vks::testing::perspective_camera;
using vks::testing::random_points;

TEST_F(SubdividerTest, resident_polyline_draw_command_holds_the_vertex_count) {
  const auto points = random_points(40, 5.0, 9);
  const gpu::ResidentCurve curve(context(), points);
  for (const CurveSpec& spec :
       {CurveSpec{BasisType::CatmullRom, 0.5, false}, CurveSpec{BasisType::Natural, 0.5, true}}) {
    for (auto mode :
         {SubdivisionMode::MaxLength, SubdivisionMode::Flatness, SubdivisionMode::Recursive}) {
      SubdivisionOptions options;
      options.mode = mode;
      options.length = 0.2;
      options.tolerance = 1e-3;
      const RunResult streamed = run_gpu(subdivider(), curve, spec, options);
      const std::uint64_t total = streamed.vertices.size();
      gpu::GpuSubdivisionSummary summary;
      const gpu::ResidentPolyline resident =
          subdivider().subdivide_resident({curve, spec}, options, total + 100, &summary);
      const gpu::layout::SubdivideHeader header = resident.read_header();
      EXPECT_EQ(header.vertex_count, total);
      EXPECT_EQ(header.instance_count, 1u);
      EXPECT_EQ(header.first_vertex, 0u);
      EXPECT_EQ(header.first_instance, 0u);
      EXPECT_EQ(header.total, total);
      EXPECT_EQ(summary.vertex_count, total);
      const std::vector<GpuVertex> read = resident.read_vertices(total);
      ASSERT_EQ(read.size(), total);
      EXPECT_EQ(0, std::memcmp(read.data(), streamed.vertices.data(), total * sizeof(GpuVertex)))
          << "resident and streamed vertices differ";
      // A buffer too small: the draw covers what fits, the header tells the truth.
      const gpu::ResidentPolyline small =
          subdivider().subdivide_resident({curve, spec}, options, total / 3);
      const gpu::layout::SubdivideHeader cut = small.read_header();
      EXPECT_EQ(cut.vertex_count, total / 3);
      EXPECT_EQ(cut.total, total);
      const std::vector<GpuVertex> part = small.read_vertices(total / 3);
      EXPECT_EQ(
          0, std::memcmp(part.data(), streamed.vertices.data(), part.size() * sizeof(GpuVertex)));
    }
  }
  EXPECT_ERROR(subdivider().subdivide_resident({curve, {}}, {}, 0), vks::ErrorCode::BadInput);
}

TEST_F(SubdividerTest, uploads_no_control_points) {
  const auto points = random_points(50, 3.0, 8);
  const gpu::ResidentCurve curve(context(), points);
  subdivider();  // its construction uploads the natural solver's pivot table, once
  const std::uint64_t before = context().bytes_uploaded();
  for (const CurveSpec& spec :
       {CurveSpec{BasisType::CatmullRom, 0.5, false}, CurveSpec{BasisType::Natural, 0.5, false},
        CurveSpec{BasisType::Natural, 0.5, true}}) {
    for (auto mode : kAllSubdivisionModes) {
      SubdivisionOptions options;
      options.mode = mode;
      options.length = 0.3;
      options.tolerance = mode == SubdivisionMode::ScreenFlatness ? 1.0 : 1e-3;
      options.screen = perspective_camera(20.0, 800, 600);
      run_gpu(subdivider(), curve, spec, options);
      subdivider().subdivide_resident({curve, spec}, options, 1000);
    }
  }
  EXPECT_EQ(context().bytes_uploaded(), before);
}

}  // namespace
}  // namespace vks::gpu_test
