#version 460
// The control shader of tessellated curves: one patch per segment (per piece of a segment),
// isolines. Chooses the segment's count n from its own four rows of G (MaxLength, Flatness or
// ScreenFlatness: shared/bounds.glsl, the bounds of the compute path) and reaches any n with
// several isolines: L = ceil(n / max_level) lines (gl_TessLevelOuter[0]) of
// m = ceil(n / L) steps (gl_TessLevelOuter[1]); vertex (line l, step j) is i = min(l m + j, n),
// so the patch yields exactly the vertices i = 0..n (the few with l m + j > n repeat i = n).
// A segment of more lines than a patch may hold (params.piece_lines: max_level on a GPU, a
// few on lavapipe, whose tessellator slows down sharply with the patch size) is drawn as
// several instances (pieces) of piece_lines lines; the count pass sized instanceCount, and
// the pieces a segment does not need are culled.
//
// Also hands the evaluation shader the segment's exact end points: its start
// [0 0 0 1].B.G_k and, as its end, the next segment's start computed the same way from the
// next segment's rows, so neighbours share their end point bit for bit.
#extension GL_GOOGLE_include_directive : require
#include "tess_common.glsl"

layout(vertices = 4) out;

layout(location = 0) in vec3 v_row[];
layout(location = 1) in uint v_segment[];
layout(location = 2) in uint v_piece[];

layout(location = 0) out vec3 tc_row[];
layout(location = 1) patch out uvec4 tp_info;  // segment, n, first line of this piece, steps m
layout(location = 2) patch out uint tp_lines;  // lines in this piece
layout(location = 3) patch out vec3 tp_start;
layout(location = 4) patch out vec3 tp_end;
layout(location = 5) patch out float tp_speed[VKS_SPEED_BOUND_PIECES];

void main() {
  tc_row[gl_InvocationID] = v_row[gl_InvocationID];
  if (gl_InvocationID != 0) return;  // one invocation decides for the patch

  const uint k = v_segment[0];
  const vec3 g[4] = vec3[4](v_row[0], v_row[1], v_row[2], v_row[3]);
  float speed[VKS_SPEED_BOUND_PIECES];
  const uint n = segment_count(g, speed);
  const uint lines = curve_lines(n);
  const uint steps = ceil_div(n, lines);
  const uint first_line = v_piece[0] * params.piece_lines;
  const uint piece_lines = first_line < lines ? min(params.piece_lines, lines - first_line) : 0u;

  // An outer level of 0 discards the patch: a piece this segment does not need.
  gl_TessLevelOuter[0] = float(piece_lines);
  gl_TessLevelOuter[1] = float(steps);
  tp_info = uvec4(k, n, first_line, steps);
  tp_lines = piece_lines;
  for (int m = 0; m < VKS_SPEED_BOUND_PIECES; ++m) tp_speed[m] = speed[m];

  vec3 rows[4];
  gather(k, rows);
  tp_start = start_point(rows);
  const uint next = next_segment(k);
  if (next != 0xFFFFFFFFu) {
    gather(next, rows);
    tp_end = start_point(rows);
  } else {  // an open curve's last point: no neighbour to meet
    vec3 p, d, dd;
    evaluate(g, 1.0, p, d, dd);
    tp_end = p;
  }
}
