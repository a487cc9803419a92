// What gpu::Tessellator refuses, before any GPU work: the recursive mode, lengths and
// tolerances the CPU refuses or float32 cannot hold, curves the basis cannot use, outputs over
// the vertex limit, tubes with too few or too many sides.
#include <gtest/gtest.h>

#include <cmath>

#include "expect_error.hpp"
#include "tessellator_fixture.hpp"
#include "vkspline/core/error.hpp"

namespace vks::gpu_test {
namespace {

TEST_F(TessellatorTest, refuses_what_it_cannot_tessellate) {
  const auto points = random_points_mt64(6, 1.0, 61);
  const gpu::ResidentCurve curve(context(), points);
  const CurveSpec spec{BasisType::CatmullRom, 0.5, false};
  SubdivisionOptions recursive;
  recursive.mode = SubdivisionMode::Recursive;
  EXPECT_ERROR((void)tessellator().capture_curve({curve, spec}, recursive),
               vks::ErrorCode::BadInput);
  EXPECT_ERROR((void)tessellator().capture_curve({curve, spec}, max_length(0.0)),
               vks::ErrorCode::BadInput);
  EXPECT_ERROR((void)tessellator().capture_curve({curve, spec}, flatness(std::nan(""))),
               vks::ErrorCode::BadInput);
  EXPECT_ERROR((void)tessellator().capture_curve({curve, spec}, max_length(1e-60)),
               vks::ErrorCode::BadInput);                 // not a positive float32
  const CurveSpec bezier{BasisType::Bezier, 0.5, false};  // 6 points are not 3m + 1
  EXPECT_THROW((void)tessellator().capture_curve({curve, bezier}, max_length(0.1)), SplineError);
  SubdivisionOptions too_many = max_length(1e-4);
  too_many.max_vertices = 1000;
  EXPECT_ERROR((void)tessellator().capture_curve({curve, spec}, too_many),
               vks::ErrorCode::LimitExceeded);
  gpu::TubeOptions tube;
  tube.sides = 2;
  EXPECT_ERROR((void)tessellator().capture_tube({curve, spec}, max_length(0.1), tube),
               vks::ErrorCode::BadInput);
  tube.sides = 65;
  EXPECT_ERROR((void)tessellator().capture_tube({curve, spec}, max_length(0.1), tube),
               vks::ErrorCode::BadInput);
}

// A SubdivisionMode value outside the enum fails loudly on the host, before any dispatch, for
// curves, tubes and frames; the same options in a known mode run.
TEST_F(TessellatorTest, a_mode_outside_the_enum_is_refused_as_bad_input) {
  const gpu::ResidentCurve curve(context(), random_points_mt64(6, 1.0, 62));
  const gpu::CurveSource source(curve, {BasisType::CatmullRom, 0.5, false});
  SubdivisionOptions options = max_length(0.5);
  EXPECT_GT(tessellator().capture_curve(source, options).vertices.size(), 1u);
  gpu::RenderOptions view;
  view.width = view.height = 16;
  for (int unknown : {static_cast<int>(kAllSubdivisionModes.size()), 9, -1}) {
    options.mode = static_cast<SubdivisionMode>(unknown);
    EXPECT_ERROR((void)tessellator().capture_curve(source, options), vks::ErrorCode::BadInput)
        << "mode " << unknown;
    EXPECT_ERROR((void)tessellator().capture_tube(source, options, gpu::TubeOptions{}),
                 vks::ErrorCode::BadInput)
        << "mode " << unknown;
    EXPECT_ERROR((void)tessellator().render(source, options, view), vks::ErrorCode::BadInput)
        << "mode " << unknown;
  }
}

}  // namespace
}  // namespace vks::gpu_test
