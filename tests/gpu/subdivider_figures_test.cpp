// Not checks: the figures of docs/SUBDIVISION.md (vertices per mode for the same deviation on
// goodRide; GPU and CPU vertices per second on 1e5 segments). Disabled, so not part of the
// suite; run them by hand:
//   gpu_tests --gtest_also_run_disabled_tests --gtest_filter='SubdividerTest.DISABLED_*'
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "gpu/detail/timing.hpp"
#include "screen_geometry.hpp"
#include "subdivider_fixture.hpp"
#include "vkspline/core/reference.hpp"
#include "vkspline/core/track.hpp"

namespace vks::gpu_test {
namespace {

namespace fs = std::filesystem;
using vks::testing::distance_to_chord;
using vks::testing::perspective_camera;

double max_deviation(const Subdivision& s, const ReferenceEvaluator& ref, bool closed) {
  double worst = 0.0;
  const auto& v = s.vertices;
  for (std::size_t i = 0; i + (closed ? 0 : 1) < v.size(); ++i) {
    const bool same = i + 1 < v.size() && v[i + 1].segment == v[i].segment;
    const double u1 = same ? v[i + 1].u : 1.0;
    const Vec3 b = ref.at(v[i].segment, u1).position;
    for (int j = 1; j < 32; ++j) {
      const Vec3 q = ref.at(v[i].segment, v[i].u + (u1 - v[i].u) * j / 32.0).position;
      worst = std::max(worst, distance_to_chord(q, v[i].position, b));
    }
  }
  return worst;
}

// The largest parameter (length or tolerance) on a fine geometric grid whose subdivision
// stays within `target` of the curve, and that subdivision.
struct Tuned {
  double parameter = 0.0;
  Subdivision result;
  double deviation = 0.0;
};
Tuned tune(const ReferenceEvaluator& ref, SubdivisionMode mode, double start, double target) {
  Tuned out;
  for (double p = start; p > start * 1e-4; p /= 1.02) {
    SubdivisionOptions options;
    options.mode = mode;
    options.length = p;
    options.tolerance = p;
    Subdivision s = subdivide(ref, false, options);
    const double d = max_deviation(s, ref, false);
    if (d <= target) {
      out.parameter = p;
      out.result = std::move(s);
      out.deviation = d;
      return out;
    }
  }
  return out;
}

Track good_ride() {
  return load_track(fs::path(VKS_USC_TRACKS) / "splines" / "goodRide.sp");
}

TEST_F(SubdividerTest, DISABLED_vertex_counts_of_the_modes_for_the_same_deviation_on_good_ride) {
  if (!fs::exists(fs::path(VKS_USC_TRACKS) / "splines" / "goodRide.sp")) GTEST_SKIP();
  const Track track = good_ride();
  const Spline spline(track.curves[0].points, {BasisType::CatmullRom, 0.5, false});
  const ReferenceEvaluator ref(spline);
  for (double target : {0.05, 0.01, 0.001}) {
    SubdivisionOptions wang;
    wang.mode = SubdivisionMode::Flatness;
    wang.tolerance = target;
    const Subdivision nominal = subdivide(ref, false, wang);
    const Tuned flat = tune(ref, SubdivisionMode::Flatness, 10.0 * target, target);
    const Tuned length = tune(ref, SubdivisionMode::MaxLength, 5.0, target);
    const Tuned recursive = tune(ref, SubdivisionMode::Recursive, 5.0, target);
    std::printf("[ quality  ] deviation <= %g on goodRide (%zu segments):\n", target,
                ref.segment_count());
    std::printf("[ quality  ]   flatness T = %-9g %7zu vertices (measured %.3g)\n", target,
                nominal.vertices.size(), max_deviation(nominal, ref, false));
    std::printf("[ quality  ]   flatness T = %-9.4g %7zu vertices (measured %.3g), tuned\n",
                flat.parameter, flat.result.vertices.size(), flat.deviation);
    std::printf("[ quality  ]   max-length L = %-7.4g %7zu vertices (measured %.3g), tuned\n",
                length.parameter, length.result.vertices.size(), length.deviation);
    std::printf("[ quality  ]   recursive L = %-8.4g %7zu vertices (measured %.3g), tuned\n",
                recursive.parameter, recursive.result.vertices.size(), recursive.deviation);
  }
}

// goodRide's points repeated along x with a small perturbation: ~1e5 Catmull-Rom segments.
std::vector<Vec3> long_good_ride(std::size_t segments) {
  const std::vector<Vec3> base = good_ride().curves[0].points;
  double span = 0.0;
  for (const Vec3& p : base) span = std::max(span, p.x - base[0].x);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05);
  std::vector<Vec3> points;
  for (std::size_t i = 0; i < segments + 3; ++i) {
    const std::size_t copy = i / base.size();
    const Vec3 offset(static_cast<double>(copy) * (span + 2.0), 0.0, 0.0);
    points.push_back(base[i % base.size()] + offset + Vec3(jitter(rng), jitter(rng), jitter(rng)));
  }
  return points;
}

TEST_F(SubdividerTest, DISABLED_vertices_per_second_on_1e5_segments_of_good_ride) {
  if (!fs::exists(fs::path(VKS_USC_TRACKS) / "splines" / "goodRide.sp")) GTEST_SKIP();
  const std::vector<Vec3> points = long_good_ride(100000);
  const CurveSpec spec{BasisType::CatmullRom, 0.5, false};
  const Spline spline(points, spec);
  const ReferenceEvaluator ref(spline);
  const gpu::ResidentCurve curve(context(), points);
  struct Mode {
    const char* name;
    SubdivisionOptions options;
  };
  // `parameter` is the length of Recursive and MaxLength, the tolerance of the others.
  auto make_mode = [](const char* name, SubdivisionMode m, double parameter) {
    Mode out{name, {}};
    out.options.mode = m;
    const bool by_length = m == SubdivisionMode::Recursive || m == SubdivisionMode::MaxLength;
    (by_length ? out.options.length : out.options.tolerance) = parameter;
    return out;
  };
  // The parameters that keep goodRide within 0.01 of its chords (the test above).
  std::vector<Mode> modes = {make_mode("recursive", SubdivisionMode::Recursive, 0.19),
                             make_mode("max-length", SubdivisionMode::MaxLength, 0.18),
                             make_mode("flatness", SubdivisionMode::Flatness, 0.01),
                             make_mode("screen", SubdivisionMode::ScreenFlatness, 0.5)};
  modes[3].options.screen = perspective_camera(40.0, 1920, 1080);
  modes[3].options.screen.min_w = 0.1;
  {
    // The evaluator on the same curve and machine, for scale: uniform samples, no decisions.
    const gpu::detail::DispatchTiming evaluate = gpu::detail::time_sampling(
        evaluator(), {curve, spec}, 16, gpu::detail::Kernel::Evaluate, 3);
    std::printf("[ speed    ] evaluate   %9llu samples:  GPU %7.2f ms (%6.1f M samples/s)\n",
                static_cast<unsigned long long>(evaluate.samples), evaluate.gpu_ns * 1e-6,
                evaluate.samples_per_second() * 1e-6);
  }
  for (const Mode& mode : modes) {
    if (std::getenv("ONLY") && std::string(std::getenv("ONLY")) != mode.name) continue;
    const gpu::detail::SubdivisionTiming gpu_time =
        gpu::detail::time_subdivision(subdivider(), {curve, spec}, mode.options, 3);
    const auto start = std::chrono::steady_clock::now();
    const Subdivision cpu = subdivide(ref, false, mode.options);
    const double cpu_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf(
        "[ speed    ] %-10s %9llu vertices: GPU %7.2f ms (%6.1f M vertices/s, %u submissions, "
        "%.2f ms wall), CPU %8.1f ms (%6.2f M vertices/s)\n",
        mode.name, static_cast<unsigned long long>(gpu_time.vertices), gpu_time.gpu_ns * 1e-6,
        gpu_time.vertices_per_second() * 1e-6, gpu_time.submissions, gpu_time.wall_ns * 1e-6,
        cpu_s * 1e3, static_cast<double>(cpu.vertices.size()) / cpu_s * 1e-6);
    EXPECT_GT(gpu_time.vertices, 0u);
  }
}

}  // namespace
}  // namespace vks::gpu_test
