// Loading is bounded: the memory a load takes, above what the process held before it, is a
// small multiple of the 24 bytes a loaded point takes, in both formats, whatever the file's
// size (the text of a .json file is never in memory whole, nor a DOM node per number). The
// figures at 10 million points are in docs/BENCHMARKS.md ("Scale"); this checks the same
// property at a size that loads in a fraction of a second.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include "common/process_memory.hpp"
#include "track_test_support.hpp"
#include "vkspline/core/track.hpp"

namespace fs = std::filesystem;
using namespace vks::track_test;

namespace {

constexpr std::size_t kPoints = 250'000;
// Bytes a point, above the RSS before the load. The readers need 24 (the point) + 8 (its line,
// for the warnings) + what the text or a vector's growth holds at the peak: about 40 for
// .json and 65 for .sp (whose text is read whole). nlohmann's DOM took 217.
constexpr double kMaxBytesPerPoint = 100.0;

// Resets the peak RSS to the RSS now (Linux 4.0+); false where that is not possible.
bool reset_peak() {
  if (!vks::reset_peak_rss()) return false;
  const double peak = vks::proc_status_bytes("VmHWM:").value_or(-1.0);
  const double now = vks::proc_status_bytes("VmRSS:").value_or(-1.0);
  return peak >= 0 && now >= 0 && peak <= now + (1 << 20);
}

// A helix of n points, as scripts/make_large_track.py writes it, streamed to the file so
// that no text of its size is left in the process's heap.
fs::path write_track(const TempDir& dir, const std::string& name, bool json, std::size_t n) {
  const fs::path path = dir.path() / name;
  std::FILE* file = std::fopen(path.c_str(), "w");
  if (file == nullptr) return path;
  if (json) {
    std::fputs("{\"format\": \"vkspline-track\", \"version\": 1, \"curves\": [{\"points\": [\n",
               file);
  } else {
    std::fprintf(file, "%zu 0\n", n);
  }
  const double step = 2.0 * 3.14159265358979323846 / 50.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * step;
    const char* format = json ? (i + 1 < n ? "  [%.6f, %.6f, %.6f],\n" : "  [%.6f, %.6f, %.6f]\n")
                              : "%.6f %.6f %.6f\n";
    std::fprintf(file, format, 100.0 * std::cos(t), 100.0 * std::sin(t),
                 0.001 * static_cast<double>(i));
  }
  if (json) std::fputs("]}]}\n", file);
  std::fclose(file);
  return path;
}

}  // namespace

TEST(TrackScale, loading_takes_a_small_multiple_of_the_points_own_memory) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's shadow memory and quarantine are not the loader's";
#endif
  TempDir dir;
  for (const bool json : {false, true}) {
    const fs::path path = write_track(dir, json ? "large.json" : "large.sp", json, kPoints);
    SCOPED_TRACE(path.string());
    if (!reset_peak()) GTEST_SKIP() << "the peak RSS cannot be reset here (/proc/self/clear_refs)";
    const double before = vks::proc_status_bytes("VmRSS:").value_or(-1.0);
    std::size_t points = 0;
    {
      const vks::Track track = vks::load_track(path);
      ASSERT_EQ(track.curves.size(), 1u);
      points = track.curves[0].points.size();
    }
    const double per_point =
        (vks::proc_status_bytes("VmHWM:").value_or(-1.0) - before) / static_cast<double>(points);
    ASSERT_EQ(points, kPoints);
    EXPECT_LT(per_point, kMaxBytesPerPoint) << fs::file_size(path) << " bytes";
    std::printf("%s: %.1f bytes a point at the peak, above the RSS before\n",
                json ? ".json" : ".sp", per_point);
  }
}
