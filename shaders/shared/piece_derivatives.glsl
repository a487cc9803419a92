// C, C', C'', C''' of a rational Bezier piece (rational.glsl's Piece, degree kDegree) at u,
// derivatives by u: de Casteljau in four dimensions down to the last four points (level
// p - 3), their forward differences for the homogeneous derivatives A^(k) (k <= 3), then the
// generalized quotient rule, A = w C:
//   C'   = (A'   - w' C) / w
//   C''  = (A''  - w'' C - 2 w' C') / w
//   C''' = (A''' - w''' C - 3 w'' C' - 3 w' C'') / w
// C and C' are rational.glsl's piece_evaluate (the same arithmetic, so its derived error
// bound, tests/gpu/pieces_bound.hpp, holds for them). The CPU twin is
// vks::rational_bezier_derivatives. Include after rational.glsl.
#ifndef VKSPLINE_PIECE_DERIVATIVES_GLSL
#define VKSPLINE_PIECE_DERIVATIVES_GLSL

struct PieceDerivatives {
  vec3 d[4];
};

PieceDerivatives piece_derivatives(Piece piece, float u) {
  PieceDerivatives result;
  piece_evaluate(piece, u, result.d[0], result.d[1]);
  const float s = 1.0 - u;
  vec4 d[VKS_MAX_PIECE_POINTS] = piece.q;
  // Levels r = 1 .. p - 3 (fixed trip counts, guarded: rational.glsl says why).
  for (uint r = 1u; r + 3u <= kDegree; ++r) {
    for (uint i = 0u; i < kDegree; ++i) {
      if (i + r <= kDegree) d[i] = s * d[i] + u * d[i + 1u];
    }
  }
  // The points of level max(p - 3, 0): m + 1 of them, m = min(p, 3).
  const uint m = min(kDegree, 3u);
  vec4 a1 = vec4(0.0);
  vec4 a2 = vec4(0.0);
  vec4 a3 = vec4(0.0);
  float w = 1.0;  // A.w at u
  const float p = float(kDegree);
  if (m == 3u) {
    a3 = (p * (p - 1.0) * (p - 2.0)) * (((d[3] - d[0]) + 3.0 * (d[1] - d[2])));
    const vec4 e0 = s * d[0] + u * d[1];
    const vec4 e1 = s * d[1] + u * d[2];
    const vec4 e2 = s * d[2] + u * d[3];
    a2 = (p * (p - 1.0)) * ((e2 - e1) - (e1 - e0));
    const vec4 f0 = s * e0 + u * e1;
    const vec4 f1 = s * e1 + u * e2;
    a1 = p * (f1 - f0);
    w = s * f0.w + u * f1.w;
  } else if (m == 2u) {
    a2 = (p * (p - 1.0)) * ((d[2] - d[1]) - (d[1] - d[0]));
    const vec4 f0 = s * d[0] + u * d[1];
    const vec4 f1 = s * d[1] + u * d[2];
    a1 = p * (f1 - f0);
    w = s * f0.w + u * f1.w;
  } else {
    a1 = p * (d[1] - d[0]);
    w = s * d[0].w + u * d[1].w;
  }
  const vec3 c = result.d[0];
  const vec3 c1 = result.d[1];
  const vec3 c2 = (a2.xyz - a2.w * c - 2.0 * a1.w * c1) / w;
  const vec3 c3 = (a3.xyz - a3.w * c - 3.0 * a2.w * c1 - 3.0 * a1.w * c2) / w;
  result.d[2] = c2;
  result.d[3] = c3;
  return result;
}

#endif
