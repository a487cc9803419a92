#version 460
// After the scan: the header that draws and dispatches without a readback.
//
// Reads:  params.capacity, total (the scan's total: every vertex of the subdivision)
// Writes: header's VkDrawIndirectCommand (vertex_count = min(total, capacity), one
//         instance), its VkDispatchIndirectCommand for subdivide_emit.comp over vertex_count,
//         and header.total. The atomic counters (depth limit, behind camera) are left alone.
#extension GL_GOOGLE_include_directive : require
#include "spline_layout.h"

layout(local_size_x = 1) in;
layout(constant_id = VKS_SPEC_ITEMS_PER_INVOCATION) const uint kRun = VKS_ITEMS_PER_INVOCATION;

layout(std430, set = 0, binding = VKS_SUBDIVIDE_BINDING_PARAMS) restrict readonly buffer Params {
  SubdivideParams params;
};
layout(std430, set = 0, binding = VKS_FINISH_BINDING_TOTAL) restrict readonly buffer Total {
  uint total;
};
layout(std430, set = 0, binding = VKS_FINISH_BINDING_HEADER) restrict buffer Header {
  SubdivideHeader header;
};

void main() {
  const uint n = min(total, params.capacity);
  const uint per_group = VKS_WORKGROUP_SIZE * kRun;
  header.vertex_count = n;
  header.instance_count = 1u;
  header.first_vertex = 0u;
  header.first_instance = 0u;
  header.dispatch_x = n / per_group + (n % per_group != 0u ? 1u : 0u);
  header.dispatch_y = 1u;
  header.dispatch_z = 1u;
  header.total = total;
}
