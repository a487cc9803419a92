// The arc-length panels of one piece (gpu::ArcLength): the deterministic bisection, the Gauss
// sum through piece_evaluate and the disk certificate's bound, the float32 twins of
// core/arc_length.cpp (docs/ARC_LENGTH.md derives them). Include after spline_layout.h,
// arc_length_layout.h, bounds.glsl and rational.glsl, with kDegree declared.
#ifndef VKSPLINE_ARC_LENGTH_GLSL
#define VKSPLINE_ARC_LENGTH_GLSL

#define VKS_ARC_N VKS_ARC_GAUSS_POINTS
#define VKS_ARC_TERMS (2 * VKS_MAX_PIECE_POINTS)

// Float-float arithmetic: (hi, lo) with |lo| <= ulp(hi) / 2. TwoSum is exact under precise.
vec2 ff_add(vec2 a, vec2 b) {
  precise float s = a.x + b.x;
  precise float bb = s - a.x;
  precise float e = (a.x - (s - bb)) + (b.x - bb);
  e += a.y + b.y;
  precise float hi = s + e;
  precise float lo = e - (hi - s);
  return vec2(hi, lo);
}

// The piece moved by -q, q its point `at` (q_i.xyz - q q_i.w: the same curve less q). N =
// W P' - W' P, the certificate's numerator, and R1 do not change under P -> P - q W, so the
// panel's bound is the same in exact arithmetic; in float the coordinates become the piece's
// own size instead of its distance from the curve's origin (docs/ARC_LENGTH.md, "Magnitude").
Piece arc_translate(Piece piece, uint at) {
  precise vec3 q = piece.q[at].xyz / piece.q[at].w;
  Piece moved = piece;
  for (uint i = 0u; i <= kDegree; ++i) {
    moved.q[i].xyz = piece.q[i].xyz - q * piece.q[i].w;
  }
  return moved;
}

// The panel of `piece` at `depth` and `index` (u in [index, index + 1] 2^-depth), up to a
// translation: halvings from the root, the bits of index from the top choosing the half, each
// half moved to its own first point so that every halving rounds at the size of the panel it
// halves.
Piece arc_panel(Piece piece, uint depth, uint index) {
  Piece panel = arc_translate(piece, 0u);
  for (uint level = 0u; level < VKS_ARC_MAX_DEPTH; ++level) {
    if (level < depth) {
      panel = arc_translate(piece_half(panel, ((index >> (depth - 1u - level)) & 1u) != 0u), 0u);
    }
  }
  return panel;
}

// Q_n on [a, b] of the piece: sum_i w_i h |C'(c + h x_i)|, through piece_evaluate. Pass the
// piece translated to its first point (arc_translate(piece, 0u)): C' is the same, and the
// float evaluation of C' then rounds at the piece's own size, not at its distance from the
// curve's origin (docs/ARC_LENGTH.md, "The Gauss sums at the piece's own point").
float arc_gauss(Piece piece, float a, float b, float nodes[VKS_ARC_N], float weights[VKS_ARC_N]) {
  precise float h = 0.5 * (b - a);
  precise float c = a + h;
  precise float sum = 0.0;
  for (uint i = 0u; i < VKS_ARC_N; ++i) {
    precise float u = c + h * nodes[i];
    vec3 p;
    vec3 d;
    piece_evaluate(piece, u, p, d);
    precise float f = h * length(d);
    sum += weights[i] * f;
  }
  return sum;
}

float arc_binomial(uint n, uint k) {
  float b = 1.0;
  for (uint i = 1u; i <= VKS_MAX_PIECE_DEGREE; ++i) {
    if (i <= k) b = b * float(n - k + i) / float(i);
  }
  return b;
}

// The bound on |L - Q_n| of the panel (its own points): the disk certificate's smallest over
// rho in {1.5, 2, .., 256} (12 values), or R1 of the panel (certified = false), as gauss_panel_bound.
float arc_panel_bound(Piece panel, out bool certified) {
  // `panel` is at its own first point (arc_panel), so P_0 here is of the panel's size.
  const Piece left = piece_half(panel, false);
  precise vec4 taylor[VKS_MAX_PIECE_POINTS];
  for (uint j = 0u; j <= kDegree; ++j) {
    precise vec4 d = vec4(0.0);
    float sign = 1.0;
    for (uint m = 0u; m <= kDegree; ++m) {
      if (m <= j) {
        d += (sign * arc_binomial(j, m)) * left.q[kDegree - m];
        sign = -sign;
      }
    }
    taylor[j] = arc_binomial(kDegree, j) * d;
  }
  precise float norms[VKS_ARC_TERMS];
  for (uint k = 0u; k + 1u < VKS_ARC_TERMS; ++k) {
    precise vec3 sum = vec3(0.0);
    for (uint i = 0u; i <= kDegree; ++i) {
      if (i <= k && k - i + 1u <= kDegree) {
        sum += (taylor[i].w * float(k - i + 1u)) * taylor[k - i + 1u].xyz;
      }
      if (i <= k && i + 1u <= kDegree && k - i <= kDegree) {
        sum -= (float(i + 1u) * taylor[i + 1u].w) * taylor[k - i].xyz;
      }
    }
    norms[k] = (k <= 2u * kDegree - 2u) ? length(sum) : 0.0;
  }
  const float rhos[12] = float[12](1.5, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 32.0, 64.0, 128.0, 256.0);
  precise float best = piece_measure(panel).r1;
  certified = false;
  const float n0 = norms[0];
  const float w0 = taylor[0].w;
  for (uint r = 0u; r < 12u; ++r) {
    const float rho = rhos[r];
    precise float a = 0.5 * (rho + 1.0 / rho);
    precise float dn = 0.0;
    precise float power = a;
    for (uint k = 1u; k + 1u < VKS_ARC_TERMS; ++k) {
      dn += norms[k] * power;
      power *= a;
    }
    precise float dw = 0.0;
    power = a;
    for (uint j = 1u; j <= kDegree; ++j) {
      dw += abs(taylor[j].w) * power;
      power *= a;
    }
    if (dn < 0.41421356 * n0 && dw < w0) {
      precise float m = (n0 + dn) / ((w0 - dw) * (w0 - dw));
      precise float bound = 8.0 * m * pow(rho, -2.0 * float(VKS_ARC_N)) / (1.0 - 1.0 / rho);
      if (bound < best) {
        best = bound;
        certified = true;
      }
    }
  }
  return best;
}

#endif
