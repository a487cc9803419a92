#include "subdivider_fixture.hpp"

#include "gpu/detail/subdivision_modes.hpp"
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
  out.report = gpu::mode_info(options.mode).bounded
                   ? compare_bounded(spline, options, out.run.vertices, label)
                   : compare_recursive(spline, options, out.run.vertices, out.run.summary, label);
  EXPECT_TRUE(out.report.passed()) << out.report.first_failure;
  return out;
}

void SubdividerTest::for_each_sweep_curve(std::uint32_t seed, const SweepVisit& visit) {
  for (const CurveCase& c : kCurveCases) {
    for (double extent : {1e-3, 1.0, 1e5}) {
      const auto points = vks::testing::random_points(c.n, extent, seed);
      const Spline spline(points, {c.basis, 0.5, c.closed});
      const gpu::ResidentCurve curve(context(), points);
      visit(c, extent, spline, curve);
    }
  }
}

}  // namespace vks::gpu_test
