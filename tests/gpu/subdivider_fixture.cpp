#include "subdivider_fixture.hpp"

#include "gpu/detail/subdivision_modes.hpp"
#include "local_frame.hpp"
#include "random_points.hpp"
#include "subdivision_comparison.hpp"

namespace vks::gpu_test {

std::unique_ptr<gpu::Subdivider> SubdividerTest::shared_;

RunResult run_gpu(gpu::Subdivider& subdivider, const gpu::ResidentCurve& curve,
                  const CurveSpec& spec, const SubdivisionOptions& options) {
  RunResult out;
  out.vertices = gpu::subdivide_all(subdivider, {curve, spec}, options, &out.summary);
  return out;
}

std::string describe(const CurveCase& c, const std::string& what) {
  return std::string(basis_name(c.basis)) + (c.closed ? " closed " : " open ") + what;
}

Checked SubdividerTest::run_and_compare(const gpu::ResidentCurve& curve, const Spline& spline,
                                        const SubdivisionOptions& options,
                                        const std::string& label) {
  Checked out{.run = run_gpu(subdivider(), curve, spline.spec(), options)};
  EXPECT_EQ(out.run.summary.origin, curve.origin()) << label;
  // The comparisons rerun the GPU's float arithmetic: in its frame, relative to the origin.
  const Spline local = local_spline(spline, curve.origin());
  const SubdivisionOptions local_modes = local_options(options, curve.origin());
  out.report =
      gpu::mode_info(options.mode).bounded
          ? compare_bounded(local, local_modes, out.run.vertices, label)
          : compare_recursive(local, local_modes, out.run.vertices, out.run.summary, label);
  EXPECT_TRUE(out.report.passed()) << out.report.first_failure;
  return out;
}

void SubdividerTest::for_each_sweep_curve(std::uint32_t seed, const SweepVisit& visit) {
  for (const CurveCase& c : kCurveCases) {
    for (double extent : {1e-3, 1.0, 1e5}) {
      const auto points = vks::testing::random_points(c.n, extent, seed);
      const Spline spline(points, {c.basis, 0.5, c.closed});
      const gpu::ResidentCurve curve(context(), points, {.roles = point_roles(c.basis)});
      visit(c, extent, spline, curve);
    }
  }
}

}  // namespace vks::gpu_test
