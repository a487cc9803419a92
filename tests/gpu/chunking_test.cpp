// Outputs larger than one chunk are produced chunk by chunk and streamed, in row order, with
// rows identical to a one-chunk run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "error_bound.hpp"
#include "gpu_fixture.hpp"
#include "vkspline/core/reference.hpp"
#include "vkspline/gpu/resident_curve.hpp"

namespace vks::gpu_test {
namespace {

class Chunking : public GpuTest {};

std::vector<Vec3> wave(std::size_t n) {
  std::vector<Vec3> points;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i);
    points.emplace_back(t, std::sin(0.7 * t) * 3.0, std::cos(0.3 * t));
  }
  return points;
}

// Checks the first and the last row of every streamed chunk, and every kStride-th row, against
// the double reference within each row's derived bound (error_bound.hpp): a chunk that holds
// another segment's rows, wrong parameters or wrong values fails, for a small fraction of the
// cost of checking every row.
class SpotCheck {
 public:
  // Prime, so that the checked rows fall on every sample index j of a segment.
  static constexpr std::uint64_t kStride = 4099;
  SpotCheck(const Spline& spline, std::uint32_t samples)
      : reference_(spline),
        bound_(spline),
        grid_{spline.segment_count(), samples, spline.spec().closed} {}

  void check(std::span<const gpu::GpuSample> rows, std::uint64_t first) {
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (i % kStride != 0 && i + 1 != rows.size()) continue;
      const std::uint64_t row = first + i;
      const std::size_t k = grid_.segment_of(row);
      const double u = grid_.u_of(row);
      const CurvePoint want = reference_.at(k, u);
      const SampleBound limit = bound_.at(k, u);
      double units = 0.0;
      for (int c = 0; c < 3; ++c) {
        units =
            std::max(units, std::abs(rows[i].position[c] - want.position[c]) / limit.position[c]);
        units = std::max(units, std::abs(rows[i].derivative[c] - want.d1[c]) / limit.derivative[c]);
      }
      ++checked;
      worst = std::max(worst, units);
      if (!(units <= 1.0) && violations++ == 0) {
        first_violation = "row " + std::to_string(row) + " (segment " + std::to_string(k) + ", u " +
                          std::to_string(u) + "): " + std::to_string(units) + " bound";
      }
    }
  }

  std::uint64_t checked = 0;
  std::uint64_t violations = 0;
  double worst = 0.0;  // in units of the row's bound
  std::string first_violation;

 private:
  ReferenceEvaluator reference_;
  ErrorBound bound_;
  gpu::SampleGrid grid_;
};

struct Stream {
  std::vector<gpu::GpuSample> rows;
  std::size_t chunks = 0;
  std::size_t largest = 0;
};

Stream stream(gpu::Evaluator& evaluator, const gpu::ResidentCurve& curve, const CurveSpec& spec,
              std::uint32_t samples) {
  Stream out;
  evaluator.sample(
      {curve, spec}, samples, [&](std::span<const gpu::GpuSample> rows, std::uint64_t first) {
        EXPECT_EQ(first, out.rows.size()) << "chunks must arrive in row order, each once";
        out.rows.insert(out.rows.end(), rows.begin(), rows.end());
        out.largest = std::max(out.largest, rows.size());
        ++out.chunks;
      });
  return out;
}

TEST_F(Chunking, small_chunks_give_the_rows_of_one_chunk) {
  // 100 rows a chunk: 3 runs of 32 samples (+ the final row). N = 37 and N = 1 split the
  // segments of a 203-point curve across chunks; N = 1000 puts each segment of an 8-point
  // curve into ten chunks.
  const gpu::ResidentCurve long_curve(context(), wave(203));
  const gpu::ResidentCurve short_curve(context(), wave(8));
  struct Case {
    const gpu::ResidentCurve* curve;
    std::uint32_t samples;
  };
  const Case cases[] = {{&long_curve, 37}, {&long_curve, 1}, {&short_curve, 1000}};
  for (bool staged : {false, true}) {
    gpu::EvaluatorOptions small;
    small.max_chunk_bytes = 100 * sizeof(gpu::GpuSample);
    small.force_staged_readback = staged;
    gpu::Evaluator chunked(context(), small);
    EXPECT_EQ(chunked.chunk_bytes(), 100 * sizeof(gpu::GpuSample));
    EXPECT_EQ(chunked.direct_readback(), evaluator().direct_readback() && !staged);
    for (const CurveSpec& spec :
         {CurveSpec{BasisType::CatmullRom, 0.5, false}, CurveSpec{BasisType::BSpline, 0.5, true},
          CurveSpec{BasisType::Natural, 0.5, false}, CurveSpec{BasisType::Natural, 0.5, true}}) {
      for (const Case& c : cases) {
        SCOPED_TRACE(std::string(basis_name(spec.basis)) + (spec.closed ? " closed" : " open") +
                     " N " + std::to_string(c.samples) + (staged ? " staged" : " direct"));
        const Stream whole = stream(evaluator(), *c.curve, spec, c.samples);
        const Stream parts = stream(chunked, *c.curve, spec, c.samples);
        EXPECT_EQ(whole.chunks, 1u);
        EXPECT_GE(parts.chunks, (whole.rows.size() + 99) / 100);
        EXPECT_LE(parts.largest, 100u);
        ASSERT_EQ(parts.rows.size(), whole.rows.size());
        EXPECT_EQ(0, std::memcmp(parts.rows.data(), whole.rows.data(),
                                 whole.rows.size() * sizeof(gpu::GpuSample)));
      }
    }
  }
}

