// What gpu::Subdivider refuses, before any GPU work: lengths and tolerances the CPU refuses
// or float32 cannot hold, curves the basis cannot use, and outputs over the vertex limit or
// 32 bits (without allocating them).
#include <gtest/gtest.h>

#include <chrono>
#include <limits>

#include "expect_error.hpp"
#include "random_points.hpp"
#include "subdivider_fixture.hpp"
#include "vkspline/core/error.hpp"
#include "vkspline/gpu/resident_pieces.hpp"

namespace vks::gpu_test {
namespace {

using vks::testing::random_points;

TEST_F(SubdividerTest, bad_lengths_and_tolerances_are_refused_before_any_work) {
  const auto points = random_points(6, 1.0, 1);
  const CurveSpec spec{BasisType::CatmullRom, 0.5, false};
  const gpu::ResidentCurve curve(context(), points);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {0.0, -1.0, nan, inf, 1e-60, 1e60}) {
    for (auto mode : kAllSubdivisionModes) {
      SubdivisionOptions options;
      options.mode = mode;
      options.length = bad;
      options.tolerance = bad;
      EXPECT_ERROR(run_gpu(subdivider(), curve, spec, options), vks::ErrorCode::BadInput) << bad;
    }
  }
  // Too few points for the basis, a non-finite tension.
  EXPECT_THROW(run_gpu(subdivider(), curve, {BasisType::Bezier, 0.5, false}, {}), SplineError);
  EXPECT_THROW(run_gpu(subdivider(), curve, {BasisType::CatmullRom, nan, false}, {}), SplineError);
}

TEST_F(SubdividerTest, huge_outputs_are_refused_without_allocating_them) {
  const auto points = random_points(8, 1e6, 1);
  const CurveSpec spec{BasisType::CatmullRom, 0.5, false};
  const gpu::ResidentCurve curve(context(), points);
  SubdivisionOptions options;
  options.mode = SubdivisionMode::MaxLength;
  options.length = 1e-3;  // ~1e10 lines a segment: the counts saturate
  EXPECT_ERROR(run_gpu(subdivider(), curve, spec, options), vks::ErrorCode::LimitExceeded);
  options.length = 1.0;  // ~1e7 lines in all: above a small limit
  options.max_vertices = 100000;
  EXPECT_ERROR(run_gpu(subdivider(), curve, spec, options), vks::ErrorCode::LimitExceeded);
  options.mode = SubdivisionMode::Flatness;
  options.tolerance = 1e-6;
  EXPECT_ERROR(run_gpu(subdivider(), curve, spec, options), vks::ErrorCode::LimitExceeded);
  options.mode = SubdivisionMode::Recursive;
  options.length = 1.0;
  options.max_depth = 24;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_ERROR(run_gpu(subdivider(), curve, spec, options), vks::ErrorCode::LimitExceeded);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10))
      << "the recursion must stop at the budget, level by level";
}

// A SubdivisionMode value outside the enum fails loudly on the host, before any dispatch, for
// every entry point and either kind of source; the same options in a known mode run.
TEST_F(SubdividerTest, a_mode_outside_the_enum_is_refused_as_bad_input) {
  const gpu::ResidentCurve curve(context(), random_points(8, 1.0, 2));
  const gpu::ResidentPieces pieces = gpu::ResidentPieces::catmull_rom(curve, 0.5, false);
  const gpu::CurveSource cubic(curve, {BasisType::CatmullRom, 0.5, false});
  for (const gpu::CurveSource& source : {cubic, gpu::CurveSource(pieces)}) {
    const char* kind = source.is_pieces() ? "pieces" : "cubic";
    SubdivisionOptions options;
    EXPECT_GT(gpu::subdivide_all(subdivider(), source, options).size(), 1u) << kind;
    for (int unknown : {static_cast<int>(kAllSubdivisionModes.size()), 9, -1}) {
      options.mode = static_cast<SubdivisionMode>(unknown);
      EXPECT_ERROR(gpu::subdivide_all(subdivider(), source, options), vks::ErrorCode::BadInput)
          << kind << " mode " << unknown;
      EXPECT_ERROR(subdivider().subdivide(source, options, [](auto, auto) {}),
                   vks::ErrorCode::BadInput)
          << kind << " mode " << unknown;
      EXPECT_ERROR(subdivider().subdivide_resident(source, options, 1000), vks::ErrorCode::BadInput)
          << kind << " mode " << unknown;
    }
  }
}

}  // namespace
}  // namespace vks::gpu_test
