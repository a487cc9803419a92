#include "bench_support.hpp"

#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <thread>

#include "common/process_memory.hpp"

namespace vks::bench {

namespace {
bool g_quick = false;
}  // namespace

bool quick_mode() {
  return g_quick;
}
void set_quick_mode(bool quick) {
  g_quick = quick;
}

Plan make_plan(bool quick) {
  Plan plan;
  plan.quick = quick;
  const std::vector<std::uint64_t> segment_sweep =
      quick ? std::vector<std::uint64_t>{100, 1000, 10000, 100000, 1000000}
            : std::vector<std::uint64_t>{100, 1000, 10000, 100000, 1000000, 10000000};
  const std::vector<std::uint32_t> sample_sweep =
      quick ? std::vector<std::uint32_t>{8, 32, 128, 512, 1024}
            : std::vector<std::uint32_t>{8, 16, 32, 64, 128, 256, 512, 1024};
  const std::vector<std::uint64_t> sample_sweep_at =
      quick ? std::vector<std::uint64_t>{10000} : std::vector<std::uint64_t>{10000, 100000};

  auto add = [&](Size size) {
    if (std::find(plan.sizes.begin(), plan.sizes.end(), size) == plan.sizes.end()) {
      plan.sizes.push_back(size);
    }
  };
  for (std::uint64_t s : segment_sweep) add({s, 16});
  for (std::uint64_t s : sample_sweep_at) {
    for (std::uint32_t n : sample_sweep) add({s, n});
  }
  add(kAnchor);
  std::stable_sort(plan.sizes.begin(), plan.sizes.end(),
                   [](const Size& a, const Size& b) { return a.rows() < b.rows(); });

  plan.swept_bases = quick ? std::vector<BasisType>{BasisType::CatmullRom}
                           : std::vector<BasisType>(kAllBases.begin(), kAllBases.end());
  plan.iteration_points = quick ? 20'000'000 : 40'000'000;
  plan.min_time_s = quick ? 0.05 : 0.3;
  plan.ratio_iterations = quick ? 5 : 15;

  // 1e5 segments of the track at 16 vertices a segment (1.6 M, the uniform sweep's 1e5 x 16),
  // and at 1 a segment (L or T so large that every segment is one line): the second is
  // almost all per-segment work (count, scan), so the pair separates it from the per-vertex
  // work (emit). The full plan adds 4 and 64 a segment, the same 1.6 M vertices on 1e4
  // segments, and 1e4 x 16 (where fixed costs show).
  plan.adaptive_sizes = quick ? std::vector<Size>{{100000, 1}, {100000, 16}}
                              : std::vector<Size>{{10000, 16}, {10000, 160}, {100000, 1},
                                                  {100000, 4}, {100000, 16}, {100000, 64}};
  plan.adaptive_iterations = quick ? 3 : 7;
  plan.recursive_iterations = quick ? 2 : 5;
  plan.cpu_subdivide_iterations = quick ? 1 : 3;
  plan.adaptive_items =
      quick ? std::vector<std::uint32_t>{} : std::vector<std::uint32_t>{4, 8, 16, 64, 128};
  plan.tessellation_modes =
      quick ? std::vector<SubdivisionMode>{SubdivisionMode::MaxLength}
            : std::vector<SubdivisionMode>{SubdivisionMode::MaxLength, SubdivisionMode::Flatness,
                                           SubdivisionMode::ScreenFlatness};
  return plan;
}

std::string run_name(const std::string& path, BasisType basis, const Size& size,
                     const std::string& suffix) {
  return run_name(path, std::string(basis_name(basis)), size, suffix);
}

std::string run_name(const std::string& path, const std::string& basis, const Size& size,
                     const std::string& suffix) {
  std::string name =
      path + "/" + basis + "/" + std::to_string(size.segments) + "x" + std::to_string(size.samples);
  if (!suffix.empty()) name += "/" + suffix;
  return name;
}

std::vector<Vec3> helix_points(BasisType basis, std::uint64_t segments) {
  std::uint64_t n = 0;
  switch (basis) {
    case BasisType::Hermite:
      n = 2 * (segments + 1);
      break;
    case BasisType::Bezier:
      n = 3 * segments + 1;
      break;
    case BasisType::CatmullRom:
    case BasisType::BSpline:
      n = segments + 3;
      break;
    case BasisType::Natural:
      n = segments + 1;
      break;
  }
  std::vector<Vec3> points;
  points.reserve(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    const double t = 0.1 * static_cast<double>(i);
    points.emplace_back(std::cos(t), std::sin(t), 0.01 * t);
  }
  return points;
}

namespace {
std::unique_ptr<CpuCurve> g_curve;
}

CpuCurve& cpu_curve(BasisType basis, std::uint64_t segments) {
  if (!g_curve || g_curve->basis != basis || g_curve->segments != segments) {
    g_curve.reset();  // free the old curve before building the next
    g_curve = std::make_unique<CpuCurve>();
    g_curve->basis = basis;
    g_curve->segments = segments;
    g_curve->points = helix_points(basis, segments);
  }
  return *g_curve;
}

const Spline& spline_of(CpuCurve& curve) {
  if (!curve.spline) curve.spline.emplace(curve.points, CurveSpec{curve.basis, 0.5, false});
  return *curve.spline;
}

const ReferenceEvaluator& reference_of(CpuCurve& curve) {
  if (!curve.reference) curve.reference = std::make_unique<ReferenceEvaluator>(spline_of(curve));
  return *curve.reference;
}

const FastEvaluator& fast_of(CpuCurve& curve) {
  if (!curve.fast) curve.fast = std::make_unique<FastEvaluator>(spline_of(curve));
  return *curve.fast;
}

void release_cpu_curve() {
  g_curve.reset();
}

std::span<FastSample> output_chunk() {
  static std::vector<FastSample> chunk = [] {
    std::vector<FastSample> rows(kChunkRows);
    std::memset(rows.data(), 1, rows.size() * sizeof(FastSample));  // fault every page in
    return rows;
  }();
  return chunk;
}

std::span<glm::vec3> glm_output_chunk() {
  static std::vector<glm::vec3> chunk(kChunkRows, glm::vec3(1.0f));
  return chunk;
}

void report_throughput(benchmark::State& state, std::uint64_t rows, std::uint64_t bytes_per_row,
                       const Size& size) {
  const auto iterations = static_cast<double>(state.iterations());
  state.counters["points_per_second"] =
      benchmark::Counter(static_cast<double>(rows) * iterations, benchmark::Counter::kIsRate);
  state.counters["points"] = static_cast<double>(rows);
  state.counters["segments"] = static_cast<double>(size.segments);
  state.counters["samples_per_segment"] = size.samples;
  state.counters["bytes_per_point"] = static_cast<double>(bytes_per_row);
  state.SetBytesProcessed(static_cast<std::int64_t>(rows * bytes_per_row) * state.iterations());
}

namespace {

double g_rss_at_start = 0.0;
bool g_peak_was_reset = false;

}  // namespace

void begin_memory_window() {
  g_peak_was_reset = reset_peak_rss();
  g_rss_at_start = proc_status_bytes("VmRSS:").value_or(0.0);
}

void report_memory(benchmark::State& state, double host_bytes, double device_bytes) {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const double process_peak = static_cast<double>(usage.ru_maxrss) * 1024.0;
  state.counters["host_bytes"] = host_bytes;
  state.counters["device_bytes"] = device_bytes;
  // Without a reset (no /proc), the process's peak is the only figure there is.
  state.counters["peak_rss_bytes"] =
      g_peak_was_reset ? proc_status_bytes("VmHWM:").value_or(0.0) : process_peak;
  state.counters["rss_at_start_bytes"] = g_rss_at_start;
  state.counters["process_peak_rss_bytes"] = process_peak;
}

unsigned threads_for(std::uint64_t rows, unsigned requested) {
  const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
  const unsigned wanted = requested != 0 ? requested : hardware;
  return static_cast<unsigned>(
      std::clamp<std::uint64_t>(rows / FastEvaluator::kMinRowsPerThread, 1, wanted));
}

void parallel_rows(std::uint64_t count, unsigned threads,
                   const std::function<void(std::uint64_t, std::uint64_t)>& work) {
  threads = std::max(threads, 1u);
  const std::uint64_t per_thread = (count + threads - 1) / threads;
  std::vector<std::thread> workers;
  for (unsigned t = 1; t < threads; ++t) {
    const std::uint64_t begin = std::min<std::uint64_t>(count, t * per_thread);
    const std::uint64_t part = std::min<std::uint64_t>(count - begin, per_thread);
    workers.emplace_back([&work, begin, part] { work(begin, part); });
  }
  work(0, std::min(count, per_thread));
  for (std::thread& worker : workers) worker.join();
}

std::string cpu_model() {
  // "model name" alone can be vague in a VM ("AMD EPYC"): add family, model and the vector
  // extensions that matter to the CPU paths.
  std::ifstream info("/proc/cpuinfo");
  std::string line, name = "unknown", family, model, flags;
  auto value = [&line] {
    const auto colon = line.find(':');
    if (colon == std::string::npos || colon + 2 > line.size()) return std::string();
    return line.substr(colon + 2);
  };
  while (std::getline(info, line)) {
    if (line.rfind("model name", 0) == 0 && name == "unknown") name = value();
    if (line.rfind("cpu family", 0) == 0 && family.empty()) family = value();
    if (line.rfind("model\t", 0) == 0 && model.empty()) model = value();
    if (line.rfind("flags", 0) == 0 && flags.empty()) flags = " " + value() + " ";
  }
  std::string isa;
  for (const char* ext : {"sse4_2", "avx2", "fma", "avx512f"}) {
    if (flags.find(std::string(" ") + ext + " ") != std::string::npos)
      isa += std::string(" ") + ext;
  }
  return name + " (family " + family + ", model " + model + ";" + isa + ")";
}

namespace {
// The first line a shell command prints, or empty.
std::string first_line_of(const std::string& command) {
  std::FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return {};
  char buffer[256] = {};
  std::string out;
  if (std::fgets(buffer, sizeof(buffer), pipe) != nullptr) out = buffer;
  pclose(pipe);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}
}  // namespace

std::string git_commit() {
  // A machine without the .git folder (the device machine gets a copy of the tree) passes
  // the commit in VKS_GIT_COMMIT.
  if (const char* env = std::getenv("VKS_GIT_COMMIT"); env != nullptr && *env != '\0') {
    return env;
  }
  // Read-only git commands only: rev-parse, and diff-index (which never writes the index).
  const std::string dir = VKS_SOURCE_DIR;
  std::string commit = first_line_of("git -C '" + dir + "' rev-parse HEAD 2>/dev/null");
  if (commit.empty()) return VKS_CONFIGURE_COMMIT;
  const std::string dirty =
      first_line_of("git -C '" + dir + "' diff-index --quiet HEAD -- 2>/dev/null || echo d");
  return dirty.empty() ? commit : commit + "+uncommitted changes";
}

}  // namespace vks::bench
