#include "grouped_vertices.hpp"

#include <algorithm>

namespace vks::gpu_test {

using gpu::GpuVertex;

Vec3 position_of(const GpuVertex& v) {
  return Vec3(v.position[0], v.position[1], v.position[2]);
}

Grouped group_gpu(const std::vector<GpuVertex>& vertices, std::size_t segments, bool closed) {
  Grouped out;
  out.u.resize(segments);
  out.position.resize(segments);
  const std::size_t body =
      closed ? vertices.size() : vertices.size() - std::min<std::size_t>(vertices.size(), 1);
  for (std::size_t i = 0; i < body; ++i) {
    const GpuVertex& v = vertices[i];
    if (v.segment >= segments) {
      out.order_ok = false;
      continue;
    }
    if (i > 0 && (vertices[i - 1].segment > v.segment ||
                  (vertices[i - 1].segment == v.segment && vertices[i - 1].u >= v.u))) {
      out.order_ok = false;
    }
    out.u[v.segment].push_back(v.u);
    out.position[v.segment].push_back(position_of(v));
  }
  if (!closed) {
    out.final_ok =
        !vertices.empty() && vertices.back().segment == segments - 1 && vertices.back().u == 1.0f;
  }
  return out;
}

}  // namespace vks::gpu_test
