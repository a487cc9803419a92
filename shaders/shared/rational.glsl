// Pieces (rational Bezier curves of degree kDegree, homogeneous control points): evaluation
// and the closed-form subdivision bounds, shared by evaluate_pieces.comp and the
// subdivide_pieces_*.comp passes. The CPU reference of the bounds is
// include/vkspline/core/rational_subdivision.hpp, which derives them; docs/GPU_ERROR_BOUND.md bounds
// the evaluation.
//
// Include after spline_layout.h and bounds.glsl, with the degree declared as
//   layout(constant_id = VKS_SPEC_DEGREE) const uint kDegree = 3u;
// The loops below run to kDegree: once specialized they unroll and the arrays stay in
// registers.
#ifndef VKSPLINE_RATIONAL_GLSL
#define VKSPLINE_RATIONAL_GLSL

// An includer that enables GL_EXT_control_flow_attributes and defines VKS_UNROLL_LOOPS gets
// the evaluation's loops marked [[unroll]].
#ifdef VKS_UNROLL_LOOPS
#define VKS_UNROLL [[unroll]]
#else
#define VKS_UNROLL
#endif

struct Piece {
  vec4 q[VKS_MAX_PIECE_POINTS];  // Q_0 .. Q_kDegree: (w x, w y, w z, w)
};

// C(u) and dC/du. de Casteljau in four dimensions, every step the convex combination
// (1 - u) a + u b (three roundings, fused or not), down to the two points of level p - 1,
// whose difference is the homogeneous derivative / p; then the quotient rule
// C' = (A' - A'.w C) / A.w. docs/GPU_ERROR_BOUND.md counts exactly these roundings.
void piece_evaluate(Piece piece, float u, out vec3 position, out vec3 derivative) {
  const float s = 1.0 - u;

  vec4 d[VKS_MAX_PIECE_POINTS] = piece.q;
  // Levels r = 1 .. p - 1: d[i] for i = 0 .. p - r. Both loops have trip counts fixed by the
  // specialization constant (the inner one guarded instead of bounded by r), so the compiler
  // unrolls them and d stays in registers: with the inner bound depending on r, lavapipe kept
  // d in memory and ran 3.7x slower. (The form "for r, for i + r <= kDegree" also came out of
  // Mesa 22.3's lavapipe wrong for degree >= 3: it read rows 1..p as row 0.)
  for (uint r = 1u; r < kDegree; ++r) {
    for (uint i = 0u; i < kDegree; ++i) {
      if (i + r <= kDegree) d[i] = s * d[i] + u * d[i + 1u];
    }
  }
  const vec4 a = s * d[0] + u * d[1];
  const vec4 h = float(kDegree) * (d[1] - d[0]);
  position = a.xyz / a.w;
  derivative = (h.xyz - h.w * position) / a.w;
}

vec3 piece_position(Piece piece, float u) {
  vec3 p;
  vec3 d;
  piece_evaluate(piece, u, p, d);
  return p;
}

// --- Bounds (vks::rational_bound). Everything here decides a count or a break point, so it
// is `precise`: the count pass and the emit pass must agree bit for bit. ---

// R0 >= sup |C - q0|, R1 >= sup |C'|, R2 >= sup |C''| on [0, 1] for the rational curve with
// numerator points p_i and denominators w_i > 0 (z = 0 for a 2D curve); q0 is the midpoint
// of the end points. See core/rational_subdivision.hpp for the derivation.
struct RationalMeasure {
  float r0;
  float r1;
  float r2;
};

// per_point_r0: R0 = max |P~_i| / W_i; false: max |P~_i| / w_min, the uniform cubics' screen
// bound (bounds.glsl), which a polynomial piece must match.
RationalMeasure rational_measure(vec3 p[VKS_MAX_PIECE_POINTS], float w[VKS_MAX_PIECE_POINTS],
                                 bool per_point_r0) {
  precise float w_min = w[0];
  for (uint i = 1u; i <= kDegree; ++i) w_min = min(w_min, w[i]);
  precise vec3 q0 = 0.5 * (p[0] / w[0] + p[kDegree] / w[kDegree]);
  precise vec3 t[VKS_MAX_PIECE_POINTS];
  for (uint i = 0u; i <= kDegree; ++i) t[i] = p[i] - q0 * w[i];
  precise float r0 = 0.0;
  for (uint i = 0u; i <= kDegree; ++i) r0 = max(r0, length(t[i]) / (per_point_r0 ? w[i] : w_min));
  precise float d1p = 0.0;
  precise float d1w = 0.0;
  for (uint i = 0u; i < kDegree; ++i) {
    d1p = max(d1p, length(t[i + 1u] - t[i]));
    d1w = max(d1w, abs(w[i + 1u] - w[i]));
  }
  precise float d2p = 0.0;
  precise float d2w = 0.0;
  for (uint i = 0u; i + 1u < kDegree; ++i) {
    d2p = max(d2p, length((t[i + 2u] - 2.0 * t[i + 1u]) + t[i]));
    d2w = max(d2w, abs((w[i + 2u] - 2.0 * w[i + 1u]) + w[i]));
  }
  const float n1 = float(kDegree);
  const float n2 = float(kDegree * (kDegree - 1u));
  RationalMeasure m;
  precise float r1 = (n1 * d1p + r0 * (n1 * d1w)) / w_min;
  precise float r2 = ((n2 * d2p + (2.0 * r1) * (n1 * d1w)) + r0 * (n2 * d2w)) / w_min;
  m.r0 = r0;
  m.r1 = r1;
  m.r2 = r2;
  return m;
}

