// vkspline_track_load: how fast track files load and how much memory that takes
// (docs/BENCHMARKS.md, "Scale"). Not a Google Benchmark: one load per file, each in its own
// process when scripts/scale.sh runs it, so that the peak RSS is the load's alone.
//
//   vkspline_track_load FILE...
//
// Prints one line per file: bytes, curves, points, wall and CPU seconds (user + system), MB/s
// of each (file bytes, 1 MB = 1e6 bytes; on a shared machine the CPU figure is the steadier),
// the process's peak RSS (VmHWM) after the load and the RSS before it, and the peak less that
// RSS per point. Exit status 1 when a file does not load (its message on stderr).
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/process_memory.hpp"
#include "vkspline/core/track.hpp"

namespace {

using vks::proc_status_bytes;
using vks::reset_peak_rss;

// User + system CPU seconds of this process so far.
double cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) * 1e-6;
  };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: vkspline_track_load FILE...\n");
    return 2;
  }
  int status = 0;
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path path(argv[i]);
    std::error_code ec;
    const auto bytes = static_cast<double>(std::filesystem::file_size(path, ec));
    reset_peak_rss();
    const double rss_before = proc_status_bytes("VmRSS:").value_or(0.0);
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = cpu_seconds();
    try {
      const vks::Track track = vks::load_track(path);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double cpu = cpu_seconds() - cpu_start;
      const double peak = proc_status_bytes("VmHWM:").value_or(0.0);
      std::size_t points = 0;
      for (const vks::Curve& curve : track.curves) points += curve.points.size();
      std::printf(
          "%s: %.0f bytes, %zu curve(s), %zu points, %.2f s wall (%.1f MB/s), %.2f s CPU "
          "(%.1f MB/s), peak RSS %.1f MB (%.1f MB before), %.1f bytes/point above it\n",
          argv[i], bytes, track.curves.size(), points, seconds, bytes / seconds / 1e6, cpu,
          bytes / cpu / 1e6, peak / 1e6, rss_before / 1e6,
          (peak - rss_before) / static_cast<double>(points));
    } catch (const std::exception& error) {
      std::fprintf(stderr, "vkspline_track_load: %s\n", error.what());
      status = 1;
    }
  }
  return status;
}
