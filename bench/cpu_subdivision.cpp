// The CPU reference of the adaptive paths: vks::subdivide (double, one thread, every vertex
// stored) on the long track with each mode's calibrated L or T, the inputs of
// gpu_adaptive_<mode> (gpu_adaptive.cpp):
//   cpu_subdivide_<mode>/catmull-rom/SxN/good_ride
#include <chrono>
#include <stdexcept>
#include <string>

#include "bench_support.hpp"
#include "long_track.hpp"

namespace vks::bench {
namespace {

void bm_cpu_subdivide(benchmark::State& state, SubdivisionMode mode, Size size) {
  begin_memory_window();
  std::uint64_t vertices = 0;
  double host_bytes = 0.0;
  try {
    const LongTrack& track = long_track(size.segments);
    const CalibratedOptions& calibrated = calibrated_options(track, mode, size.rows());
    for (auto _ : state) {
      const Subdivision result = subdivide(track.reference, false, calibrated.options);
      vertices = result.vertices.size();
      host_bytes = static_cast<double>(result.vertices.capacity() * sizeof(SubdivisionVertex) +
                                       result.counts.capacity() * sizeof(std::uint32_t));
      benchmark::DoNotOptimize(result.vertices.data());
    }
    const auto iterations = static_cast<double>(state.iterations());
    state.counters["points_per_second"] =
        benchmark::Counter(static_cast<double>(vertices) * iterations, benchmark::Counter::kIsRate);
    state.counters["points"] = static_cast<double>(vertices);
    state.counters["segments"] = static_cast<double>(track.segments);
    state.counters["samples_per_segment"] = size.samples;
    state.counters["target_vertices"] = static_cast<double>(size.rows());
    state.counters["predicted_vertices"] = static_cast<double>(calibrated.predicted_vertices);
    state.counters["parameter"] = calibrated.parameter();
    state.counters["bytes_per_point"] = sizeof(SubdivisionVertex);
    state.counters["threads"] = 1;
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  // The result's vertices and counts: what the caller of subdivide() holds afterwards.
  report_memory(state, host_bytes, 0.0);
}

}  // namespace

void register_cpu_subdivision(const Plan& plan) {
  for (const Size& size : plan.adaptive_sizes) {
    for (SubdivisionMode mode : kBenchedModes) {
      const std::string path = std::string("cpu_subdivide_") + mode_name(mode);
      benchmark::RegisterBenchmark(run_name(path, BasisType::CatmullRom, size, kTrackTag).c_str(),
                                   bm_cpu_subdivide, mode, size)
          ->UseRealTime()
          ->Iterations(plan.cpu_subdivide_iterations)
          ->Unit(benchmark::kMillisecond);
    }
  }
}

}  // namespace vks::bench
