#version 460
// Frames, pass 1: the curve at every sample. C, C', C'', C''' of piece `segment` at u
// (piece_derivatives.glsl); the unit tangent (C' / |C'|, or C'' / |C''| where C' vanishes),
// curvature and torsion, whether the Frenet frame is defined (frenet_defined in
// core/curve_frames.hpp: |C' x C''| > eps |C'| max(|C''|, |C'|^2 / length)) and its normal.
//
// Reads:  pieces[] vec4, samples[] GpuSpacedPoint (i < count; sample `count` of a closed
//         curve is its start: piece 0, u = 0, s = length)
// Writes: frames[i] for i < total (s, position, tangent, curvature, torsion, frenet, normal)
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#define VKS_UNROLL_LOOPS
#include "spline_layout.h"
#include "query_layout.h"
#include "frames_layout.h"

layout(local_size_x = VKS_WORKGROUP_SIZE) in;
layout(constant_id = VKS_SPEC_DEGREE) const uint kDegree = 3u;

#include "bounds.glsl"
#include "rational.glsl"
#include "piece_derivatives.glsl"
#include "frames_common.glsl"

layout(std430, set = 0, binding = VKS_FRAMES_BINDING_PIECES) readonly buffer Pieces { vec4 pieces[]; };
layout(std430, set = 0, binding = VKS_FRAMES_BINDING_SAMPLES) readonly buffer Samples {
  GpuSpacedPoint samples[];
};
layout(std430, set = 0, binding = VKS_FRAMES_BINDING_FRAMES) writeonly buffer Frames { GpuFrame frames[]; };
layout(std430, set = 0, binding = VKS_FRAMES_BINDING_MAPS) writeonly buffer Maps { GpuFrameMap maps[]; };
layout(push_constant) uniform Push { FramesPush pc; };

void main() {
  const uint i = pc.first + gl_GlobalInvocationID.x;
  if (i >= pc.total) return;
  uint segment = 0u;
  float u = 0.0;
  float s = pc.arc_length;
  if (i < pc.count) {
    // A bad sample (the samples buffer is the caller's) reads its nearest piece, never
    // outside the pieces buffer; the host checks host-side samples itself.
    segment = min(samples[i].segment, pc.piece_count - 1u);
    const float su = samples[i].u;
    u = su >= 0.0 ? min(su, 1.0) : 0.0;
    s = samples[i].s;
  }
  Piece piece;
  const uint base = segment * (kDegree + 1u);
  [[unroll]] for (uint j = 0u; j <= kDegree; ++j) piece.q[j] = pieces[base + j];
  const PieceDerivatives d = piece_derivatives(piece, u);

  const float speed = length(d.d[1]);
  const float bend = length(d.d[2]);
  vec3 t = vec3(1.0, 0.0, 0.0);
  if (speed > 0.0) {
    t = d.d[1] / speed;
  } else if (bend > 0.0) {
    t = d.d[2] / bend;
  }
  const vec3 c = cross(d.d[1], d.d[2]);
  const float cc = dot(c, c);
  float curvature = 0.0;
  float torsion = 0.0;
  if (cc > 0.0 && speed > 0.0) {
    curvature = sqrt(cc) / (speed * speed * speed);
    torsion = dot(c, d.d[3]) / cc;
  }
  const bool frenet =
      length(c) > pc.zero_curvature * speed * max(bend, speed * speed / pc.arc_length);

  if (!frenet) torsion = 0.0;  // rounding over rounding there (as on the CPU)
  GpuFrame f;
  f.s = s;
  f.position[0] = d.d[0].x;
  f.position[1] = d.d[0].y;
  f.position[2] = d.d[0].z;
  f.tangent[0] = t.x;
  f.tangent[1] = t.y;
  f.tangent[2] = t.z;
  f.curvature = curvature;
  const vec3 n = frenet ? perpendicular_unit(d.d[2], t, vec3(0.0)) : vec3(0.0);
  f.normal[0] = n.x;
  f.normal[1] = n.y;
  f.normal[2] = n.z;
  f.torsion = torsion;
  f.binormal[0] = 0.0;
  f.binormal[1] = 0.0;
  f.binormal[2] = 0.0;
  f.frenet = frenet ? 1u : 0u;
  frames[i] = f;
}
