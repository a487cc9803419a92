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

// The rounding slack delta of a piece's sub-pieces: every Cartesian control point of a
// sub-piece that piece_restrict computes in float lies within delta (per coordinate) of the
// exact sub-piece's: 2p levels of convex combinations, each within 5u of the magnitudes
// (A = max |Q.xyz|, W_max), then the division (3u): delta = (10p + 3) u (A + P W_max) / W_min
// with P = A / W_min.
float piece_slack(Piece piece) {
  float a = 0.0;
  float w_min = piece.q[0].w;
  float w_max = piece.q[0].w;
  for (uint j = 0u; j <= kDegree; ++j) {
    const vec3 m = abs(piece.q[j].xyz);
    a = max(a, max(m.x, max(m.y, m.z)));
    w_min = min(w_min, piece.q[j].w);
    w_max = max(w_max, piece.q[j].w);
  }
  const float p = a / w_min;
  return float(10u * kDegree + 3u) * kUnitRoundoff * (a + p * w_max) / w_min * 1.0001;
}

// The distance from q to the box [lo, hi] (0 inside), less `slack`, less the rounding of the
// float distance itself (8u (|q| + |box|)): a lower bound on the distance from q to anything
// within `slack` of the box.
float box_lower_bound(vec3 q, vec3 lo, vec3 hi, float slack) {
  if (lo.x > hi.x) return kEmptyBox;
  const vec3 d = max(max(lo - q, q - hi), vec3(0.0));
  const vec3 m = max(abs(lo), abs(hi));
  const float mag = max(m.x, max(m.y, m.z)) + max(abs(q.x), max(abs(q.y), abs(q.z)));
  return length(d) - 2.0 * slack - 8.0 * kUnitRoundoff * mag;
}

#endif
