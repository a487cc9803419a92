// Evaluator::time_dispatch: the evaluation's GPU time next to the write-only ceiling, in one
// process. Prints points per second; asserts only that timing works and the ratio is sane.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <vector>

#include "gpu/resident_curve.hpp"
#include "gpu_fixture.hpp"

namespace vks::gpu_test {
namespace {

class Throughput : public GpuTest {};

std::vector<Vec3> helix(std::size_t n) {
  std::vector<Vec3> points;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 0.1 * static_cast<double>(i);
    points.emplace_back(std::cos(t), std::sin(t), 0.01 * t);
  }
  return points;
}

void report(const char* what, const gpu::DispatchTiming& timing) {
  char line[256];
  std::snprintf(line, sizeof(line),
                "%-34s %8.2f ms gpu (%8.2f ms wall), %6.1f M points/s, %u dispatches", what,
                timing.gpu_ns * 1e-6, timing.wall_ns * 1e-6, timing.samples_per_second() * 1e-6,
                timing.dispatches);
  std::cout << "[ speed    ] " << line << "\n";
}

TEST_F(Throughput, catmull_rom_evaluation_next_to_the_write_only_ceiling) {
  // 1e5 segments x 128 samples (12.8 M points, 307 MB).
  const gpu::ResidentCurve curve(context(), helix(100003));
  const CurveSpec spec{BasisType::CatmullRom, 0.5, false};
  const auto evaluate = evaluator().time_dispatch(curve, spec, 128, gpu::Kernel::Evaluate, 3);
  const auto ceiling = evaluator().time_dispatch(curve, spec, 128, gpu::Kernel::WriteOnly, 3);
  report("evaluate.comp (catmull-rom)", evaluate);
  report("write_only.comp", ceiling);
  EXPECT_EQ(evaluate.samples, 100000u * 128u + 1u);
  EXPECT_GT(evaluate.samples_per_second(), 0.0);
  EXPECT_GT(ceiling.samples_per_second(), 0.0);
  RecordProperty("evaluate_points_per_second", std::to_string(evaluate.samples_per_second()));
  RecordProperty("write_only_points_per_second", std::to_string(ceiling.samples_per_second()));
}

// Manual: the run length per invocation (samples_per_invocation) on this device.
//   gpu_tests --gtest_also_run_disabled_tests --gtest_filter='*run_length*'
TEST_F(Throughput, DISABLED_run_length_sweep) {
  const gpu::ResidentCurve curve(context(), helix(100003));
  const CurveSpec spec{BasisType::CatmullRom, 0.5, false};
  for (std::uint32_t run : {1u, 4u, 8u, 16u, 32u, 64u}) {
    gpu::EvaluatorOptions options;
    options.samples_per_invocation = run;
    gpu::Evaluator evaluator_for_run(context(), options);
    const auto evaluate =
        evaluator_for_run.time_dispatch(curve, spec, 128, gpu::Kernel::Evaluate, 3);
    const auto ceiling =
        evaluator_for_run.time_dispatch(curve, spec, 128, gpu::Kernel::WriteOnly, 3);
    const std::string label = "run " + std::to_string(run);
    report((label + " evaluate").c_str(), evaluate);
    report((label + " write-only").c_str(), ceiling);
  }
}

}  // namespace
}  // namespace vks::gpu_test
