// What gpu::Tessellator refuses, before any GPU work: the recursive mode, lengths and
// tolerances the CPU refuses or float32 cannot hold, curves the basis cannot use, outputs over
// the vertex limit, tubes with too few or too many sides.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "expect_error.hpp"
#include "tessellator_fixture.hpp"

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

}  // namespace
}  // namespace vks::gpu_test
