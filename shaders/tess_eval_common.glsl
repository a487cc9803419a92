// What both evaluation shaders (tess_curve_eval.glsl, tess_tube_eval.glsl) read alike: the
// patch the control shader wrote (G's four rows and the header tp_info), the count pass's
// plan of each segment, and in capture mode the capture buffer, whose record type the
// includer names first as VKS_TESS_CAPTURE_RECORD. The includer declares its domain and its
// own patch inputs (locations 2 on), which differ between curves and tubes.
#ifndef VKSPLINE_TESS_EVAL_COMMON_GLSL
#define VKSPLINE_TESS_EVAL_COMMON_GLSL

#include "tess_common.glsl"

layout(location = 0) in vec3 tc_row[];
// x: the segment k, y: its count n, z: this piece's first line (curves) or step (tubes),
// w: the steps along a line (curves) or along this piece (tubes).
layout(location = 1) patch in uvec4 tp_info;

layout(location = 0) out vec3 te_normal;

layout(std430, set = 0, binding = VKS_TESS_BINDING_SEGMENTS) readonly buffer Segments {
  TessSegment segments[];
};
// This batch's slots only (the descriptor's range): batches never share a range, so their
// draws need no barrier between them.
#ifdef VKS_TESS_CAPTURE
layout(std430, set = 0, binding = VKS_TESS_BINDING_CAPTURE) writeonly buffer Capture {
  VKS_TESS_CAPTURE_RECORD capture[];
};

// Vertex i of segment k, whose count this patch took as n: its capture slot and the segment
// its record names (k, or VKS_TESS_MISMATCH where n differs from the count pass's). False past
// the segment's slots, which are never written, even if the counts disagreed.
bool capture_slot(uint k, uint n, uint i, out uint slot, out uint segment) {
  const TessSegment plan = segments[k];
  slot = plan.slot_offset + i;
  segment = plan.count == n ? k : VKS_TESS_MISMATCH;
  return i <= plan.count;
}
#endif

// p(u), dp/du and d2p/du2 of the patch's G.
void evaluate_patch(float u, out vec3 p, out vec3 d, out vec3 dd) {
  const vec3 g[4] = vec3[4](tc_row[0], tc_row[1], tc_row[2], tc_row[3]);
  evaluate(g, u, p, d, dd);
}

#endif
