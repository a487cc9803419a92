#version 460
// Frames, pass 2: the scan element of every sample i < total (frames_layout.h).
//   i = 0: "set" the first normal: `up` made perpendicular to T0, or the world axis least
//          parallel to T0 where that part is under 1e-6 (core/curve_frames.hpp first_normal).
//   Frenet method, where the Frenet frame is defined (i < count): "set" the Frenet normal.
//   Otherwise "rotate" by the double-reflection step from sample i - 1 (Wang et al. 2008):
//   H1 the reflection along a = unit(x_i - x_i-1) (along T_i-1 where the samples coincide),
//   t_L = H1 T_i-1, H2 the reflection along b = unit(T_i - t_L) (left out, b = a, where
//   t_L = T_i). H2 H1 is the rotation about a x b by twice their angle: the unit quaternion
//   (a x b, a . b). It depends only on the curve, not on the normal it will carry.
//
// Reads:  frames[] (frames_eval's output)
// Writes: maps[i]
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
layout(std430, set = 0, binding = VKS_FRAMES_BINDING_FRAMES) readonly buffer Frames { GpuFrame frames[]; };
layout(std430, set = 0, binding = VKS_FRAMES_BINDING_MAPS) writeonly buffer Maps { GpuFrameMap maps[]; };
layout(push_constant) uniform Push { FramesPush pc; };

vec3 position_of(uint i) {
  return vec3(frames[i].position[0], frames[i].position[1], frames[i].position[2]);
}
vec3 tangent_of(uint i) {
  return vec3(frames[i].tangent[0], frames[i].tangent[1], frames[i].tangent[2]);
}

void main() {
  const uint i = pc.first + gl_GlobalInvocationID.x;
  if (i >= pc.total) return;
  const vec3 t = tangent_of(i);
  if (pc.method == VKS_FRAMES_METHOD_FRENET && i < pc.count && frames[i].frenet != 0u) {
    maps[i] = frame_map_set(vec3(frames[i].normal[0], frames[i].normal[1], frames[i].normal[2]));
    return;
  }
  if (i == 0u) {
    const vec3 up = pc.up.xyz;
    const vec3 p = up - dot(up, t) * t;
    vec3 n;
    if (length(p) >= 1e-6) {
      n = p / length(p);
    } else {
      const vec3 m = abs(t);
      const vec3 axis = (m.x <= m.y && m.x <= m.z) ? vec3(1.0, 0.0, 0.0)
                        : (m.y <= m.z)             ? vec3(0.0, 1.0, 0.0)
                                                   : vec3(0.0, 0.0, 1.0);
      n = perpendicular_unit(axis, t, vec3(0.0));
    }
    maps[i] = frame_map_set(n);
    return;
  }
  const vec3 t0 = tangent_of(i - 1u);
  const vec3 v1 = position_of(i) - position_of(i - 1u);
  const float l1 = length(v1);
  const vec3 a = l1 > 0.0 ? v1 / l1 : t0;
  const vec3 t_l = t0 - 2.0 * dot(a, t0) * a;
  const vec3 v2 = t - t_l;
  const float l2 = length(v2);
  const vec3 b = l2 > 0.0 ? v2 / l2 : a;
  vec4 q = vec4(cross(a, b), dot(a, b));
  GpuFrameMap m;
  m.q = q / length(q);
  m.n = vec4(0.0);
  maps[i] = m;
}
