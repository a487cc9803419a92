#include "vkspline/core/fast_eval.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>

#include "vkspline/core/conversion.hpp"
#include "vkspline/core/error.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace vks {
namespace {

// The work is laid out in blocks of four samples, 24 float lanes: p(u_j) xyz, p'(u_j) xyz,
// then the same for u_j+1 .. u_j+3, exactly the 96 output bytes of those four rows. Every
// lane is one cubic A u^3 + B u^2 + C u + D by Horner: a position lane has (a, b, c, d), a
// derivative lane (0, 3a, 2b, c). So a block is six 4-wide or three 8-wide vectors with no
// shuffles, the compiler vectorises the plain lane loop, and the stores are contiguous.
constexpr int kRowsPerBlock = 4;
constexpr int kLanes = 6 * kRowsPerBlock;
constexpr float kLaneSample[kLanes] = {0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1,
                                       2, 2, 2, 2, 2, 2, 3, 3, 3, 3, 3, 3};

struct Lanes {
  alignas(32) float a[kLanes];
  alignas(32) float b[kLanes];
  alignas(32) float c[kLanes];
  alignas(32) float d[kLanes];
};

// k: one segment's coefficients a.xyz, b.xyz, c.xyz, d.xyz.
void make_lanes(const float* k, Lanes& l) {
  for (int s = 0; s < kRowsPerBlock; ++s) {
    for (int i = 0; i < 3; ++i) {
      const int p = 6 * s + i;
      const int d = p + 3;
      l.a[p] = k[i];
      l.b[p] = k[3 + i];
      l.c[p] = k[6 + i];
      l.d[p] = k[9 + i];
      l.a[d] = 0.0f;
      l.b[d] = 3.0f * k[i];
      l.c[d] = 2.0f * k[3 + i];
      l.d[d] = k[6 + i];
    }
  }
}

// One row from the first six lanes (the prologue, the tail and the final u = 1 row).
void eval_row(const Lanes& l, float u, FastSample& out) {
  float v[6];
  for (int i = 0; i < 6; ++i) v[i] = ((l.a[i] * u + l.b[i]) * u + l.c[i]) * u + l.d[i];
  std::memcpy(&out, v, sizeof(v));
}

// One block's 24 values into v (a plain lane loop: vectorised for whichever instruction set
// the function it is inlined into targets). u = float(j) * (1/N) as on the GPU;
// float(j) + 3 is exact for j < 2^24.
[[gnu::always_inline]] inline void eval_block(const Lanes& l, std::uint32_t j, float inv,
                                              float* v) {
  const float fj = static_cast<float>(j);
  for (int i = 0; i < kLanes; ++i) {
    const float u = (fj + kLaneSample[i]) * inv;
    v[i] = ((l.a[i] * u + l.b[i]) * u + l.c[i]) * u + l.d[i];
  }
}

// Samples j in [j, j_end) of one segment into dst[0 ..). `stream`: non-temporal stores
// (dst must be 8-byte aligned): rows are 24 bytes, so at most `align / 8 - 1` single rows
// bring an 8-byte aligned row to `align` bytes, and every 96-byte block keeps it.
template <std::uintptr_t kAlign>
[[gnu::always_inline]] inline std::uint32_t align_rows(const Lanes& l, std::uint32_t j,
                                                       std::uint32_t j_end, float inv,
                                                       FastSample*& dst) {
  while (j < j_end && (reinterpret_cast<std::uintptr_t>(dst) & (kAlign - 1)) != 0) {
    eval_row(l, static_cast<float>(j) * inv, *dst);
    ++j;
    ++dst;
  }
  return j;
}

// Whole blocks of rows from j while they fit, each evaluated into v and written by
// store(dst as floats, v); returns the first row left. For the baseline instruction set only:
// GCC does not inline a store of a wider target into it.
template <typename Store>
std::uint32_t write_blocks(const Lanes& l, std::uint32_t j, std::uint32_t j_end, float inv,
                           FastSample*& dst, Store store) {
  for (; j + kRowsPerBlock <= j_end; j += kRowsPerBlock, dst += kRowsPerBlock) {
    alignas(32) float v[kLanes];
    eval_block(l, j, inv, v);
    store(reinterpret_cast<float*>(dst), v);
  }
  return j;
}

// The baseline kernel (SSE2 on x86-64: 4-wide, 16-byte stores).
void eval_segment_baseline(const Lanes& l, std::uint32_t j, std::uint32_t j_end, float inv,
                           FastSample* dst, bool stream) {
#if defined(__SSE2__)
  if (stream) {
    j = align_rows<16>(l, j, j_end, inv, dst);
    j = write_blocks(l, j, j_end, inv, dst, [](float* f, const float* v) {
      for (int q = 0; q < kLanes; q += 4) _mm_stream_ps(f + q, _mm_load_ps(v + q));
    });
  }
#endif
  j = write_blocks(l, j, j_end, inv, dst,
                   [](float* f, const float* v) { std::memcpy(f, v, kLanes * sizeof(float)); });
  for (; j < j_end; ++j, ++dst) eval_row(l, static_cast<float>(j) * inv, *dst);
}

// x86-64 with AVX2 and FMA (chosen at run time): 8-wide, Horner's steps fused (one rounding
// each instead of two), 32-byte stores. Zen's write combining merges 32-byte non-temporal
// stores far better than 16-byte ones (measured 32 against 17 GB/s on one core here).
#if defined(__x86_64__) && defined(__GNUC__)
#define VKS_FAST_EVAL_AVX2 1
// The whole blocks of the AVX2 kernel, written with non-temporal (kStream) or cached stores:
// one loop, the store chosen at compile time.
template <bool kStream>
[[gnu::target("avx2,fma")]] std::uint32_t write_blocks_avx2(const Lanes& l, std::uint32_t j,
                                                            std::uint32_t j_end, float inv,
                                                            FastSample*& dst) {
  for (; j + kRowsPerBlock <= j_end; j += kRowsPerBlock, dst += kRowsPerBlock) {
    alignas(32) float v[kLanes];
    eval_block(l, j, inv, v);
    auto* f = reinterpret_cast<float*>(dst);
    for (int q = 0; q < kLanes; q += 8) {
      if constexpr (kStream) {
        _mm256_stream_ps(f + q, _mm256_load_ps(v + q));
      } else {
        _mm256_storeu_ps(f + q, _mm256_load_ps(v + q));
      }
    }
  }
  return j;
}

[[gnu::target("avx2,fma")]] void eval_segment_avx2(const Lanes& l, std::uint32_t j,
                                                   std::uint32_t j_end, float inv, FastSample* dst,
                                                   bool stream) {
  if (stream) {
    j = align_rows<32>(l, j, j_end, inv, dst);
    j = write_blocks_avx2<true>(l, j, j_end, inv, dst);
  } else {
    j = write_blocks_avx2<false>(l, j, j_end, inv, dst);
  }
  for (; j < j_end; ++j, ++dst) eval_row(l, static_cast<float>(j) * inv, *dst);
}

bool have_avx2() {
  static const bool have = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return have;
}
#endif

void eval_segment(const Lanes& l, std::uint32_t j, std::uint32_t j_end, float inv, FastSample* dst,
                  bool stream) {
#if defined(VKS_FAST_EVAL_AVX2)
  if (have_avx2()) {
    eval_segment_avx2(l, j, j_end, inv, dst, stream);
    return;
  }
#endif
  eval_segment_baseline(l, j, j_end, inv, dst, stream);
}

}  // namespace

