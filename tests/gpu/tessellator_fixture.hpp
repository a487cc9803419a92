// The fixture of the gpu::Tessellator tests (tessellator_*_test.cpp): one Tessellator for the
// suite at the device's maximum level and one at level 4 (the several-lines and
// several-pieces paths with a handful of vertices), made after the device check and gone
// before the context; a capture checked in one call; the options and curves the tests use.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "gpu_fixture.hpp"
#include "local_frame.hpp"
#include "tess_capture_check.hpp"
#include "vkspline/core/spline.hpp"
#include "vkspline/core/subdivision.hpp"
#include "vkspline/gpu/resident_curve.hpp"
#include "vkspline/gpu/tessellator.hpp"

namespace vks::gpu_test {

class TessellatorTest : public GpuTest {
 protected:
  static void TearDownTestSuite() {
    tessellator_.reset();
    low_level_.reset();
  }
  static gpu::Tessellator& tessellator() {
    if (!tessellator_) tessellator_ = std::make_unique<gpu::Tessellator>(context());
    return *tessellator_;
  }
  // max_level 4: the several-lines and several-pieces paths with a handful of vertices.
  static gpu::Tessellator& low_level() {
    if (!low_level_) {
      gpu::TessellatorOptions options;
      options.max_level = 4;
      low_level_ = std::make_unique<gpu::Tessellator>(context(), options);
    }
    return *low_level_;
  }

  // Uploads, captures and checks; fails the test on any violation.
  CaptureReport capture_and_check(const std::vector<Vec3>& points, const CurveSpec& spec,
                                  const SubdivisionOptions& options, const std::string& label,
                                  gpu::Tessellator* with = nullptr) {
    const Spline spline(points, spec);
    const gpu::ResidentCurve curve(context(), points, {.roles = point_roles(spec.basis)});
    const gpu::CurveCapture capture =
        (with ? *with : tessellator()).capture_curve({curve, spec}, options);
    EXPECT_EQ(capture.origin, curve.origin()) << label;
    // The check reruns the GPU's float arithmetic: in its frame, relative to the origin.
    const CaptureReport report = check_capture(local_spline(spline, curve.origin()), capture,
                                               local_options(options, curve.origin()), label);
    EXPECT_EQ(report.violations, 0u) << report.first_violation;
    EXPECT_EQ(capture.clamped_segments, 0u) << label;
    return report;
  }

 private:
  static std::unique_ptr<gpu::Tessellator> tessellator_;
  static std::unique_ptr<gpu::Tessellator> low_level_;
};

SubdivisionOptions max_length(double length);
SubdivisionOptions flatness(double tolerance);

// n points extent * (x, y, z), x, y, z uniform in [-1, 1] from mt19937_64(seed): the
// tessellator tests' generator (the subdivision tests' is random_points.hpp's mt19937).
std::vector<Vec3> random_points_mt64(std::size_t n, double extent, std::uint64_t seed);

}  // namespace vks::gpu_test
