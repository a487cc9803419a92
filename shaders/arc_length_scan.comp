#version 460
// The float-float exclusive scan of the panels' sums (gpu::ArcLength): each vec4 holds two
// values (hi, lo) (the Gauss sums in xy, the bounds in zw), added with TwoSum, so that the
// table's rounding is about 2^-47 of the running sum per addition instead of 2^-24.
// Multi-level like gpu::ExclusiveScan, every level its own dispatch:
//   mode 0 (reduce): invocation r adds in[r R .. r R + R) into out[r] (R = VKS_ARC_SCAN_RUN);
//   mode 1 (down):   invocation r writes out[j] = offset_r + in[r R] + .. + in[j - 1] for its
//                    run, offset_r = offsets[r] (0 without offsets), and the last run also
//                    out[count] = the total.
#extension GL_GOOGLE_include_directive : require
#include "spline_layout.h"
#include "arc_length_layout.h"

layout(local_size_x = VKS_WORKGROUP_SIZE) in;

layout(std430, set = 0, binding = VKS_ARC_SCAN_BINDING_IN) readonly buffer In { vec4 values[]; };
layout(std430, set = 0, binding = VKS_ARC_SCAN_BINDING_OFFSETS) readonly buffer Offsets { vec4 offsets[]; };
layout(std430, set = 0, binding = VKS_ARC_SCAN_BINDING_OUT) writeonly buffer Out { vec4 result[]; };
layout(push_constant) uniform Push { ArcScanPush pc; };

vec2 ff_add(vec2 a, vec2 b) {
  precise float s = a.x + b.x;
  precise float bb = s - a.x;
  precise float e = (a.x - (s - bb)) + (b.x - bb);
  e += a.y + b.y;
  precise float hi = s + e;
  precise float lo = e - (hi - s);
  return vec2(hi, lo);
}

vec4 ff2_add(vec4 a, vec4 b) { return vec4(ff_add(a.xy, b.xy), ff_add(a.zw, b.zw)); }

void main() {
  const uint r = gl_GlobalInvocationID.x;
  const uint count = pc.count;
  const uint runs = (count + VKS_ARC_SCAN_RUN - 1u) / VKS_ARC_SCAN_RUN;
  if (r >= runs) return;
  const uint begin = r * VKS_ARC_SCAN_RUN;
  const uint end = min(begin + VKS_ARC_SCAN_RUN, count);
  const bool down = pc.mode == 1u;
  vec4 running = (down && pc.has_offsets == 1u) ? offsets[r] : vec4(0.0);
  for (uint j = begin; j < end; ++j) {
    if (down) result[j] = running;
    running = ff2_add(running, values[j]);
  }
  if (!down) {
    result[r] = running;
  } else if (r + 1u == runs) {
    result[count] = running;
  }
}
