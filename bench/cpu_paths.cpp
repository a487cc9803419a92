// The CPU paths: the double reference, the fast float evaluator, GLM's catmullRom as an
// outside peer, and the machine's own write ceiling (memset and streaming stores).
#define GLM_ENABLE_EXPERIMENTAL
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <glm/gtx/spline.hpp>
#include <glm/vec3.hpp>

#include "bench_support.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace vks::bench {
namespace {

constexpr std::uint64_t kBytesPerRow = sizeof(FastSample);
// The reference is single-threaded double de Casteljau; beyond this many rows it only adds
// minutes, not information.
constexpr std::uint64_t kReferenceMaxRows = 20'000'000;

void reference_rows(const ReferenceEvaluator& reference, std::uint32_t n, std::uint64_t first,
                    std::span<FastSample> out) {
  const std::uint64_t body = reference.segment_count() * n;
  for (std::uint64_t i = 0; i < out.size(); ++i) {
    const std::uint64_t row = first + i;
    const std::uint64_t k = std::min<std::uint64_t>(row / n, reference.segment_count() - 1);
    // The CPU's u: j / N in double, 1 for the final row.
    const double u = row >= body ? 1.0 : static_cast<double>(row % n) / n;
    const CurvePoint p = reference.at(k, u);
    FastSample& s = out[i];
    for (int c = 0; c < 3; ++c) {
      s.position[c] = static_cast<float>(p.position[c]);
      s.derivative[c] = static_cast<float>(p.d1[c]);
    }
  }
}

void bm_reference(benchmark::State& state, BasisType basis, Size size) {
  begin_memory_window();
  CpuCurve& curve = cpu_curve(basis, size.segments);
  const ReferenceEvaluator& reference = reference_of(curve);
  const std::span<FastSample> chunk = output_chunk();
  for (auto _ : state) {
    for_each_chunk(size.rows(), [&](std::uint64_t first, std::uint64_t rows) {
      reference_rows(reference, size.samples, first, chunk.first(rows));
    });
    benchmark::ClobberMemory();
  }
  report_throughput(state, size.rows(), kBytesPerRow, size);
  report_memory(state,
                static_cast<double>(reference.segment_count() * sizeof(Segment) +
                                    std::min(size.rows(), kChunkRows) * kBytesPerRow),
                0.0);
  state.counters["threads"] = 1;
}

// The largest difference of `rows` of the fast evaluator from double de Casteljau, relative
// to the size of the segment (its largest Bezier coordinate; derivatives relative to 6x
// that, their bound). A sanity check that the fast path computes the right thing: its
// accuracy is a few float ulps of the segment's size.
double fast_error(const Spline& spline, std::uint32_t n, std::uint64_t first,
                  std::span<const FastSample> rows) {
  double worst = 0.0;
  const std::uint64_t body = spline.segment_count() * n;
  const std::uint64_t step = std::max<std::uint64_t>(1, rows.size() / 61);
  for (std::uint64_t i = 0; i < rows.size(); i += step) {
    const std::uint64_t row = first + i;
    const std::uint64_t k = std::min<std::uint64_t>(row / n, spline.segment_count() - 1);
    const double u = row >= body ? 1.0 : static_cast<double>(row % n) / n;
    const Segment bezier = spline.bezier(k);
    double scale = 1e-300;
    for (const Vec3& b : bezier)
      scale = std::max({scale, std::abs(b.x), std::abs(b.y), std::abs(b.z)});
    const CurvePoint p = de_casteljau(bezier, u);
    for (int c = 0; c < 3; ++c) {
      worst = std::max(worst, std::abs(rows[i].position[c] - p.position[c]) / scale);
      worst = std::max(worst, std::abs(rows[i].derivative[c] - p.d1[c]) / (6.0 * scale));
    }
  }
  return worst;
}

void bm_fast(benchmark::State& state, BasisType basis, Size size, FastEvalOptions options) {
  begin_memory_window();
  CpuCurve& curve = cpu_curve(basis, size.segments);
  const unsigned threads = options.threads;
  // Built per run when the options differ from the cached default evaluator's.
  std::unique_ptr<FastEvaluator> own;
  if (threads != 0 ||
      options.streaming_threshold_bytes != FastEvalOptions{}.streaming_threshold_bytes) {
    own = std::make_unique<FastEvaluator>(spline_of(curve), options);
  }
  const FastEvaluator& fast = own ? *own : fast_of(curve);
  const std::span<FastSample> chunk = output_chunk();
  for (auto _ : state) {
    for_each_chunk(size.rows(), [&](std::uint64_t first, std::uint64_t rows) {
      fast.sample_rows(size.samples, first, chunk.first(rows));
    });
    benchmark::ClobberMemory();
  }
  // The last chunk is still in the buffer: check it against the reference.
  const std::uint64_t last_first = (size.rows() - 1) / kChunkRows * kChunkRows;
  const double error =
      fast_error(spline_of(curve), size.samples, last_first, chunk.first(size.rows() - last_first));
  state.counters["max_error_rel"] = error;
  if (error > 1e-5) state.SkipWithError("the fast evaluator disagrees with the reference");
  report_throughput(state, size.rows(), kBytesPerRow, size);
  report_memory(state,
                static_cast<double>(fast.coefficient_bytes() +
                                    std::min(size.rows(), kChunkRows) * kBytesPerRow),
                0.0);
  state.counters["threads"] = threads_for(std::min(size.rows(), kChunkRows), threads);
  state.counters["streaming"] =
      std::min(size.rows(), kChunkRows) * kBytesPerRow > options.streaming_threshold_bytes ? 1 : 0;
}

// GLM's catmullRom (tension 0.5) in a loop, position only (its API has no derivative), into
// 12-byte rows: as a user of GLM would write it, split over the same threads.
void bm_glm(benchmark::State& state, Size size, unsigned threads) {
  begin_memory_window();
  CpuCurve& curve = cpu_curve(BasisType::CatmullRom, size.segments);
  if (curve.glm_points.empty()) {
    curve.glm_points.reserve(curve.points.size());
    for (const Vec3& p : curve.points) curve.glm_points.emplace_back(p);
  }
  const glm::vec3* points = curve.glm_points.data();
  glm::vec3* out = glm_output_chunk().data();
  const std::uint32_t n = size.samples;
  const float inv = static_cast<float>(1.0 / n);
  const std::uint64_t body = size.segments * n;
  for (auto _ : state) {
    for_each_chunk(size.rows(), [&](std::uint64_t first, std::uint64_t rows) {
      parallel_rows(
          rows, threads_for(rows, threads), [&](std::uint64_t begin, std::uint64_t count) {
            for (std::uint64_t i = begin; i < begin + count; ++i) {
              const std::uint64_t row = first + i;
              const std::uint64_t k = std::min<std::uint64_t>(row / n, size.segments - 1);
              const float u = row >= body ? 1.0f : static_cast<float>(row - k * n) * inv;
              out[i] = glm::catmullRom(points[k], points[k + 1], points[k + 2], points[k + 3], u);
            }
          });
    });
    benchmark::ClobberMemory();
  }
  report_throughput(state, size.rows(), sizeof(glm::vec3), size);
  report_memory(state,
                static_cast<double>(curve.glm_points.size() * sizeof(glm::vec3) +
                                    std::min(size.rows(), kChunkRows) * sizeof(glm::vec3)),
                0.0);
  state.counters["threads"] = threads_for(std::min(size.rows(), kChunkRows), threads);
}

// The CPU ceiling: glibc memset of the bytes the evaluation writes, chunk by chunk, split
// over the threads the fast evaluator would use.
void memset_rows(std::span<FastSample> chunk, unsigned threads) {
  parallel_rows(chunk.size(), threads, [&](std::uint64_t begin, std::uint64_t count) {
    std::memset(chunk.data() + begin, 0, count * kBytesPerRow);
  });
}

void bm_memset(benchmark::State& state, Size size, unsigned threads) {
  begin_memory_window();
  const std::span<FastSample> chunk = output_chunk();
  for (auto _ : state) {
    for_each_chunk(size.rows(), [&](std::uint64_t, std::uint64_t rows) {
      memset_rows(chunk.first(rows), threads_for(rows, threads));
    });
    benchmark::ClobberMemory();
  }
  report_throughput(state, size.rows(), kBytesPerRow, size);
  report_memory(state, static_cast<double>(std::min(size.rows(), kChunkRows) * kBytesPerRow), 0.0);
  state.counters["threads"] = threads_for(std::min(size.rows(), kChunkRows), threads);
}

// A streaming write: 16-byte non-temporal stores of a constant (no read for ownership),
// above the fast evaluator's streaming threshold; ordinary stores below it, as it does.
void bm_stream(benchmark::State& state, Size size) {
  begin_memory_window();
  const std::span<FastSample> chunk = output_chunk();
  const bool streaming = std::min(size.rows(), kChunkRows) * kBytesPerRow >
                         FastEvalOptions{}.streaming_threshold_bytes;
  for (auto _ : state) {
    for_each_chunk(size.rows(), [&](std::uint64_t, std::uint64_t rows) {
      auto* floats = reinterpret_cast<float*>(chunk.data());
      parallel_rows(rows * 6, threads_for(rows), [&](std::uint64_t begin, std::uint64_t count) {
        begin &= ~std::uint64_t{3};  // 16-byte aligned parts (the buffer is)
        const std::uint64_t end = std::min(rows * 6, (begin + count + 3) & ~std::uint64_t{3});
#if defined(__SSE2__)
        if (streaming) {
          const __m128 value = _mm_set1_ps(1.0f);
          std::uint64_t i = begin;
          for (; i + 4 <= end; i += 4) _mm_stream_ps(floats + i, value);
          for (; i < end; ++i) floats[i] = 1.0f;
          _mm_sfence();
          return;
        }
#endif
        std::fill(floats + begin, floats + end, 1.0f);
      });
    });
    benchmark::ClobberMemory();
  }
  report_throughput(state, size.rows(), kBytesPerRow, size);
  report_memory(state, static_cast<double>(std::min(size.rows(), kChunkRows) * kBytesPerRow), 0.0);
  state.counters["threads"] = threads_for(std::min(size.rows(), kChunkRows));
  state.counters["streaming"] = streaming ? 1 : 0;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// The target's ratio measured as a pair: each iteration runs the fast evaluator and then
// memset over the same bytes; the medians of both go into counters.
void bm_ratio_cpu(benchmark::State& state, Size size, unsigned threads) {
  CpuCurve& curve = cpu_curve(BasisType::CatmullRom, size.segments);
  FastEvalOptions options;
  options.threads = threads;
  const FastEvaluator fast(spline_of(curve), options);
  const std::span<FastSample> chunk = output_chunk();
  std::vector<double> fast_s, memset_s, pair_ratio;
  for (auto _ : state) {
    auto start = std::chrono::steady_clock::now();
    for_each_chunk(size.rows(), [&](std::uint64_t first, std::uint64_t rows) {
      fast.sample_rows(size.samples, first, chunk.first(rows));
    });
    benchmark::ClobberMemory();
    fast_s.push_back(seconds_since(start));
    start = std::chrono::steady_clock::now();
    for_each_chunk(size.rows(), [&](std::uint64_t, std::uint64_t rows) {
      memset_rows(chunk.first(rows), threads_for(rows, threads));
    });
    benchmark::ClobberMemory();
    memset_s.push_back(seconds_since(start));
    pair_ratio.push_back(memset_s.back() / fast_s.back());
  }
  const double rows = static_cast<double>(size.rows());
  const double fast_rate = rows / median(fast_s);
  const double memset_rate = rows / median(memset_s);
  state.counters["fast_points_per_second"] = fast_rate;
  state.counters["memset_points_per_second"] = memset_rate;
  state.counters["memset_bytes_per_second"] = memset_rate * kBytesPerRow;
  // The median of the back-to-back pairs' ratios: the least disturbed by other load.
  state.counters["ratio"] = median(pair_ratio);
  state.counters["ratio_of_medians"] = fast_rate / memset_rate;
  state.counters["segments"] = static_cast<double>(size.segments);
  state.counters["samples_per_segment"] = size.samples;
  state.counters["points"] = rows;
  state.counters["threads"] = threads_for(std::min(size.rows(), kChunkRows), threads);
}

benchmark::internal::Benchmark* cpu_timing(benchmark::internal::Benchmark* b, const Plan& plan) {
  return b->UseRealTime()->MinTime(plan.min_time_s)->Unit(benchmark::kMillisecond);
}

}  // namespace

void register_cpu_paths(const Plan& plan, BasisType basis, const Size& size) {
  const bool catmull_rom = basis == BasisType::CatmullRom;
  const bool swept =
      std::find(plan.swept_bases.begin(), plan.swept_bases.end(), basis) != plan.swept_bases.end();
  const bool anchor = size == kAnchor;
  if (!swept && !anchor) return;

  cpu_timing(benchmark::RegisterBenchmark(run_name("cpu_fast", basis, size).c_str(), bm_fast, basis,
                                          size, FastEvalOptions{}),
             plan);
  if (anchor && catmull_rom) {
    FastEvalOptions one_thread;
    one_thread.threads = 1;
    cpu_timing(benchmark::RegisterBenchmark(run_name("cpu_fast", basis, size, "threads:1").c_str(),
                                            bm_fast, basis, size, one_thread),
               plan);
    // Ordinary stores however large the output: what the streaming stores buy (or cost).
    FastEvalOptions cached;
    cached.streaming_threshold_bytes = ~std::size_t{0};
    cpu_timing(
        benchmark::RegisterBenchmark(run_name("cpu_fast", basis, size, "stores:cached").c_str(),
                                     bm_fast, basis, size, cached),
        plan);
    cached.threads = 1;
    cpu_timing(benchmark::RegisterBenchmark(
                   run_name("cpu_fast", basis, size, "stores:cached/threads:1").c_str(), bm_fast,
                   basis, size, cached),
               plan);
  }
  if ((catmull_rom || anchor) && size.rows() <= kReferenceMaxRows) {
    cpu_timing(benchmark::RegisterBenchmark(run_name("cpu_reference", basis, size).c_str(),
                                            bm_reference, basis, size),
               plan);
  }
  if (!catmull_rom) return;
  cpu_timing(benchmark::RegisterBenchmark(run_name("glm_catmull_rom", basis, size).c_str(), bm_glm,
                                          size, 0u),
             plan);
  if (anchor) {
    cpu_timing(benchmark::RegisterBenchmark(
                   run_name("glm_catmull_rom", basis, size, "threads:1").c_str(), bm_glm, size, 1u),
               plan);
  }
  cpu_timing(benchmark::RegisterBenchmark(run_name("cpu_memset", kAnyBasis, size).c_str(),
                                          bm_memset, size, 0u),
             plan);
  if (anchor) {
    cpu_timing(
        benchmark::RegisterBenchmark(run_name("cpu_memset", kAnyBasis, size, "threads:1").c_str(),
                                     bm_memset, size, 1u),
        plan);
  }
  cpu_timing(benchmark::RegisterBenchmark(run_name("cpu_stream", kAnyBasis, size).c_str(),
                                          bm_stream, size),
             plan);
}

void register_cpu_ratio(const Plan& plan) {
  // All cores (the target's comparison) and one thread each: on a shared machine the second
  // core is often busy, and one thread against one thread is then the steadier ratio.
  for (unsigned threads : {0u, 1u}) {
    benchmark::RegisterBenchmark(run_name("ratio_cpu_fast_vs_memset", BasisType::CatmullRom,
                                          kAnchor, threads == 1 ? "threads:1" : "")
                                     .c_str(),
                                 bm_ratio_cpu, kAnchor, threads)
        ->UseRealTime()
        ->Iterations(4 * plan.ratio_iterations)
        ->Unit(benchmark::kMillisecond);
  }
}

}  // namespace vks::bench
