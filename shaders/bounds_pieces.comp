#version 460
// The tight and hull boxes of each piece (gpu::CurveBounds): one invocation per piece. The
// hull box is that of the Cartesian control points Q_j.xyz / Q_j.w. The tight box is the
// CPU's method (core/curve_bounds.hpp) in float: per axis the Bernstein coefficients of
// N = X' W - X W' (degree 2p - 1), u-intervals [a, a + 2^-l] taken depth first off a fixed
// stack, each restricted from the whole (two de Casteljau passes); an interval whose
// coefficients keep one sign has its ends as candidates, one at level VKS_BOUNDS_MAX_LEVEL its
// ends and midpoint. Each candidate is evaluated by piece_evaluate (as the evaluator), and
// each face keeps the u that reached it. docs/CLOSEST_POINT.md bounds the error.
//
// Reads:  pieces[] vec4 Q_kj at k (p + 1) + j
// Writes: bounds[] GpuSegmentBounds, one per piece
#extension GL_GOOGLE_include_directive : require
#include "spline_layout.h"
#include "closest_point_layout.h"

layout(local_size_x = VKS_WORKGROUP_SIZE) in;
layout(constant_id = VKS_SPEC_DEGREE) const uint kDegree = 3u;

#include "bounds.glsl"
#include "rational.glsl"
#include "closest_point.glsl"

#define VKS_BOUNDS_COEFFICIENTS (2 * VKS_MAX_PIECE_POINTS)

layout(std430, set = 0, binding = VKS_BOUNDS_BINDING_PIECES) restrict readonly buffer Pieces {
  vec4 pieces[];
};
layout(std430, set = 0, binding = VKS_BOUNDS_BINDING_OUT) restrict writeonly buffer Bounds {
  GpuSegmentBounds bounds[];
};
layout(push_constant) uniform Push { BoundsPush pc; };

float binomial(uint n, uint k) {
  float c = 1.0;
  for (uint i = 1u; i <= VKS_BOUNDS_COEFFICIENTS; ++i) {
    if (i <= k) c = c * float(n - k + i) / float(i);
  }
  return c;
}

// The coefficients of N restricted to [a, b]: two de Casteljau passes, as piece_restrict.
void restrict_coefficients(float c[VKS_BOUNDS_COEFFICIENTS], float a, float b,
                           out float o[VKS_BOUNDS_COEFFICIENTS]) {
  const uint m = 2u * kDegree - 1u;  // the degree
  float right[VKS_BOUNDS_COEFFICIENTS] = c;
  if (a > 0.0) {
    float t[VKS_BOUNDS_COEFFICIENTS] = c;
    const float s = 1.0 - a;
    for (uint r = 1u; r <= m; ++r) {
      for (uint i = 0u; i < m; ++i) {
        if (i + r <= m) t[i] = s * t[i] + a * t[i + 1u];
      }
      right[m - r] = t[m - r];
    }
  }
  o = right;
  if (b >= 1.0) return;
  const float v = (b - a) / (1.0 - a);
  const float sv = 1.0 - v;
  float t[VKS_BOUNDS_COEFFICIENTS] = right;
  for (uint r = 1u; r <= m; ++r) {
    for (uint i = 0u; i < m; ++i) {
      if (i + r <= m) t[i] = sv * t[i] + v * t[i + 1u];
    }
    o[r] = t[0];
  }
}

vec3 g_lo;
vec3 g_hi;
vec3 g_lo_u;
vec3 g_hi_u;

void candidate(Piece piece, uint axis, float u) {
  vec3 p;
  vec3 d;
  piece_evaluate(piece, u, p, d);
  if (p[axis] < g_lo[axis]) {
    g_lo[axis] = p[axis];
    g_lo_u[axis] = u;
  }
  if (p[axis] > g_hi[axis]) {
    g_hi[axis] = p[axis];
    g_hi_u[axis] = u;
  }
}

