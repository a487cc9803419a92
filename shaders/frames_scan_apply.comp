#version 460
// Frames, the scan, step 2 of each level (after the level above is scanned, inclusively):
// every element of block b > 0 gets the prefix of the blocks before it, sums[b - 1],
// composed before it.
//
// Reads:        sums[block]
// Reads/writes: data[count]
#extension GL_GOOGLE_include_directive : require
#include "spline_layout.h"
#include "frames_layout.h"

layout(local_size_x = VKS_WORKGROUP_SIZE) in;

#include "frames_common.glsl"

layout(std430, set = 0, binding = VKS_FRAMES_SCAN_BINDING_DATA) restrict buffer Data { GpuFrameMap data[]; };
layout(std430, set = 0, binding = VKS_FRAMES_SCAN_BINDING_SUMS) restrict readonly buffer Sums {
  GpuFrameMap sums[];
};
layout(push_constant) uniform Push { ScanPush pc; };

const uint kItems = VKS_FRAMES_SCAN_ITEMS;

void main() {
  const uint block = pc.first_block + gl_WorkGroupID.x;
  if (block == 0u) return;
  const GpuFrameMap before = sums[block - 1u];
  const uint base = block * VKS_FRAMES_SCAN_BLOCK + gl_LocalInvocationID.x * kItems;
  const uint count = pc.count;
  for (uint k = 0u; k < kItems; ++k) {
    if (base + k < count) data[base + k] = frame_map_then(before, data[base + k]);
  }
}
