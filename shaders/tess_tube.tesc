#version 460
// The control shader of tubes: the quad domain, x along the segment, y around the cross-
// section. Along the curve the count n comes from the same bounds as the curves'; a patch
// holds at most params.piece_steps steps (<= max_level), so a segment is drawn as
// P = ceil(n / piece_steps) pieces (instances) of q = ceil(n / P) steps, piece p covering
// steps [p q, min(n, (p+1) q)].
// Around, the profile's R vertices. Inner and outer levels are equal (steps along, R around)
// so the domain's vertices form the regular grid (i / m, j / R); a one-step piece asks for 2
// (an inner level of 1 would become 2 anyway, off the grid) and the evaluation shader folds
// the extra column onto the end.
//
// End rings are exact as for curves: the start point and start tangent of segment k, and at
// its end those of segment k+1 (when the basis is C1 by construction, every basis but
// Bezier), so neighbouring rings coincide bit for bit.
#extension GL_GOOGLE_include_directive : require
#include "tess_common.glsl"

layout(vertices = 4) out;

layout(location = 0) in vec3 v_row[];
layout(location = 1) in uint v_segment[];
layout(location = 2) in uint v_piece[];

layout(location = 0) out vec3 tc_row[];
layout(location = 1) patch out uvec4 tp_info;  // segment, n, first step of this piece, its steps
layout(location = 2) patch out vec3 tp_start;
layout(location = 3) patch out vec3 tp_end;
layout(location = 4) patch out vec3 tp_start_tangent;
layout(location = 5) patch out vec3 tp_end_tangent;
layout(location = 6) patch out uint tp_end_shared;  // 1: tp_end_tangent is the next segment's
layout(location = 7) patch out float tp_speed[VKS_SPEED_BOUND_PIECES];

void main() {
  tc_row[gl_InvocationID] = v_row[gl_InvocationID];
  if (gl_InvocationID != 0) return;

  const uint k = v_segment[0];
  const vec3 g[4] = vec3[4](v_row[0], v_row[1], v_row[2], v_row[3]);
  float speed[VKS_SPEED_BOUND_PIECES];
  const uint n = segment_count(g, speed);
  const uint pieces = segment_pieces(n);
  const uint per_piece = ceil_div(n, pieces);
  const uint first = v_piece[0] * per_piece;
  const uint steps = first < n ? min(per_piece, n - first) : 0u;
  const float along = steps == 0u ? 0.0 : float(max(steps, 2u));
  const float around = steps == 0u ? 0.0 : float(params.profile_count);

  // Outer 0 and 2 are the edges x = 0 and x = 1 (subdivided around), 1 and 3 the edges
  // y = 0 and y = 1 (subdivided along). Zero discards a piece the segment does not need.
  gl_TessLevelOuter[0] = around;
  gl_TessLevelOuter[1] = along;
  gl_TessLevelOuter[2] = around;
  gl_TessLevelOuter[3] = along;
  gl_TessLevelInner[0] = along;
  gl_TessLevelInner[1] = around;
  tp_info = uvec4(k, n, first, steps);
  for (int m = 0; m < VKS_SPEED_BOUND_PIECES; ++m) tp_speed[m] = speed[m];

  vec3 rows[4];
  gather(k, rows);
  tp_start = start_point(rows);
  tp_start_tangent = start_tangent(rows);
  const uint next = next_segment(k);
  if (next != 0xFFFFFFFFu) {
    gather(next, rows);
    tp_end = start_point(rows);
  } else {
    vec3 p, d, dd;
    evaluate(g, 1.0, p, d, dd);
    tp_end = p;
  }
  if (next != 0xFFFFFFFFu && params.shared_end_tangent != 0u) {
    tp_end_tangent = start_tangent(rows);
    tp_end_shared = 1u;
  } else {
    vec3 p, d, dd;
    evaluate(g, 1.0, p, d, dd);
    tp_end_tangent = d;
    tp_end_shared = 0u;
  }
}
