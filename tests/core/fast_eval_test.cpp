// The fast CPU evaluator (the benchmark's competitor) gives the reference's rows, in the
// GPU's row order, within the float32 error of the power form it evaluates.
#include "vkspline/core/fast_eval.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "expect_error.hpp"
#include "random_points.hpp"
#include "vkspline/core/conversion.hpp"
#include "vkspline/core/reference.hpp"

namespace {

using vks::BasisType;
using vks::Vec3;
using vks::testing::random_points;

// Per coordinate, with c_i the power coefficients (|u| <= 1): rounding the four coefficients
// to float (4 u), u = j * (1/N) in float (2 u, times |p'| <= 3 sum|c_i|: 6 u) and Horner's
// three multiply-adds (6 roundings, each relative to at most sum|c_i|) stay below
// 16 u sum|c_i|, u = 2^-24; the derivative's 3a u^2 + 2b u + c likewise below 16 u * 3 sum|c_i|.
constexpr double kUnit = 0x1p-24;

TEST(FastEval, matches_the_reference_within_the_power_form_bound) {
  const struct {
    BasisType basis;
    bool closed;
    std::size_t n;
  } cases[] = {{BasisType::CatmullRom, false, 40}, {BasisType::CatmullRom, true, 33},
               {BasisType::BSpline, false, 25},    {BasisType::Bezier, false, 31},
               {BasisType::Hermite, true, 30},     {BasisType::Natural, false, 20}};
  for (const auto& c : cases) {
    for (double extent : {1e-3, 1.0, 1e5}) {
      const vks::Spline spline(random_points(c.n, extent, 9), {c.basis, 0.5, c.closed});
      const vks::ReferenceEvaluator ref(spline);
      for (std::uint32_t n : {1u, 7u, 64u}) {
        const vks::FastEvaluator fast(spline, {.threads = 2, .streaming_threshold_bytes = 0});
        std::vector<vks::FastSample> rows(fast.row_count(n));
        ASSERT_EQ(rows.size(), spline.segment_count() * n + (c.closed ? 0 : 1));
        fast.sample_rows(n, 0, rows);
        double worst = 0.0;
        for (std::size_t row = 0; row < rows.size(); ++row) {
          const std::size_t k = std::min<std::size_t>(row / n, spline.segment_count() - 1);
          const double u = row / n >= spline.segment_count() ? 1.0 : double(row % n) / n;
          const vks::CurvePoint expected = ref.at(k, u);
          const vks::Segment power =
              vks::to_power(vks::basis_matrix(c.basis, 0.5), spline.geometry(k));
          for (int axis = 0; axis < 3; ++axis) {
            double scale = 0.0;
            for (const Vec3& coefficient : power) scale += std::abs(coefficient[axis]);
            const double bound_p = 16.0 * kUnit * scale;
            const double bound_d = 48.0 * kUnit * scale;
            const double ep = std::abs(rows[row].position[axis] - expected.position[axis]);
            const double ed = std::abs(rows[row].derivative[axis] - expected.d1[axis]);
            worst = std::max({worst, ep / bound_p, ed / bound_d});
          }
        }
        EXPECT_LE(worst, 1.0) << vks::basis_name(c.basis) << " extent " << extent << " n " << n;
      }
    }
  }
}

TEST(FastEval, a_row_range_equals_the_same_rows_of_a_whole_run) {
  const vks::Spline spline(random_points(50, 1.0, 4), {BasisType::CatmullRom, 0.5, false});
  const vks::FastEvaluator fast(spline, {.threads = 2});
  std::vector<vks::FastSample> all(fast.row_count(10));
  fast.sample_rows(10, 0, all);
  std::vector<vks::FastSample> part(37);
  fast.sample_rows(10, 101, part);
  for (std::size_t i = 0; i < part.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(part[i].position[a], all[101 + i].position[a]);
      EXPECT_EQ(part[i].derivative[a], all[101 + i].derivative[a]);
    }
  }
  std::vector<vks::FastSample> too_many(2);
  EXPECT_ERROR(fast.sample_rows(10, all.size() - 1, too_many), vks::ErrorCode::BadInput);
  EXPECT_ERROR(fast.sample_rows(0, 0, part), vks::ErrorCode::BadInput);
}

}  // namespace
