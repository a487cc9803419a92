// The evaluation shader of tessellated curves: p(u) = [u^3 u^2 u 1].B.G and dp/du at the
// vertex's u, and in capture mode the vertex (segment, u, p, dp/du) at its deterministic slot.
//
// u does not come from gl_TessCoord directly: the tessellator's coordinates are only close
// to l / L and j / m (lavapipe computes them in fixed point), so the shader recovers the
// integers by rounding (exact while the error is below half a step) and uses
// u = i / n (Flatness modes) or the MaxLength break point of i: the same u for the same
// i in every invocation, exact 0 and 1 at the ends, where the position is the control
// shader's exact end point.
#include "tess_common.glsl"

layout(isolines, equal_spacing, ccw) in;

layout(location = 0) in vec3 tc_row[];
layout(location = 1) patch in uvec4 tp_info;
layout(location = 2) patch in uint tp_lines;
layout(location = 3) patch in vec3 tp_start;
layout(location = 4) patch in vec3 tp_end;
layout(location = 5) patch in float tp_speed[VKS_SPEED_BOUND_PIECES];

layout(location = 0) out vec3 te_normal;

layout(std430, set = 0, binding = VKS_TESS_BINDING_SEGMENTS) readonly buffer Segments {
  TessSegment segments[];
};
// This batch's slots only (the descriptor's range): batches never share a range, so their
// draws need no barrier between them.
#ifdef VKS_TESS_CAPTURE
layout(std430, set = 0, binding = VKS_TESS_BINDING_CAPTURE) writeonly buffer Capture {
  TessVertex capture[];
};
#endif

void main() {
  const uint k = tp_info.x;
  const uint n = tp_info.y;
  const uint steps = tp_info.w;
  const uint line = tp_info.z + uint(round(gl_TessCoord.y * float(tp_lines)));
  const uint step = uint(round(gl_TessCoord.x * float(steps)));
  const uint i = min(line * steps + step, n);
  const float u = vertex_u(i, n, tp_speed);

  const vec3 g[4] = vec3[4](tc_row[0], tc_row[1], tc_row[2], tc_row[3]);
  vec3 p, d, dd;
  evaluate(g, u, p, d, dd);
  if (i == 0u) p = tp_start;
  if (i == n) p = tp_end;

  gl_Position = params.view_projection * vec4(p, 1.0);
  te_normal = vec3(0.0);  // lines are drawn unlit

#ifdef VKS_TESS_CAPTURE
  {
    const TessSegment plan = segments[k];
    if (i <= plan.count) {  // never past the segment's slots, even if the counts disagreed
      const uint slot = plan.slot_offset + i;
      capture[slot].segment = plan.count == n ? k : VKS_TESS_MISMATCH;
      capture[slot].u = u;
      capture[slot].position = float[3](p.x, p.y, p.z);
      capture[slot].derivative = float[3](d.x, d.y, d.z);
    }
  }
#endif
}
