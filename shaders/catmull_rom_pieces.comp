#version 460
// Catmull-Rom with knot intervals d_i = |p_i+1 - p_i|^alpha -> pieces (cubic, w = 1), from the
// resident points (ResidentCurve, vec4 with w = 0). Segment k runs from p_k+1 to p_k+2; a
// closed curve's indices wrap. The Bezier points are those of vks::catmull_rom_segment (the
// Barry-Goldman cubic as a Hermite cubic; see catmull_rom_param.cpp for the derivation):
//   out = (p1 - p0)/d0 * d1 * d1/(d0 + d1) + (p2 - p1) * d0/(d0 + d1)
//   in  = (p2 - p1) * d2/(d1 + d2) + (p3 - p2)/d2 * d1 * d1/(d1 + d2)
//   Q   = p1, p1 + out/3, p2 - in/3, p2
// with a/d taken as 0 where d = 0 (coincident points), as the CPU does.
#extension GL_GOOGLE_include_directive : require
#include "spline_layout.h"

layout(local_size_x = VKS_WORKGROUP_SIZE) in;

layout(std430, set = 0, binding = VKS_CR_BINDING_POINTS) restrict readonly buffer Points {
  vec4 points[];
};
layout(std430, set = 0, binding = VKS_CR_BINDING_PIECES) restrict writeonly buffer Pieces {
  vec4 pieces[];
};
layout(push_constant) uniform Push { PiecesPush pc; };

// |v| without overflow or underflow of the squares (0 only for v = 0).
float robust_length(vec3 v) {
  const float m = max(max(abs(v.x), abs(v.y)), abs(v.z));
  if (m == 0.0) return 0.0;
  return m * length(v / m);
}

float interval(vec3 a, vec3 b) {
  const float l = robust_length(b - a);
  return l > 0.0 ? pow(l, pc.alpha) : 0.0;
}

vec3 ratio(vec3 v, float d) { return d > 0.0 ? v / d : vec3(0.0); }
float ratio(float a, float d) { return d > 0.0 ? a / d : 0.0; }

vec3 point(uint i) {
  return points[i < pc.point_count ? i : i - pc.point_count].xyz;
}

void main() {
  const uint k = gl_GlobalInvocationID.x;
  if (k >= pc.piece_count) return;
  const vec3 p0 = point(k);
  const vec3 p1 = point(k + 1u);
  const vec3 p2 = point(k + 2u);
  const vec3 p3 = point(k + 3u);
  const float d0 = interval(p0, p1);
  const float d1 = interval(p1, p2);
  const float d2 = interval(p2, p3);
  const vec3 out_tangent = ratio(p1 - p0, d0) * d1 * ratio(d1, d0 + d1) + (p2 - p1) * ratio(d0, d0 + d1);
  const vec3 in_tangent = (p2 - p1) * ratio(d2, d1 + d2) + ratio(p3 - p2, d2) * d1 * ratio(d1, d1 + d2);
  const uint base = 4u * k;
  pieces[base + 0u] = vec4(p1, 1.0);
  pieces[base + 1u] = vec4(p1 + out_tangent / 3.0, 1.0);
  pieces[base + 2u] = vec4(p2 - in_tangent / 3.0, 1.0);
  pieces[base + 3u] = vec4(p2, 1.0);
}
