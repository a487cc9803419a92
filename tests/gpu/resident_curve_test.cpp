// Upload once: the control points go to the device one time; every later evaluation, with
// any sample count, tension, basis or closed flag, re-dispatches on the resident buffer.
#include "vkspline/gpu/resident_curve.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "expect_error.hpp"
#include "gpu_fixture.hpp"
#include "vkspline/core/error.hpp"

namespace vks::gpu_test {
namespace {

class ResidentCurveTest : public GpuTest {};

std::vector<Vec3> spiral(std::size_t n) {
  std::vector<Vec3> points;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 0.3 * static_cast<double>(i);
    points.emplace_back(std::cos(t) * 10.0, std::sin(t) * 10.0, 0.5 * t);
  }
  return points;
}

TEST_F(ResidentCurveTest, later_evaluations_upload_no_control_points) {
  const auto points = spiral(301);  // 301 = 3*100+1 and odd: bezier open fits, hermite does not
  const std::uint64_t before = context().bytes_uploaded();
  const gpu::ResidentCurve curve(context(), points);
  EXPECT_EQ(curve.uploaded_bytes(), points.size() * 16u);  // vec4 float32 per point
  EXPECT_EQ(context().bytes_uploaded() - before, curve.uploaded_bytes());

  const std::uint64_t after_upload = context().bytes_uploaded();
  const std::vector<gpu::GpuSample> first =
      gpu::sample_all(evaluator(), {curve, {BasisType::CatmullRom, 0.5, false}}, 16);
  EXPECT_EQ(first.size(), (points.size() - 3) * 16 + 1);
  EXPECT_EQ(context().bytes_uploaded(), after_upload) << "the first evaluation uploaded data";

  // Another sample count, tension, basis and closed flag, Natural (solved on the GPU) included.
  const CurveSpec others[] = {
      {BasisType::CatmullRom, 0.3, false}, {BasisType::CatmullRom, 0.5, true},
      {BasisType::BSpline, 0.5, true},     {BasisType::Bezier, 0.5, false},
      {BasisType::Natural, 0.5, false},    {BasisType::Natural, 0.5, true},
      {BasisType::Natural, 0.5, false}};
  std::uint32_t samples = 5;
  for (const CurveSpec& spec : others) {
    const auto rows = gpu::sample_all(evaluator(), {curve, spec}, samples);
    EXPECT_EQ(rows.size(), segment_count(spec.basis, points.size(), spec.closed) * samples +
                               (spec.closed ? 0 : 1));
    EXPECT_EQ(context().bytes_uploaded(), after_upload)
        << "evaluating " << basis_name(spec.basis) << (spec.closed ? " closed" : " open")
        << " uploaded " << context().bytes_uploaded() - after_upload << " bytes";
    samples += 7;
  }
  EXPECT_EQ(curve.uploaded_bytes(), points.size() * 16u);
}

TEST_F(ResidentCurveTest, natural_tangents_follow_the_closed_flag) {
  // Open then closed then open on one resident curve: the cached tangents must be re-solved
  // each time the flag changes (the first and last runs equal, the middle one differs).
  const gpu::ResidentCurve curve(context(), spiral(40));
  const auto open = gpu::sample_all(evaluator(), {curve, {BasisType::Natural, 0.5, false}}, 8);
  const auto closed = gpu::sample_all(evaluator(), {curve, {BasisType::Natural, 0.5, true}}, 8);
  const auto open_again =
      gpu::sample_all(evaluator(), {curve, {BasisType::Natural, 0.5, false}}, 8);
  ASSERT_EQ(open.size(), open_again.size());
  EXPECT_EQ(0, std::memcmp(open.data(), open_again.data(), open.size() * sizeof(gpu::GpuSample)));
  EXPECT_NE(0, std::memcmp(open.data(), closed.data(), 8 * sizeof(gpu::GpuSample)));
}

TEST_F(ResidentCurveTest, a_point_count_the_basis_cannot_use_is_refused_per_evaluation) {
  const gpu::ResidentCurve curve(context(), spiral(6));
  EXPECT_THROW(gpu::sample_all(evaluator(), {curve, {BasisType::Bezier, 0.5, false}}, 4),
               SplineError);
  EXPECT_ERROR(gpu::sample_all(evaluator(), {curve, {BasisType::CatmullRom, 0.5, false}}, 0),
               vks::ErrorCode::BadInput);
  EXPECT_THROW(
      gpu::sample_all(evaluator(), {curve, {BasisType::CatmullRom, std::nan(""), false}}, 4),
      SplineError);
  // The same resident points still serve a basis they suit.
  EXPECT_EQ(gpu::sample_all(evaluator(), {curve, {BasisType::Hermite, 0.5, false}}, 4).size(),
            2u * 4 + 1);
  const std::vector<Vec3> bad = {Vec3(0.0), Vec3(1e300, 0.0, 0.0)};
  EXPECT_THROW(gpu::ResidentCurve(context(), bad), SplineError);
  EXPECT_THROW(gpu::ResidentCurve(context(), std::vector<Vec3>{}), SplineError);
}

}  // namespace
}  // namespace vks::gpu_test
