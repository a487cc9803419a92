#include "compare.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "error_bound.hpp"
#include "vkspline/core/reference.hpp"
#include "vkspline/gpu/resident_curve.hpp"

namespace vks::gpu_test {
namespace {

// The spacing of floats at magnitude m (m > 0, normal range).
double float_ulp(double m) {
  if (m < std::numeric_limits<float>::min()) return std::numeric_limits<float>::denorm_min();
  int exponent = 0;
  std::frexp(m, &exponent);  // m = f 2^exponent, f in [0.5, 1)
  return std::ldexp(1.0, exponent - 24);
}

std::string format_vec(const Vec3& v) {
  char text[128];
  std::snprintf(text, sizeof(text), "(%.9g, %.9g, %.9g)", v.x, v.y, v.z);
  return text;
}

}  // namespace

void Accuracy::merge(const Accuracy& other) {
  position_bound_units = std::max(position_bound_units, other.position_bound_units);
  derivative_bound_units = std::max(derivative_bound_units, other.derivative_bound_units);
  position_ulps = std::max(position_ulps, other.position_ulps);
  derivative_ulps = std::max(derivative_ulps, other.derivative_ulps);
  position_scale_ulps = std::max(position_scale_ulps, other.position_scale_ulps);
  position_error = std::max(position_error, other.position_error);
  derivative_scale_ulps = std::max(derivative_scale_ulps, other.derivative_scale_ulps);
  samples += other.samples;
  if (violations == 0 && other.violations > 0) first_violation = other.first_violation;
  violations += other.violations;
}

std::string Accuracy::summary() const {
  char text[320];
  std::snprintf(text, sizeof(text),
                "worst position error %.3g bound (%.3g ulp of |p|, %.3g ulp of scale), "
                "derivative %.3g bound (%.3g ulp of |dp|, %.3g ulp of scale), %llu samples",
                position_bound_units, position_ulps, position_scale_ulps, derivative_bound_units,
                derivative_ulps, derivative_scale_ulps, static_cast<unsigned long long>(samples));
  return text;
}

Accuracy compare_with_reference(gpu::Context& context, gpu::Evaluator& evaluator,
                                std::span<const Vec3> points, const CurveSpec& spec,
                                std::uint32_t samples_per_segment, const std::string& label) {
  const Spline spline(std::vector<Vec3>(points.begin(), points.end()), spec);
  const ReferenceEvaluator reference(spline);
  const gpu::ResidentCurve curve(context, points, {.roles = point_roles(spec.basis)});
  const ErrorBound bound(spline, curve.origin());

  Accuracy accuracy;
  std::uint64_t expected_row = 0;
  const gpu::SampleGrid grid = evaluator.sample(
      {curve, spec}, samples_per_segment,
      [&](std::span<const gpu::GpuSample> rows, std::uint64_t first_row) {
        EXPECT_EQ(first_row, expected_row) << label;
        expected_row = first_row + rows.size();
        const gpu::SampleGrid layout{spline.segment_count(), samples_per_segment, spec.closed};
        for (std::size_t i = 0; i < rows.size(); ++i) {
          const std::uint64_t row = first_row + i;
          const std::size_t k = layout.segment_of(row);
          const double t = layout.u_of(row);
          const CurvePoint want = reference.at(k, t);
          const SampleBound limit = bound.at(k, t);
          // World coordinates: the row is relative to the curve's origin.
          const Vec3 got_p = gpu::world_position(rows[i], curve.origin());
          const Vec3 got_d(rows[i].derivative[0], rows[i].derivative[1], rows[i].derivative[2]);
          const Vec3 err_p = glm::abs(got_p - want.position);
          const Vec3 err_d = glm::abs(got_d - want.d1);
          double units_p = 0.0, units_d = 0.0;
          for (int c = 0; c < 3; ++c) {
            units_p = std::max(units_p, err_p[c] / limit.position[c]);
            units_d = std::max(units_d, err_d[c] / limit.derivative[c]);
          }
          const double mag_p = std::max(
              {std::abs(want.position.x), std::abs(want.position.y), std::abs(want.position.z)});
          const double mag_d =
              std::max({std::abs(want.d1.x), std::abs(want.d1.y), std::abs(want.d1.z)});
          const double max_err_p = std::max({err_p.x, err_p.y, err_p.z});
          const double max_err_d = std::max({err_d.x, err_d.y, err_d.z});
          accuracy.position_bound_units = std::max(accuracy.position_bound_units, units_p);
          accuracy.position_error = std::max(accuracy.position_error, max_err_p);
          accuracy.derivative_bound_units = std::max(accuracy.derivative_bound_units, units_d);
          if (mag_p > 0.0)
            accuracy.position_ulps = std::max(accuracy.position_ulps, max_err_p / float_ulp(mag_p));
          if (mag_d > 0.0)
            accuracy.derivative_ulps =
                std::max(accuracy.derivative_ulps, max_err_d / float_ulp(mag_d));
          if (limit.position_scale > 0.0) {
            accuracy.position_scale_ulps =
                std::max(accuracy.position_scale_ulps, max_err_p / float_ulp(limit.position_scale));
          }
          if (limit.derivative_scale > 0.0) {
            accuracy.derivative_scale_ulps = std::max(
                accuracy.derivative_scale_ulps, max_err_d / float_ulp(limit.derivative_scale));
          }
          ++accuracy.samples;
          if (!(units_p <= 1.0 && units_d <= 1.0)) {  // NaN fails too
            if (accuracy.violations == 0) {
              accuracy.first_violation =
                  label + " row " + std::to_string(row) + " (segment " + std::to_string(k) +
                  ", u " + std::to_string(t) + "): gpu p " + format_vec(got_p) + " ref " +
                  format_vec(want.position) + " bound " + format_vec(limit.position) + "; gpu d " +
                  format_vec(got_d) + " ref " + format_vec(want.d1) + " bound " +
                  format_vec(limit.derivative);
            }
            ++accuracy.violations;
          }
        }
      });
  EXPECT_EQ(expected_row, grid.row_count()) << label;
  EXPECT_EQ(grid.segments, spline.segment_count()) << label;
  EXPECT_EQ(grid.origin, curve.origin()) << label;
  return accuracy;
}

}  // namespace vks::gpu_test