FastEvaluator::FastEvaluator(const Spline& spline, const FastEvalOptions& options)
    : closed_(spline.spec().closed), options_(options) {
  const glm::dmat4 basis = basis_matrix(spline.spec().basis, spline.spec().tension);
  coefficients_.resize(spline.segment_count() * kFloatsPerSegment);
  for (std::size_t k = 0; k < spline.segment_count(); ++k) {
    const Segment power = to_power(basis, spline.geometry(k));
    float* out = coefficients_.data() + k * kFloatsPerSegment;
    for (int r = 0; r < 4; ++r) {
      for (int i = 0; i < 3; ++i) out[3 * r + i] = static_cast<float>(power[r][i]);
    }
  }
}

std::uint64_t FastEvaluator::row_count(std::uint32_t n) const {
  return static_cast<std::uint64_t>(segment_count()) * n + (closed_ ? 0 : 1);
}

void FastEvaluator::sample_range(std::uint32_t n, std::uint64_t first_row,
                                 std::span<FastSample> out, bool streaming) const {
  const float inv = static_cast<float>(1.0 / n);
  const std::uint64_t body_rows = static_cast<std::uint64_t>(segment_count()) * n;
  const std::uint64_t end = first_row + out.size();
  std::uint64_t row = first_row;
  Lanes lanes;
  while (row < end) {
    FastSample* dst = out.data() + (row - first_row);
    if (row >= body_rows) {  // an open curve's final row: the last segment at u = 1
      make_lanes(coefficients_.data() + (segment_count() - 1) * kFloatsPerSegment, lanes);
      eval_row(lanes, 1.0f, *dst);
      ++row;
      continue;
    }
    const std::uint64_t k = row / n;
    const auto j0 = static_cast<std::uint32_t>(row - k * n);
    const auto j1 = static_cast<std::uint32_t>(std::min<std::uint64_t>(n, j0 + (end - row)));
    make_lanes(coefficients_.data() + k * kFloatsPerSegment, lanes);
    eval_segment(lanes, j0, j1, inv, dst, streaming);
    row += j1 - j0;
  }
#if defined(__SSE2__)
  if (streaming) _mm_sfence();  // order the weakly-ordered streaming stores before returning
#endif
}