RationalMeasure piece_measure(Piece piece) {
  vec3 p[VKS_MAX_PIECE_POINTS];
  float w[VKS_MAX_PIECE_POINTS];
  for (uint i = 0u; i <= kDegree; ++i) {
    p[i] = piece.q[i].xyz;
    w[i] = piece.q[i].w;
  }
  return rational_measure(p, w, true);
}

// Flatness: sqrt(R2 / (8 T)), the count is its ceiling (at least 1). For weights 1 and
// degree 3 this is Wang's sqrt(3/4 max |second difference| / T).
float piece_flatness_measure(Piece piece, float tolerance) {
  precise float x = sqrt(piece_measure(piece).r2 / (8.0 * tolerance));
  return x;
}

// ScreenFlatness: the same bound on the projected curve, whose homogeneous points are the
// clip-space c_i = VP Q_i (denominators c_i.w). False where a control point is not in
// front: c_i.w <= 0, or its own clip w (c_i.w / Q_i.w) not above min_w (NaN included).
bool piece_screen_measure(Piece piece, mat4 vp, vec2 half_size, float min_w, float tolerance,
                          bool rational, out float x) {
  vec3 p[VKS_MAX_PIECE_POINTS];
  float w[VKS_MAX_PIECE_POINTS];
  x = 0.0;
  for (uint i = 0u; i <= kDegree; ++i) {
    precise vec4 c = vp * piece.q[i];
    precise float depth = c.w / piece.q[i].w;
    if (!(c.w > 0.0) || !(depth > min_w)) return false;
    p[i] = vec3(half_size * c.xy, 0.0);
    w[i] = c.w;
  }
  precise float measure = sqrt(rational_measure(p, w, rational).r2 / (8.0 * tolerance));
  x = measure;
  return true;
}

// The half of the piece on [0, 1/2] (right = false) or [1/2, 1] (right = true): de Casteljau
// at 1/2, each step 0.5 (a + b) (one rounding: the product by 0.5 is exact).
Piece piece_half(Piece piece, bool right) {
  precise vec4 t[VKS_MAX_PIECE_POINTS] = piece.q;
  Piece left_half;
  Piece right_half;
  left_half.q[0] = t[0];
  right_half.q[kDegree] = t[kDegree];
  // Row r (r = 1 .. p) has p + 1 - r points; fixed trip counts, see piece_evaluate.
  for (uint r = 1u; r <= kDegree; ++r) {
    for (uint i = 0u; i < kDegree; ++i) {
      if (i + r <= kDegree) t[i] = 0.5 * (t[i] + t[i + 1u]);
    }
    left_half.q[r] = t[0];
    right_half.q[kDegree - r] = t[kDegree - r];
  }
  return right ? right_half : left_half;
}

// MaxLength: s_m >= |C'(u)| on [m/8, (m+1)/8], 8 R1 of sub-piece m. The same kind of piecewise-constant bound as
// speed_bounds() in bounds.glsl, so speed_bound_total and max_length_break apply.
// Sub-piece m (m = 0..7) over [m/8, (m+1)/8]: three halvings, the bits of m from the top
// choosing the half.
Piece piece_sub(Piece piece, uint m) {
  Piece sub = piece_half(piece, (m & 4u) != 0u);
  sub = piece_half(sub, (m & 2u) != 0u);
  return piece_half(sub, (m & 1u) != 0u);
}

void piece_speed_bounds(Piece piece, out float s[VKS_SPEED_BOUND_PIECES]) {
  for (uint m = 0u; m < VKS_SPEED_BOUND_PIECES; ++m) {
    precise float bound = float(VKS_SPEED_BOUND_PIECES) * piece_measure(piece_sub(piece, m)).r1;
    s[m] = bound;
  }
}

#endif