void main() {
  const uint k = gl_GlobalInvocationID.x;
  if (k >= pc.piece_count) return;
  Piece piece;
  const uint base = k * (kDegree + 1u);
  for (uint j = 0u; j <= kDegree; ++j) piece.q[j] = pieces[base + j];

  vec3 hull_lo;
  vec3 hull_hi;
  piece_hull(piece, hull_lo, hull_hi);

  g_lo = vec3(kEmptyBox);
  g_hi = vec3(-kEmptyBox);
  g_lo_u = vec3(0.0);
  g_hi_u = vec3(0.0);
  const uint p = kDegree;
  const uint m = p - 1u;
  const uint n = 2u * p;  // coefficients
  for (uint axis = 0u; axis < 3u; ++axis) {
    candidate(piece, axis, 0.0);
    candidate(piece, axis, 1.0);
    // A flat hull: the coordinate is constant on the piece; its derivative's float
    // coefficients would be rounding noise, bisected to the deepest level for nothing.
    if (hull_lo[axis] == hull_hi[axis]) continue;
    float c[VKS_BOUNDS_COEFFICIENTS];
    for (uint kk = 0u; kk < VKS_BOUNDS_COEFFICIENTS; ++kk) c[kk] = 0.0;
    for (uint kk = 0u; kk < n; ++kk) {
      float sum = 0.0;
      for (uint i = 0u; i <= m; ++i) {
        if (i <= kk && kk - i <= p) {
          const uint j = kk - i;
          const float dx = float(p) * (piece.q[i + 1u][axis] - piece.q[i][axis]);
          const float dw = float(p) * (piece.q[i + 1u].w - piece.q[i].w);
          sum += binomial(m, i) * binomial(p, j) * (dx * piece.q[j].w - piece.q[j][axis] * dw);
        }
      }
      c[kk] = sum / binomial(m + p, kk);
    }
    float stack_a[VKS_BOUNDS_MAX_LEVEL + 2];
    uint stack_level[VKS_BOUNDS_MAX_LEVEL + 2];
    stack_a[0] = 0.0;
    stack_level[0] = 0u;
    uint top = 1u;
    // Depth first, two pushes a pop: at most MAX_LEVEL + 1 pending; each pop either ends an
    // interval or splits it, and a split never passes the deepest level.
    for (uint step = 0u; step < VKS_BOUNDS_AXIS_STEPS; ++step) {
      if (top == 0u) break;
      --top;
      const float a = stack_a[top];
      const uint level = stack_level[top];
      const float w = exp2(-float(level));
      const float b = a + w;
      float o[VKS_BOUNDS_COEFFICIENTS];
      restrict_coefficients(c, a, b, o);
      bool nonneg = true;
      bool nonpos = true;
      for (uint i = 0u; i < n; ++i) {
        nonneg = nonneg && o[i] >= 0.0;
        nonpos = nonpos && o[i] <= 0.0;
      }
      if (nonneg || nonpos) {
        candidate(piece, axis, a);
        candidate(piece, axis, b);
        continue;
      }
      if (level >= VKS_BOUNDS_MAX_LEVEL) {
        candidate(piece, axis, a);
        candidate(piece, axis, a + 0.5 * w);
        candidate(piece, axis, b);
        continue;
      }
      stack_a[top] = a + 0.5 * w;
      stack_level[top] = level + 1u;
      stack_a[top + 1u] = a;
      stack_level[top + 1u] = level + 1u;
      top += 2u;
    }
    // Intervals left when the steps ran out: the hull's faces (u = -1), which contain the piece.
    if (top != 0u) {
      if (hull_lo[axis] < g_lo[axis]) {
        g_lo[axis] = hull_lo[axis];
        g_lo_u[axis] = -1.0;
      }
      if (hull_hi[axis] > g_hi[axis]) {
        g_hi[axis] = hull_hi[axis];
        g_hi_u[axis] = -1.0;
      }
    }
  }

  GpuSegmentBounds out_bounds;
  for (uint axis = 0u; axis < 3u; ++axis) {
    out_bounds.tight_lo[axis] = g_lo[axis];
    out_bounds.tight_hi[axis] = g_hi[axis];
    out_bounds.hull_lo[axis] = hull_lo[axis];
    out_bounds.hull_hi[axis] = hull_hi[axis];
    out_bounds.tight_lo_u[axis] = g_lo_u[axis];
    out_bounds.tight_hi_u[axis] = g_hi_u[axis];
  }
  bounds[k] = out_bounds;
}
