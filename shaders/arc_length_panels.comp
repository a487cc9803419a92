#version 460
// Arc length of pieces: each invocation walks one piece's deterministic bisection (a panel
// is bisected while its bound exceeds tolerance * (b - a) * S, S the whole piece's Gauss sum,
// down to max_depth). Mode 0 counts the accepted panels; mode 1, after an exclusive scan of
// the counts, writes them at the piece's offset, with the piece's float-float length and the
// sum of its bounds. One pipeline serves both modes, so that both walk the same code.
//
// Reads:  pieces[]  vec4: Q_kj at k (p + 1) + j
//         offsets[] mode 1: the first panel of each piece (the scanned counts)
//         bounds[]  mode 1: S of each piece, as mode 0 left it
// Writes: offsets[] mode 0: the panel count of each piece
//         panels[], lengths[], bounds[] (mode 1)
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#define VKS_UNROLL_LOOPS
#include "spline_layout.h"
#include "arc_length_layout.h"

layout(local_size_x = VKS_WORKGROUP_SIZE) in;
layout(constant_id = VKS_SPEC_DEGREE) const uint kDegree = 3u;

#include "bounds.glsl"
#include "rational.glsl"
#include "arc_length.glsl"

layout(std430, set = 0, binding = VKS_ARC_BINDING_PIECES) readonly buffer Pieces { vec4 pieces[]; };
layout(std430, set = 0, binding = VKS_ARC_BINDING_OFFSETS) buffer Offsets { uint offsets[]; };
layout(std430, set = 0, binding = VKS_ARC_BINDING_PANELS) writeonly buffer Panels { GpuArcPanel panels[]; };
layout(std430, set = 0, binding = VKS_ARC_BINDING_LENGTHS) writeonly buffer Lengths { vec2 lengths[]; };
layout(std430, set = 0, binding = VKS_ARC_BINDING_BOUNDS) buffer Bounds { float bounds[]; };
layout(push_constant) uniform Push { ArcLengthPush pc; };

void main() {
  const uint k = gl_GlobalInvocationID.x;
  const uint piece_count = pc.piece_count;
  if (k >= piece_count) return;
  float nodes[VKS_ARC_N];
  float weights[VKS_ARC_N];
  for (uint i = 0u; i < VKS_ARC_N; ++i) {
    nodes[i] = pc.nodes[i / 4u][i % 4u];
    weights[i] = pc.weights[i / 4u][i % 4u];
  }
  const uint max_depth = pc.max_depth;
  const float tolerance = pc.tolerance;
  const bool emit = pc.mode == 1u;

  Piece piece;
  const uint base = k * (kDegree + 1u);
  for (uint i = 0u; i <= kDegree; ++i) piece.q[i] = pieces[base + i];

  // S, the whole piece's sum, decides every bisection: the count pass computes it and leaves
  // it in bounds[k] for the emit pass, so that both passes decide from the same bits even if
  // the compiler compiles the two modes' walks apart (piece_evaluate is not `precise`).
  precise float whole = emit ? bounds[k] : arc_gauss(piece, 0.0, 1.0, nodes, weights);
  const uint first = emit ? offsets[k] : 0u;
  const uint capacity = emit ? offsets[k + 1u] - first : 0xFFFFFFFFu;
  uint count = 0u;
  vec2 total = vec2(0.0);
  precise float bound_sum = 0.0;
  uint depth = 0u;
  uint index = 0u;
  for (;;) {
    const Piece panel = arc_panel(piece, depth, index);
    precise float width = exp2(-float(depth));
    precise float a = float(index) * width;
    precise float b = float(index + 1u) * width;
    bool certified;
    precise float bound = arc_panel_bound(panel, certified);
    precise float allowed = (tolerance * width) * whole;
    if (!(bound <= allowed) && depth < max_depth) {
      ++depth;
      index *= 2u;
      continue;
    }
    if (emit) {
      const float q = arc_gauss(piece, a, b, nodes, weights);
      GpuArcPanel record;
      record.a = a;
      record.b = b;
      record.sum = q;
      record.bound = bound;
      record.prefix = total.x + total.y;
      record.depth = depth;
      record.certified = certified ? 1u : 0u;
      record.pad0 = 0u;
      if (count < capacity) panels[first + count] = record;
      total = ff_add(total, vec2(q, 0.0));
      bound_sum += bound;
    }
    ++count;
    while ((index & 1u) == 1u) {
      index >>= 1u;
      --depth;
    }
    if (depth == 0u) break;
    index += 1u;
  }
  if (emit) {
    lengths[k] = total;
    bounds[k] = bound_sum;
  } else {
    offsets[k] = count;
    bounds[k] = whole;
  }
}
