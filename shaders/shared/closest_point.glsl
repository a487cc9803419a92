// Helpers of the closest-point and bounds passes (closest_query.comp, closest_tree.comp,
// bounds_pieces.comp): a piece restricted to a u-interval, the Cartesian box of a piece and
// the distance to a box, and the rounding slack those carry. docs/CLOSEST_POINT.md derives
// the slack. Include after rational.glsl (Piece, kDegree, VKS_UNROLL).
#ifndef VKSPLINE_CLOSEST_POINT_GLSL
#define VKSPLINE_CLOSEST_POINT_GLSL

const float kUnitRoundoff = 5.9604645e-8;  // 2^-24
const float kEmptyBox = 3.0e38;

// The piece on [a, b] (0 <= a < b <= 1): de Casteljau at a keeping the right part, then at
// (b - a) / (1 - a) keeping the left part. Fixed trip counts (rational.glsl says why).
Piece piece_restrict(Piece piece, float a, float b) {
  Piece right = piece;
  if (a > 0.0) {
    vec4 t[VKS_MAX_PIECE_POINTS] = piece.q;
    const float s = 1.0 - a;
    for (uint r = 1u; r <= kDegree; ++r) {
      for (uint i = 0u; i < kDegree; ++i) {
        if (i + r <= kDegree) t[i] = s * t[i] + a * t[i + 1u];
      }
      right.q[kDegree - r] = t[kDegree - r];
    }
  }
  if (b >= 1.0) return right;
  const float v = (b - a) / (1.0 - a);
  const float sv = 1.0 - v;
  Piece left = right;
  vec4 t[VKS_MAX_PIECE_POINTS] = right.q;
  for (uint r = 1u; r <= kDegree; ++r) {
    for (uint i = 0u; i < kDegree; ++i) {
      if (i + r <= kDegree) t[i] = sv * t[i] + v * t[i + 1u];
    }
    left.q[r] = t[0];
  }
  return left;
}

// The box of the Cartesian control points Q_j.xyz / Q_j.w.
void piece_hull(Piece piece, out vec3 lo, out vec3 hi) {
  lo = piece.q[0].xyz / piece.q[0].w;
  hi = lo;
  for (uint j = 1u; j <= kDegree; ++j) {
    const vec3 p = piece.q[j].xyz / piece.q[j].w;
    lo = min(lo, p);
    hi = max(hi, p);
  }
}

// The rounding slack of a piece's sub-pieces (docs/CLOSEST_POINT.md, "Slack"). Every step of
// piece_restrict and piece_half is a combination of homogeneous points with coefficients >= 0
// (the first restrict at a: s = 1 - a and a, both exact for a dyadic a; the second at
// v = fl((b - a) / (1 - a)) with sv = fl(1 - v), one more relative rounding; the halving 0.5),
// so a sub-piece's point is sum c_i Q_i (1 + theta_i) with |theta_i| <= gamma_6p per
// coordinate: 2 roundings a level for 2p levels, 1 for sv on p of them, 1 a level for the p
// halvings. With X = max |Q_i.xyz / Q_i.w| (inf norm) a ratio of such sums is within
// 2 gamma_6p X / (1 - gamma_6p) of the exact ratio per coordinate: so are the Cartesian control
// points (plus 5u X: the division is 2.5 ulp) and every point of the sub-piece's curve.
// Returns delta = (2 gamma_6p / (1 - gamma_6p) + 5u) X' with X' = 1.001 X (X's own rounding
// and the sub-pieces' points, which lie within the piece's hull + delta). `x_out` is X'.
float piece_slack(Piece piece, out float x_out) {
  float x = 0.0;
  for (uint j = 0u; j <= kDegree; ++j) {
    const vec3 m = abs(piece.q[j].xyz / piece.q[j].w);
    x = max(x, max(m.x, max(m.y, m.z)));
  }
  x_out = 1.001 * x;
  const float k = float(6u * kDegree) * kUnitRoundoff;
  const float gamma = k / (1.0 - k);
  return (2.0 * gamma / (1.0 - gamma) + 5.0 * kUnitRoundoff) * x_out * 1.0001;
}

// The distance from q to the box [lo, hi] (0 inside; kEmptyBox for an empty box), and in
// `noise` what a lower bound must take off it: 2 slack (a point within `slack` per
// coordinate of the box is within sqrt(3) slack of it) and the rounding of the float
// distance itself, 8u (|q| + |box|) with |box| = max |lo|, |hi| (inf norms). raw - noise is a
// lower bound on the distance from q to anything within `slack` of the box.
float box_distance(vec3 q, vec3 lo, vec3 hi, float slack, out float noise) {
  noise = 0.0;
  if (lo.x > hi.x) return kEmptyBox;
  const vec3 d = max(max(lo - q, q - hi), vec3(0.0));
  const vec3 m = max(abs(lo), abs(hi));
  const float mag = max(m.x, max(m.y, m.z)) + max(abs(q.x), max(abs(q.y), abs(q.z)));
  noise = 2.0 * slack + 8.0 * kUnitRoundoff * mag;
  return length(d);
}

