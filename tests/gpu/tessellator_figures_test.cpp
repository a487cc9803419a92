// Not a check: the figures of docs/TESSELLATION.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <glm/geometric.hpp>
#include <vector>

#include "gpu/detail/timing.hpp"
#include "tessellator_fixture.hpp"
#include "vkspline/core/track.hpp"

namespace vks::gpu_test {
namespace {

namespace fs = std::filesystem;

// Not a check: the figures of docs/TESSELLATION.md (vertices and time per frame of this path
// against the compute evaluator with as many vertices, on the same curve).
// Asserts nothing, so it is not part of the suite; run it by hand:
//   gpu_tests --gtest_also_run_disabled_tests --gtest_filter='*DISABLED_reports_time_per_frame*'
TEST_F(TessellatorTest, DISABLED_reports_time_per_frame_against_the_compute_evaluator) {
  const fs::path showcase = fs::path(VKS_SOURCE_DIR) / "tracks" / "showcase.json";
  const fs::path good_ride = fs::path(VKS_USC_TRACKS) / "splines" / "goodRide.sp";
  struct Run {
    fs::path file;
    double length;
  };
  std::vector<Run> runs = {{showcase, 0.25}, {showcase, 0.05}};
  if (fs::exists(good_ride)) runs.push_back({good_ride, 0.01});
  for (const Run& run : runs) {
    if (!fs::exists(run.file)) continue;
    const Track track = load_track(run.file);
    const Curve& data = track.curves.front();
    const CurveSpec spec = data.spec_from_file() ? data.uniform_spec() : CurveSpec{};
    const gpu::ResidentCurve curve(context(), data.points);
    const SubdivisionOptions options = max_length(run.length);
    const gpu::CurveCapture capture = tessellator().capture_curve({curve, spec}, options);
    // Seen from above, the track filling a 256 x 256 target: the frame rasterizes too.
    Vec3 lo(data.points.front()), hi(lo);
    for (const Vec3& p : data.points) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
    const Vec3 centre = 0.5 * (lo + hi);
    const double half = 0.55 * std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, 1e-3});
    gpu::RenderOptions view;
    view.width = view.height = 256;
    view.repetitions = 3;
    view.read_pixels = false;
    view.view_projection =
        glm::dmat4(1.0 / half, 0, 0, 0, 0, -1.0 / half, 0, 0, 0, 0, -0.25 / half, 0,
                   -centre.x / half, centre.y / half, 0.5 + 0.25 * centre.z / half, 1);
    const gpu::RenderedFrame frame = tessellator().render({curve, spec}, options, view);
    gpu::TubeOptions tube;
    tube.radius = 0.3;
    tube.sides = 8;
    const gpu::RenderedFrame tube_frame = tessellator().render({curve, spec}, options, view, &tube);

    const std::size_t segments = capture.counts.size();
    const std::uint64_t lines = capture.vertices.size() - segments;  // n_k + 1 vertices each
    // The compute evaluator at the same number of vertices: N uniform samples per segment.
    const auto per_segment = static_cast<std::uint32_t>((lines + segments - 1) / segments);
    const gpu::detail::DispatchTiming compute = gpu::detail::time_sampling(
        evaluator(), {curve, spec}, std::max(per_segment, 1u), gpu::detail::Kernel::Evaluate, 3);
    const std::uint64_t tube_vertices = (lines + segments) * (tube.sides + 1);
    std::printf(
        "[ tess     ] %s L %.3g: %zu segments, %llu lines (%u draws); tess curve %.3f ms "
        "(count %.3f + draw %.3f), tube (%llu vertices) %.3f ms; compute evaluate %llu "
        "samples %.3f ms\n",
        run.file.filename().string().c_str(), run.length, segments,
        static_cast<unsigned long long>(lines), frame.draws, frame.timing.frame_ns() * 1e-6,
        frame.timing.count_ns * 1e-6, frame.timing.draw_ns * 1e-6,
        static_cast<unsigned long long>(tube_vertices), tube_frame.timing.frame_ns() * 1e-6,
        static_cast<unsigned long long>(compute.samples),
        (compute.has_timestamps ? compute.gpu_ns : compute.wall_ns) * 1e-6);
  }
}

}  // namespace
}  // namespace vks::gpu_test
