#version 460
// A uniform cubic -> pieces (cubic, w = 1): segment k's Bezier points b_j = sum_r C(j, r) G_r,
// C = Mbez^-1 B, gathered from the resident points (or Natural's p, D list). The arithmetic is
// the subdivider's bezier_form (subdivide_common.glsl): one precise 4-term dot product a
// point, so the pieces are the Bezier points the subdivider bounds, bit for bit.
//
// Reads:  source[]  vec4 gather source
// Writes: pieces[]  vec4 Q_kj at 4 k + j
#extension GL_GOOGLE_include_directive : require
#include "spline_layout.h"

layout(local_size_x = VKS_WORKGROUP_SIZE) in;

layout(std430, set = 0, binding = VKS_BEZIER_BINDING_SOURCE) restrict readonly buffer Source {
  vec4 source[];
};
layout(std430, set = 0, binding = VKS_BEZIER_BINDING_PIECES) restrict writeonly buffer Pieces {
  vec4 pieces[];
};
layout(push_constant) uniform Push { BezierPiecesPush pc; };

vec3 gather(uint base, uint offset) { return source[(base + offset) % pc.source_count].xyz; }

vec3 bezier_point(vec4 c, vec3 g0, vec3 g1, vec3 g2, vec3 g3) {
  precise vec3 b = c.x * g0 + c.y * g1 + c.z * g2 + c.w * g3;
  return b;
}

void main() {
  const uint k = gl_GlobalInvocationID.x;
  if (k >= pc.segment_count) return;
  const uint base = pc.gather_stride * k;
  const vec3 g0 = gather(base, pc.gather_offsets.x);
  const vec3 g1 = gather(base, pc.gather_offsets.y);
  const vec3 g2 = gather(base, pc.gather_offsets.z);
  const vec3 g3 = gather(base, pc.gather_offsets.w);
  for (uint j = 0u; j < 4u; ++j) {
    pieces[4u * k + j] = vec4(bezier_point(pc.bezier_rows[j], g0, g1, g2, g3), 1.0);
  }
}
