#version 460
// Vertex pulling for the tessellated curves and tubes: vertex 4k + r of a draw is row r of
// segment k's G, gathered from the resident gather source by the basis's gather rule. No
// vertex or index buffer: the control points stay where ResidentCurve uploaded them, and
// the same patch layout (four rows of G) serves every basis, Natural's solved tangents
// included.
//
// Reads: source[], params. Writes: the patch's control point r, its segment and piece.
#extension GL_GOOGLE_include_directive : require
#include "tess_common.glsl"

layout(location = 0) out vec3 v_row;
layout(location = 1) out uint v_segment;
layout(location = 2) out uint v_piece;

void main() {
  const uint segment = uint(gl_VertexIndex) / 4u;
  v_row = gather_row(segment, uint(gl_VertexIndex) % 4u);
  v_segment = segment;
  v_piece = uint(gl_InstanceIndex);  // which max_level-sized piece of a long segment
}
