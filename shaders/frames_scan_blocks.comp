#version 460
// Frames, the scan, step 1 of each level: every workgroup composes one block of
// VKS_FRAMES_SCAN_BLOCK scan elements in place (an inclusive prefix: element k becomes
// e_k after ... after e_first) and writes the block's total. The order matters (rotations do
// not commute): the running prefix is always the left operand, `first`, of frame_map_then.
// Like scan_blocks.comp, no workgroup waits for another: the levels are separate dispatches.
//
// Reads/writes: data[count]
// Writes:       sums[block]
#extension GL_GOOGLE_include_directive : require
#include "spline_layout.h"
#include "frames_layout.h"

layout(local_size_x = VKS_WORKGROUP_SIZE) in;

#include "frames_common.glsl"

layout(std430, set = 0, binding = VKS_FRAMES_SCAN_BINDING_DATA) restrict buffer Data { GpuFrameMap data[]; };
layout(std430, set = 0, binding = VKS_FRAMES_SCAN_BINDING_SUMS) restrict writeonly buffer Sums {
  GpuFrameMap sums[];
};
layout(push_constant) uniform Push { ScanPush pc; };

const uint kItems = VKS_FRAMES_SCAN_ITEMS;
shared vec4 partial_q[VKS_WORKGROUP_SIZE];
shared vec4 partial_n[VKS_WORKGROUP_SIZE];

void main() {
  const uint lane = gl_LocalInvocationID.x;
  const uint block = pc.first_block + gl_WorkGroupID.x;
  const uint base = block * VKS_FRAMES_SCAN_BLOCK + lane * kItems;
  const uint count = pc.count;

  // Each invocation composes its own consecutive elements serially ...
  GpuFrameMap inclusive[kItems];
  GpuFrameMap run = frame_map_identity();
  for (uint k = 0u; k < kItems; ++k) {
    if (base + k < count) run = frame_map_then(run, data[base + k]);
    inclusive[k] = run;
  }
  // ... then the workgroup scans the invocations' totals (Hillis-Steele, inclusive).
  partial_q[lane] = run.q;
  partial_n[lane] = run.n;
  barrier();
  for (uint offset = 1u; offset < VKS_WORKGROUP_SIZE; offset <<= 1u) {
    GpuFrameMap left = frame_map_identity();
    if (lane >= offset) {
      left.q = partial_q[lane - offset];
      left.n = partial_n[lane - offset];
    }
    barrier();
    GpuFrameMap mine;
    mine.q = partial_q[lane];
    mine.n = partial_n[lane];
    const GpuFrameMap combined = frame_map_then(left, mine);
    partial_q[lane] = combined.q;
    partial_n[lane] = combined.n;
    barrier();
  }
  GpuFrameMap before = frame_map_identity();
  if (lane > 0u) {
    before.q = partial_q[lane - 1u];
    before.n = partial_n[lane - 1u];
  }
  for (uint k = 0u; k < kItems; ++k) {
    if (base + k < count) data[base + k] = frame_map_then(before, inclusive[k]);
  }
  if (lane == VKS_WORKGROUP_SIZE - 1u) {
    GpuFrameMap total;
    total.q = partial_q[lane];
    total.n = partial_n[lane];
    sums[block] = total;
  }
}
