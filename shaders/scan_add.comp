#version 460
// Exclusive scan, step 2 of each level (after the level above is scanned): every value of
// block b gets the scanned sum of the blocks before it.
//
// Reads:        sums[block] (exclusive scan of the block sums)
// Reads/writes: data[count]
#extension GL_GOOGLE_include_directive : require
#include "spline_layout.h"

layout(local_size_x = VKS_WORKGROUP_SIZE) in;

layout(std430, set = 0, binding = VKS_SCAN_BINDING_DATA) restrict buffer Data { uint data[]; };
layout(std430, set = 0, binding = VKS_SCAN_BINDING_SUMS) restrict readonly buffer Sums { uint sums[]; };
layout(push_constant) uniform Push { ScanPush pc; };

const uint kItems = VKS_SCAN_ITEMS_PER_INVOCATION;

uint saturating_add(uint a, uint b) {
  const uint s = a + b;
  return s < a ? VKS_SCAN_SATURATED : s;
}

void main() {
  const uint block = pc.first_block + gl_WorkGroupID.x;
  const uint add = sums[block];
  const uint base = block * VKS_SCAN_BLOCK + gl_LocalInvocationID.x * kItems;
  for (uint k = 0u; k < kItems; ++k) {
    if (base + k < pc.count) data[base + k] = saturating_add(data[base + k], add);
  }
}
