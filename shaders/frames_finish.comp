#version 460
// Frames, pass 3: every sample's normal from its scanned prefix (a "set": the carried
// normal), made perpendicular to the tangent (Gram-Schmidt: the scan's renormalized
// quaternions keep it within rounding of that already), then on a closed curve with the
// holonomy distributed (RMF) rotated about the tangent by -holonomy * s / length, the
// holonomy being the signed angle about T0 from the first normal to the normal carried back
// to the start (prefix `count`); the binormal T x N.
//
// Reads:  maps[] (scanned), frames[] (tangent, s)
// Writes: frames[i].normal, frames[i].binormal for i < count
#extension GL_GOOGLE_include_directive : require
#include "spline_layout.h"
#include "query_layout.h"
#include "frames_layout.h"

layout(local_size_x = VKS_WORKGROUP_SIZE) in;

#include "frames_common.glsl"

layout(std430, set = 0, binding = VKS_FRAMES_BINDING_PIECES) readonly buffer Pieces { vec4 pieces[]; };
layout(std430, set = 0, binding = VKS_FRAMES_BINDING_SAMPLES) readonly buffer Samples {
  GpuSpacedPoint samples[];
};
layout(std430, set = 0, binding = VKS_FRAMES_BINDING_FRAMES) buffer Frames { GpuFrame frames[]; };
layout(std430, set = 0, binding = VKS_FRAMES_BINDING_MAPS) readonly buffer Maps { GpuFrameMap maps[]; };
layout(push_constant) uniform Push { FramesPush pc; };

vec3 tangent_of(uint i) {
  return vec3(frames[i].tangent[0], frames[i].tangent[1], frames[i].tangent[2]);
}

void main() {
  const uint i = pc.first + gl_GlobalInvocationID.x;
  if (i >= pc.count) return;
  const vec3 t = tangent_of(i);
  vec3 n = perpendicular_unit(maps[i].n.xyz, t, maps[i].n.xyz);
  if (pc.distribute != 0u && pc.total > pc.count) {
    const vec3 t0 = tangent_of(0u);
    const vec3 n0 = perpendicular_unit(maps[0].n.xyz, t0, maps[0].n.xyz);
    const vec3 end = perpendicular_unit(maps[pc.count].n.xyz, t0, n0);
    const float holonomy = atan(dot(t0, cross(n0, end)), dot(n0, end));
    const float angle = -holonomy * (frames[i].s / pc.arc_length);
    n = perpendicular_unit(cos(angle) * n + sin(angle) * cross(t, n), t, n);
  }
  const vec3 b = cross(t, n);
  frames[i].normal[0] = n.x;
  frames[i].normal[1] = n.y;
  frames[i].normal[2] = n.z;
  frames[i].binormal[0] = b.x;
  frames[i].binormal[1] = b.y;
  frames[i].binormal[2] = b.z;
}
