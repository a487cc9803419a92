// The fixture of the gpu::Subdivider tests (subdivider_*_test.cpp): one Subdivider for the
// suite, so its pipelines compile once, gone before the context; a run that returns every
// vertex with the summary; the curves the comparisons sweep.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gpu_fixture.hpp"
#include "subdivision_report.hpp"
#include "vkspline/core/spline.hpp"
#include "vkspline/core/subdivision.hpp"
#include "vkspline/gpu/resident_curve.hpp"
#include "vkspline/gpu/subdivider.hpp"

namespace vks::gpu_test {

struct RunResult {
  std::vector<gpu::GpuVertex> vertices;
  gpu::GpuSubdivisionSummary summary;
};

RunResult run_gpu(gpu::Subdivider& subdivider, const gpu::ResidentCurve& curve,
                  const CurveSpec& spec, const SubdivisionOptions& options);

// The curves of the sweeps: every basis, open and closed where it has both.
struct CurveCase {
  BasisType basis;
  bool closed;
  std::size_t n;
};
inline constexpr CurveCase kCurveCases[] = {
    {BasisType::CatmullRom, false, 12}, {BasisType::CatmullRom, true, 9},
    {BasisType::BSpline, false, 10},    {BasisType::BSpline, true, 8},
    {BasisType::Bezier, false, 10},     {BasisType::Bezier, true, 9},
    {BasisType::Hermite, false, 10},    {BasisType::Natural, false, 8},
    {BasisType::Natural, true, 8}};

std::string describe(const CurveCase& c, const std::string& what);

// A GPU run checked against the CPU reference.
struct Checked {
  RunResult run;
  SubdivisionReport report;
};

class SubdividerTest : public GpuTest {
 protected:
  static void TearDownTestSuite() { shared_.reset(); }
  static gpu::Subdivider& subdivider() {
    if (!shared_) shared_ = std::make_unique<gpu::Subdivider>(context());
    return *shared_;
  }
  // Runs `options` on `curve` read as `spline` is, compares the output with the CPU
  // reference (compare_recursive in Recursive mode, else compare_bounded) and fails the test
  // unless the comparison passed. `label` names the case in failure texts.
  static Checked run_and_compare(const gpu::ResidentCurve& curve, const Spline& spline,
                                 const SubdivisionOptions& options, const std::string& label);
  // The sweep of the mode tests: every kCurveCases curve, its points random_points(n, extent,
  // seed) at extents 1e-3, 1 and 1e5, resident.
  using SweepVisit = std::function<void(const CurveCase& c, double extent, const Spline& spline,
                                        const gpu::ResidentCurve& curve)>;
  static void for_each_sweep_curve(std::uint32_t seed, const SweepVisit& visit);

 private:
  static std::unique_ptr<gpu::Subdivider> shared_;
};

}  // namespace vks::gpu_test
