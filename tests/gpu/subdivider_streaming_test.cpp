// gpu::Subdivider's streamed output: an output larger than one chunk arrives chunk by chunk,
// in order, direct or staged, with the vertices of a one-chunk run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <span>
#include <vector>

#include "random_points.hpp"
#include "subdivider_fixture.hpp"

namespace vks::gpu_test {
namespace {

using gpu::GpuVertex;

using vks::testing::random_points;

TEST_F(SubdividerTest, small_chunks_stream_the_vertices_of_one_chunk) {
  const auto points = random_points(60, 5.0, 4);
  const gpu::ResidentCurve curve(context(), points);
  for (bool staged : {false, true}) {
    gpu::SubdividerOptions small;
    small.max_chunk_bytes = 100 * sizeof(GpuVertex);
    small.force_staged_readback = staged;
    gpu::Subdivider chunked(context(), small);
    EXPECT_EQ(chunked.chunk_bytes(), 100 * sizeof(GpuVertex));
    for (auto mode :
         {SubdivisionMode::MaxLength, SubdivisionMode::Flatness, SubdivisionMode::Recursive}) {
      for (const CurveSpec& spec :
           {CurveSpec{BasisType::CatmullRom, 0.5, false}, CurveSpec{BasisType::BSpline, 0.5, true},
            CurveSpec{BasisType::Natural, 0.5, false}}) {
        SubdivisionOptions options;
        options.mode = mode;
        options.length = 0.3;
        options.tolerance = 1e-3;
        const RunResult whole = run_gpu(subdivider(), curve, spec, options);
        std::vector<GpuVertex> parts;
        std::size_t chunks = 0, largest = 0;
        chunked.subdivide({curve, spec}, options,
                          [&](std::span<const GpuVertex> v, std::uint64_t first) {
                            EXPECT_EQ(first, parts.size());
                            parts.insert(parts.end(), v.begin(), v.end());
                            largest = std::max(largest, v.size());
                            ++chunks;
                          });
        ASSERT_EQ(parts.size(), whole.vertices.size());
        EXPECT_GE(chunks, (whole.vertices.size() + 99) / 100);
        EXPECT_LE(largest, 100u);
        EXPECT_EQ(
            0, std::memcmp(parts.data(), whole.vertices.data(), parts.size() * sizeof(GpuVertex)))
            << basis_name(spec.basis) << (staged ? " staged" : " direct");
      }
    }
  }
}

}  // namespace
}  // namespace vks::gpu_test