TEST_F(Chunking, a_million_rows_stream_through_bounded_chunks) {
  // 1e5 segments x 128 samples (12.8 M rows, 307 MB) with the default chunk (64 MiB on
  // lavapipe): the host holds two chunks at most and reduces as rows arrive.
  const gpu::ResidentCurve curve(context(), wave(100003));
  std::uint64_t rows = 0;
  std::size_t chunks = 0;
  double max_x = 0.0;
  const gpu::SampleGrid grid =
      evaluator().sample({curve, {BasisType::CatmullRom, 0.5, false}}, 128,
                         [&](std::span<const gpu::GpuSample> part, std::uint64_t first) {
                           EXPECT_EQ(first, rows);
                           rows += part.size();
                           ++chunks;
                           for (const gpu::GpuSample& s : part)
                             max_x = std::max<double>(max_x, s.position[0]);
                         });
  EXPECT_EQ(rows, grid.row_count());
  EXPECT_EQ(rows, 100000u * 128u + 1u);
  EXPECT_GE(chunks, 5u);
  EXPECT_NEAR(max_x, 100001.0, 1e-2);  // the curve ends at point n-2 = 100001
}

}  // namespace
}  // namespace vks::gpu_test

namespace vks::gpu_test {
namespace {

// The peak resident set of this process in bytes (Linux), or 0 where unknown.
std::uint64_t peak_resident_bytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stoull(line.substr(6)) * 1024;  // "... kB"
  }
  return 0;
}

// 1e6 segments x 1024 samples = 1.02e9 rows, 24.6 GB of output, streamed through 64 MiB
// chunks (13-20 s on lavapipe with validation): the process stays within a few hundred MB.
TEST_F(Chunking, a_billion_samples_stream_in_bounded_memory) {
  const std::vector<Vec3> points = wave(1000003);
  const CurveSpec spec{BasisType::CatmullRom, 0.5, false};
  const gpu::ResidentCurve curve(context(), points);
  const Spline spline(points, spec);
  SpotCheck spot(spline, 1024);
  std::uint64_t rows = 0;
  std::size_t chunks = 0;
  const gpu::SampleGrid grid = evaluator().sample(
      {curve, spec}, 1024, [&](std::span<const gpu::GpuSample> part, std::uint64_t first) {
        ASSERT_EQ(first, rows);
        rows += part.size();
        ++chunks;
        spot.check(part, first);
      });
  EXPECT_EQ(rows, grid.row_count());
  EXPECT_EQ(rows, 1000000ull * 1024ull + 1ull);
  EXPECT_EQ(spot.violations, 0u) << spot.first_violation;
  EXPECT_GE(spot.checked, rows / SpotCheck::kStride);
  std::cout << "[ chunks   ] " << chunks << " chunks, " << spot.checked << " rows checked, worst "
            << spot.worst << " of the bound\n";
  const std::uint64_t peak = peak_resident_bytes();
  std::cout << "[ memory   ] peak resident set " << peak / (1024 * 1024) << " MiB for "
            << rows * sizeof(gpu::GpuSample) / (1024 * 1024) << " MiB of rows\n";
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer's quarantine holds the driver's freed per-dispatch blocks (measured
  // ~12 MiB a chunk on lavapipe; gone with quarantine_size_mb=0): no bound to check here.
  (void)peak;
#else
  if (peak > 0) {
    EXPECT_LT(peak, std::uint64_t{1} << 30);
  }
#endif
}

}  // namespace
}  // namespace vks::gpu_test
