#version 460
// Even spacing on the GPU (gpu::ArcLength::space): point i (one invocation) at s_i = i D of
// the rule of core/arc_length.hpp. Its piece k: the last with starts[k].first <= i (binary
// search; the host computed the first indices from the double table, so the tie rule is the
// reference's); its arc length past S_k: r = base_k + (i - first_k) D (float); its panel: the
// last of piece k whose prefix <= r (binary search); then Newton on Q[a, x] - (r - prefix),
// safeguarded by bisection in [a, b], stopping at |residual| <= 2^-20 Q_panel + 2^-23 |C'(x)|
// or after VKS_SPACING_MAX_STEPS steps. The end of an open curve is (last piece, u = 1, s = L).
// Writes GpuSpacedPoint: segment = piece, u, s (float of S_k + r), index, position (relative
// to the origin).
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#define VKS_UNROLL_LOOPS
#include "spline_layout.h"
#include "arc_length_layout.h"
#include "query_layout.h"

layout(local_size_x = VKS_WORKGROUP_SIZE) in;
layout(constant_id = VKS_SPEC_DEGREE) const uint kDegree = 3u;

#include "bounds.glsl"
#include "rational.glsl"
#include "arc_length.glsl"

layout(std430, set = 0, binding = VKS_SPACING_BINDING_PIECES) readonly buffer Pieces { vec4 pieces[]; };
layout(std430, set = 0, binding = VKS_SPACING_BINDING_TABLE) readonly buffer Table { vec2 table[]; };
layout(std430, set = 0, binding = VKS_SPACING_BINDING_FIRST) readonly buffer First { uint first_panel[]; };
layout(std430, set = 0, binding = VKS_SPACING_BINDING_PANELS) readonly buffer Panels { GpuArcPanel panels[]; };
layout(std430, set = 0, binding = VKS_SPACING_BINDING_STARTS) readonly buffer Starts { GpuSpacingStart starts[]; };
layout(std430, set = 0, binding = VKS_SPACING_BINDING_POINTS) writeonly buffer Points { GpuSpacedPoint points[]; };
layout(push_constant) uniform Push { SpacingPush pc; };

Piece load_piece_at(uint k) {
  Piece piece;
  const uint base = k * (kDegree + 1u);
  for (uint j = 0u; j <= kDegree; ++j) piece.q[j] = pieces[base + j];
  return piece;
}

void main() {
  const uint i = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * pc.row_width;
  const uint point_count = pc.point_count;
  if (gl_GlobalInvocationID.x >= pc.row_width || i >= point_count) return;
  const uint piece_count = pc.piece_count;
  const uint regular_count = pc.regular_count;
  const float spacing = pc.spacing;
  float nodes[VKS_ARC_N];
  float weights[VKS_ARC_N];
  for (uint j = 0u; j < VKS_ARC_N; ++j) {
    nodes[j] = pc.nodes[j / 4u][j % 4u];
    weights[j] = pc.weights[j / 4u][j % 4u];
  }

  uint k = piece_count - 1u;
  float u = 1.0;
  float s;
  if (i < regular_count) {
    uint lo = 0u;
    uint hi = piece_count;
    while (hi - lo > 1u) {
      const uint mid = (lo + hi) / 2u;
      if (starts[mid].first <= i) lo = mid; else hi = mid;
    }
    k = lo;
    const GpuSpacingStart start = starts[k];
    precise float r = start.base + float(i - start.first) * spacing;
    const vec2 at = table[k];
    s = at.x + (at.y + r);
    uint p_lo = first_panel[k];
    uint p_hi = first_panel[k + 1u];
    while (p_hi - p_lo > 1u) {
      const uint mid = (p_lo + p_hi) / 2u;
      if (panels[mid].prefix <= r) p_lo = mid; else p_hi = mid;
    }
    const GpuArcPanel panel = panels[p_lo];
    // At its first point: the same C', evaluated at the piece's own size (arc_gauss).
    const Piece piece = arc_translate(load_piece_at(k), 0u);
    precise float target = r - panel.prefix;
    float a = panel.a;
    float b = panel.b;
    float x = panel.sum > 0.0 ? panel.a + (panel.b - panel.a) * clamp(target / panel.sum, 0.0, 1.0)
                              : panel.a;
    for (uint step = 0u; step < VKS_SPACING_MAX_STEPS; ++step) {
      precise float g = arc_gauss(piece, panel.a, x, nodes, weights) - target;
      vec3 position;
      vec3 derivative;
      piece_evaluate(piece, x, position, derivative);
      const float d = length(derivative);
      if (abs(g) <= 9.5367431640625e-7 * panel.sum + 1.1920928955078125e-7 * d) break;
      if (g > 0.0) b = x; else a = x;
      float next = d > 0.0 ? x - g / d : a - 1.0;
      if (!(next > a && next < b)) next = 0.5 * (a + b);
      if (next == x) break;
      x = next;
    }
    u = x;
  } else {
    const vec2 at = table[piece_count];
    s = at.x + at.y;
  }
  const Piece piece = load_piece_at(k);
  GpuSpacedPoint point;
  point.segment = k;
  point.u = u;
  point.s = s;
  point.index = i;
  const vec3 position = piece_position(piece, u);
  point.position[0] = position.x;
  point.position[1] = position.y;
  point.position[2] = position.z;
  point.pad0 = 0u;
  points[i] = point;
}