void FastEvaluator::sample_rows(std::uint32_t n, std::uint64_t first_row,
                                std::span<FastSample> out) const {
  if (n == 0) throw_bad_input("samples per segment must be at least 1");
  if (first_row > row_count(n) || out.size() > row_count(n) - first_row) {
    throw_bad_input("rows " + std::to_string(first_row) + " + " + std::to_string(out.size()) +
                    " exceed the sampling's " + std::to_string(row_count(n)) + " rows");
  }
  if (out.empty()) return;
  // Streaming needs 8-byte aligned rows (any allocation gives them) to reach 16 bytes.
  const bool streaming = out.size_bytes() > options_.streaming_threshold_bytes &&
                         (reinterpret_cast<std::uintptr_t>(out.data()) & 7u) == 0;

  unsigned threads =
      options_.threads != 0 ? options_.threads : std::max(1u, std::thread::hardware_concurrency());
  threads =
      static_cast<unsigned>(std::clamp<std::uint64_t>(out.size() / kMinRowsPerThread, 1, threads));
  const std::uint64_t per_thread = (out.size() + threads - 1) / threads;
  std::vector<std::thread> workers;
  workers.reserve(threads - 1);
  for (unsigned t = 1; t < threads; ++t) {
    const std::uint64_t begin = std::min<std::uint64_t>(out.size(), t * per_thread);
    const std::uint64_t count = std::min<std::uint64_t>(out.size() - begin, per_thread);
    workers.emplace_back([this, n, first_row, begin, count, out, streaming] {
      sample_range(n, first_row + begin, out.subspan(begin, count), streaming);
    });
  }
  sample_range(n, first_row, out.first(std::min<std::uint64_t>(out.size(), per_thread)), streaming);
  for (std::thread& worker : workers) worker.join();
}

}  // namespace vks
