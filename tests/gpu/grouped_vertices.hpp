// A GPU polyline (gpu::GpuVertex rows) regrouped by segment, the form the comparisons with
// the CPU reference take it in, checking the order contract of gpu::Subdivider on the way:
// segments non-decreasing, u increasing within a segment, and an open curve's last row the
// final vertex (S-1, u = 1).
#pragma once

#include <cstddef>
#include <vector>

#include "vkspline/core/vec.hpp"
#include "vkspline/gpu/subdivider.hpp"

namespace vks::gpu_test {

Vec3 position_of(const gpu::GpuVertex& v);

// Vertices grouped by segment (the final u = 1 vertex of an open curve apart).
struct Grouped {
  std::vector<std::vector<double>> u;
  std::vector<std::vector<Vec3>> position;
  bool order_ok = true;
  bool final_ok = true;
};
Grouped group_gpu(const std::vector<gpu::GpuVertex>& vertices, std::size_t segments, bool closed);

}  // namespace vks::gpu_test