// The second-order bound of core/closest_point.cpp on a sub-piece S (its own v in [0, 1],
// the exact curve of its float points): f = |C - q|^2 >= f(1/2) - |f'(1/2)| / 2 - M2 / 8,
// M2 = 2 (R1^2 + (|C(1/2) - q| + R1 / 2) R2), with every float quantity replaced by a bound
// that covers its rounding (docs/CLOSEST_POINT.md, "The GPU's second-order bound"), X the
// parent's X' (piece_slack), g_k = k u:
//   c = C(1/2) (p levels at the exact 1/2, then a division): within e_c = sqrt3 (2 g_p + 5u) X;
//   dc = C'(1/2): within e_d = sqrt3 (X u (8p^2 + 18p) + (g_p + 5u) |dc|);
//   t_i = P_i - q0 w_i: within 3 sqrt3 u X w_i, so R0 within 3 sqrt3 u X, the first differences
//   within 6 sqrt3 u X w_max, the second within 12 sqrt3 u X w_max (w of S), D2W within
//   8u w_max;
//   |r| = |c - q|: within e_r = e_c + sqrt3 u (|c| + |q|) + 3u |r|.
// Each computed bound is then raised by 16u for its own float arithmetic. Returns the bound
// less 2 slack (it then holds for the exact sub-piece); `raw` is the bound without the
// rounding terms (what halving could at best reach).
float taylor_lower_bound(Piece sub, vec3 q, float slack, float x, out float raw) {
  const float n1 = float(kDegree);
  const float n2 = float(kDegree * (kDegree - 1u));
  const float sq3 = 1.7320508;
  const float u = kUnitRoundoff;
  float w[VKS_MAX_PIECE_POINTS];
  vec3 t[VKS_MAX_PIECE_POINTS];
  float w_min = sub.q[0].w;
  float w_max = sub.q[0].w;
  for (uint i = 0u; i <= kDegree; ++i) {
    w[i] = sub.q[i].w;
    w_min = min(w_min, w[i]);
    w_max = max(w_max, w[i]);
  }
  const vec3 q0 = 0.5 * (sub.q[0].xyz / w[0] + sub.q[kDegree].xyz / w[kDegree]);
  for (uint i = 0u; i <= kDegree; ++i) t[i] = sub.q[i].xyz - q0 * w[i];
  float r0 = 0.0;
  float d1p = 0.0;
  float d1w = 0.0;
  float d2p = 0.0;
  float d2w = 0.0;
  for (uint i = 0u; i <= kDegree; ++i) r0 = max(r0, length(t[i]) / w[i]);
  for (uint i = 0u; i < kDegree; ++i) {
    d1p = max(d1p, length(t[i + 1u] - t[i]));
    d1w = max(d1w, abs(w[i + 1u] - w[i]));
  }
  for (uint i = 0u; i + 1u < kDegree; ++i) {
    d2p = max(d2p, length((t[i + 2u] - 2.0 * t[i + 1u]) + t[i]));
    d2w = max(d2w, abs((w[i + 2u] - 2.0 * w[i + 1u]) + w[i]));
  }
  const float up = 1.0 + 16.0 * u;
  const float r1_raw = (n1 * d1p + r0 * (n1 * d1w)) / w_min;
  const float r2_raw = ((n2 * d2p + (2.0 * r1_raw) * (n1 * d1w)) + r0 * (n2 * d2w)) / w_min;
  const float r0_hi = (r0 + 3.0 * sq3 * u * x) * up;
  const float d1p_hi = (d1p + 6.0 * sq3 * u * x * w_max) * up;
  const float d2p_hi = (d2p + 12.0 * sq3 * u * x * w_max) * up;
  const float d1w_hi = d1w * up;
  const float d2w_hi = (d2w + 8.0 * u * w_max) * up;
  const float r1 = ((n1 * d1p_hi + r0_hi * (n1 * d1w_hi)) / w_min) * up;
  const float r2 = (((n2 * d2p_hi + (2.0 * r1) * (n1 * d1w_hi)) + r0_hi * (n2 * d2w_hi)) / w_min) * up;

  vec3 c;
  vec3 dc;
  piece_evaluate(sub, 0.5, c, dc);
  const vec3 r = c - q;
  const float dist = length(r);
  const float dcl = length(dc);
  const float mag = max(abs(c.x), max(abs(c.y), abs(c.z))) + max(abs(q.x), max(abs(q.y), abs(q.z)));
  const float e_c = sq3 * (2.0 * n1 * u + 5.0 * u) * x * 1.0001;
  const float e_r = (e_c + sq3 * u * mag + 3.0 * u * dist) * up;
  const float e_d = sq3 * (x * u * (8.0 * n1 * n1 + 18.0 * n1) + (n1 + 5.0) * u * dcl) * up;
  const float dot_rd = abs(dot(r, dc));
  const float df_hi = (dot_rd + dist * e_d + e_r * (dcl + e_d) + 3.0 * u * dist * dcl) * up;
  const float dist_lo = max(dist - e_r, 0.0);
  const float dist_hi = dist + e_r;
  const float m2_hi = 0.25 * (r1 * r1 + (dist_hi + 0.5 * r1) * r2) * up;
  const float low = (dist_lo * dist_lo) * (1.0 - 4.0 * u) - df_hi - m2_hi;
  const float low_raw = dist * dist - dot_rd - 0.25 * (r1_raw * r1_raw + (dist + 0.5 * r1_raw) * r2_raw);
  raw = low_raw > 0.0 ? sqrt(low_raw) : 0.0;
  const float lb = low > 0.0 ? sqrt(low) * (1.0 - 4.0 * u) : 0.0;
  return lb - 2.0 * slack;
}

#endif
