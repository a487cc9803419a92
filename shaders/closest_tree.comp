#version 460
// The implicit tree of gpu::ClosestPoints over a curve's pieces, in curve order: mode 0
// writes the leaves, node leaf_first + k = the hull box of piece k (its Cartesian control
// points) grown by the piece's rounding slack (closest_point.glsl), empty past the last
// piece; mode 1 writes one level, node i = the union of nodes 2i and 2i + 1. The host runs
// mode 0, then mode 1 level by level up to the root (node 1), a barrier between.
//
// Reads:  pieces[] vec4 Q_kj at k (p + 1) + j;  tree[] (mode 1: the level below)
// Writes: tree[]   GpuBoxNode
#extension GL_GOOGLE_include_directive : require
#include "spline_layout.h"
#include "closest_point_layout.h"

layout(local_size_x = VKS_WORKGROUP_SIZE) in;
layout(constant_id = VKS_SPEC_DEGREE) const uint kDegree = 3u;

#include "bounds.glsl"
#include "rational.glsl"
#include "closest_point.glsl"

layout(std430, set = 0, binding = VKS_CLOSEST_TREE_BINDING_PIECES) restrict readonly buffer Pieces {
  vec4 pieces[];
};
layout(std430, set = 0, binding = VKS_CLOSEST_TREE_BINDING_TREE) restrict buffer Tree {
  GpuBoxNode tree[];
};
layout(push_constant) uniform Push { ClosestTreePush pc; };

void main() {
  const uint i = gl_GlobalInvocationID.x;
  if (pc.mode == 0u) {
    if (i >= pc.leaf_first) return;
    GpuBoxNode node;
    if (i < pc.segment_count) {
      Piece piece;
      const uint base = i * (kDegree + 1u);
      for (uint j = 0u; j <= kDegree; ++j) piece.q[j] = pieces[base + j];
      vec3 lo;
      vec3 hi;
      piece_hull(piece, lo, hi);
      float x;
      const float slack = piece_slack(piece, x);
      node.lo = vec4(lo - slack, 0.0);
      node.hi = vec4(hi + slack, 0.0);
    } else {
      node.lo = vec4(kEmptyBox);
      node.hi = vec4(-kEmptyBox);
    }
    tree[pc.leaf_first + i] = node;
    return;
  }
  if (i >= pc.count) return;
  const uint n = pc.first + i;
  GpuBoxNode node;
  node.lo = min(tree[2u * n].lo, tree[2u * n + 1u].lo);
  node.hi = max(tree[2u * n].hi, tree[2u * n + 1u].hi);
  tree[n] = node;
}
