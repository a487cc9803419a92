#version 460
// NURBS -> pieces, once per curve: the rational Bezier form of every non-empty knot span.
//
// Reads:  points[n]  homogeneous control points (w x, w y, w z, w), float32
//         knots[]    vec2 (hi, lo) per knot: t = hi + lo to about 2^-48 relative
//         spans[P]   the knot index k of piece i (u_k < u_k+1)
// Writes: pieces[P * (p + 1)]  Q_ij at i (p + 1) + j
//
// Q_ij is the blossom f(a^(p-j), b^j) of the span [a, b] = [u_k, u_k+1] (Ramshaw): de Boor's
// triangle on the p + 1 points P_k-p .. P_k with the arguments x_1 .. x_p in place of one t,
//   level r:  d_i <- beta d_i-1 + alpha d_i,  alpha = (x_r - u_i) / (u_i+p+1-r - u_i),
//             beta = (u_i+p+1-r - x_r) / (u_i+p+1-r - u_i),      i = k .. k-p+r,
// every step a convex combination (x_r in [u_k, u_k+1] and u_i <= u_k < u_k+1 <= u_i+p+1-r),
// so the pieces' homogeneous points stay inside the hull of the curve's, with the rounding
// error docs/GPU_ERROR_BOUND.md bounds. The a-levels are shared: after m a's the state serves
// Q_p-m with p - m more b-levels. The CPU reference (vks::bezier_pieces) does the same in
// double; it is not this code.
//
// One invocation per piece: P is small next to the samples drawn from it.
#extension GL_GOOGLE_include_directive : require
#include "spline_layout.h"

layout(local_size_x = VKS_WORKGROUP_SIZE) in;
layout(constant_id = VKS_SPEC_DEGREE) const uint kDegree = 3u;

layout(std430, set = 0, binding = VKS_NURBS_BINDING_POINTS) restrict readonly buffer Points {
  vec4 points[];
};
layout(std430, set = 0, binding = VKS_NURBS_BINDING_KNOTS) restrict readonly buffer Knots {
  vec2 knots[];
};
layout(std430, set = 0, binding = VKS_NURBS_BINDING_SPANS) restrict readonly buffer Spans {
  uint spans[];
};
layout(std430, set = 0, binding = VKS_NURBS_BINDING_PIECES) restrict writeonly buffer Pieces {
  vec4 pieces[];
};
layout(push_constant) uniform Push { PiecesPush pc; };

// u_a - u_b from the two-float knots: (hi_a - hi_b) + (lo_a - lo_b), accurate to a few ulps
// of the difference itself however large the knots are (precise: no reassociation into
// (hi_a + lo_a) - (hi_b + lo_b), which would lose it).
float knot_difference(uint a, uint b) {
  const vec2 ka = knots[a];
  const vec2 kb = knots[b];
  precise float d = (ka.x - kb.x) + (ka.y - kb.y);
  return d;
}

// One level r >= 1 of the triangle with argument knot x (an index), on entries l = p .. r of
// d, downwards so that d[l - 1] is still the previous level's (entry l holds point k - p + l).
// The loop's trip count is the specialization constant (entries below r are skipped by a
// guard, not by the bound), so it unrolls and d stays in registers (see rational.glsl).
void blossom_level(inout vec4 d[VKS_MAX_PIECE_POINTS], uint k, uint r, uint x) {
  for (uint l = kDegree; l >= 1u; --l) {
    if (l < r) continue;
    const uint i = k - kDegree + l;
    const uint j = i + kDegree + 1u - r;
    const float width = knot_difference(j, i);
    const float alpha = knot_difference(x, i) / width;
    const float beta = knot_difference(j, x) / width;
    d[l] = beta * d[l - 1u] + alpha * d[l];
  }
}

void main() {
  const uint piece = gl_GlobalInvocationID.x;
  if (piece >= pc.piece_count) return;
  const uint k = spans[piece];
  vec4 state[VKS_MAX_PIECE_POINTS];
  for (uint l = 0u; l <= kDegree; ++l) state[l] = points[k - kDegree + l];
  const uint base = piece * (kDegree + 1u);
  // After m a-levels (m = 0 .. p) the state gives Q_p-m with p - m b-levels.
  for (uint m = 0u; m <= kDegree; ++m) {
    if (m > 0u) blossom_level(state, k, m, k);
    vec4 d[VKS_MAX_PIECE_POINTS] = state;
    for (uint r = 1u; r <= kDegree; ++r) {
      if (r > m) blossom_level(d, k, r, k + 1u);
    }
    pieces[base + kDegree - m] = d[kDegree];
  }
}
