#version 460
// Exclusive scan, step 1 of each level: every workgroup scans one block of VKS_SCAN_BLOCK
// values in place and writes the block's sum.
//
// Reads/writes: data[count] (block b: values b*BLOCK .. b*BLOCK + BLOCK-1)
// Writes:       sums[block] = the block's total (the next level scans these)
//
// No workgroup waits for another (no decoupled look-back, no spinning on a flag): the levels
// are separate dispatches with barriers between them, so the scan needs no forward-progress
// guarantee between workgroups, which lavapipe and many GPUs do not give. Sums saturate at
// VKS_SCAN_SATURATED (associative for non-negative values), so an overflow cannot wrap into a
// small, plausible total.
#extension GL_GOOGLE_include_directive : require
#include "spline_layout.h"

layout(local_size_x = VKS_WORKGROUP_SIZE) in;

layout(std430, set = 0, binding = VKS_SCAN_BINDING_DATA) restrict buffer Data { uint data[]; };
layout(std430, set = 0, binding = VKS_SCAN_BINDING_SUMS) restrict writeonly buffer Sums { uint sums[]; };
layout(push_constant) uniform Push { ScanPush pc; };

const uint kItems = VKS_SCAN_ITEMS_PER_INVOCATION;
shared uint partial[VKS_WORKGROUP_SIZE];

uint saturating_add(uint a, uint b) {
  const uint s = a + b;
  return s < a ? VKS_SCAN_SATURATED : s;
}

void main() {
  const uint lane = gl_LocalInvocationID.x;
  const uint block = pc.first_block + gl_WorkGroupID.x;
  const uint base = block * VKS_SCAN_BLOCK + lane * kItems;

  // Each invocation scans its own consecutive values serially ...
  uint exclusive[kItems];
  uint run = 0u;
  for (uint k = 0u; k < kItems; ++k) {
    exclusive[k] = run;
    run = saturating_add(run, base + k < pc.count ? data[base + k] : 0u);
  }
  // ... then the workgroup scans the invocations' totals (Hillis-Steele, inclusive).
  partial[lane] = run;
  barrier();
  for (uint offset = 1u; offset < VKS_WORKGROUP_SIZE; offset <<= 1u) {
    const uint left = lane >= offset ? partial[lane - offset] : 0u;
    barrier();
    partial[lane] = saturating_add(partial[lane], left);
    barrier();
  }
  const uint before = lane > 0u ? partial[lane - 1u] : 0u;
  for (uint k = 0u; k < kItems; ++k) {
    if (base + k < pc.count) data[base + k] = saturating_add(before, exclusive[k]);
  }
  if (lane == VKS_WORKGROUP_SIZE - 1u) sums[block] = partial[lane];
}
