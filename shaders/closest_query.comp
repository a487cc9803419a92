#version 460
// The nearest point of a curve's pieces to each query point (gpu::ClosestPoints): one
// invocation per query. The tree (closest_tree.comp) is walked depth first with a fixed
// stack, the nearer child first; a node is skipped when its lower bound (the distance to its
// box, less the rounding slack) is >= best - tolerance, so nothing in it can be nearer than
// best - tolerance. Each leaf's segment is searched by branch and bound over u-intervals
// [a, a + 2^-l] (dyadic, exact in float): the interval's sub-piece (piece_restrict) gives the
// lower bound from its Cartesian box less its slack, the piece evaluated at the interval's
// midpoint (piece_evaluate, as the evaluator) the candidate; the nearer half first. An
// interval at level VKS_CLOSEST_MAX_LEVEL, or one left when VKS_CLOSEST_MAX_STEPS ran out, is
// not refined: its lower bound enters `certified` instead. docs/CLOSEST_POINT.md derives the
// bounds.
//
// Reads:  pieces[], tree[], queries[] (vec4: xyz relative to the origin)
// Writes: results[] GpuClosestResult, one per query, in order
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#define VKS_UNROLL_LOOPS
#include "spline_layout.h"
#include "closest_point_layout.h"

layout(local_size_x = VKS_WORKGROUP_SIZE) in;
layout(constant_id = VKS_SPEC_DEGREE) const uint kDegree = 3u;

#include "bounds.glsl"
#include "rational.glsl"
#include "closest_point.glsl"

layout(std430, set = 0, binding = VKS_CLOSEST_BINDING_PIECES) restrict readonly buffer Pieces {
  vec4 pieces[];
};
layout(std430, set = 0, binding = VKS_CLOSEST_BINDING_TREE) restrict readonly buffer Tree {
  GpuBoxNode tree[];
};
layout(std430, set = 0, binding = VKS_CLOSEST_BINDING_QUERIES) restrict readonly buffer Queries {
  vec4 queries[];
};
layout(std430, set = 0, binding = VKS_CLOSEST_BINDING_RESULTS) restrict writeonly buffer Results {
  GpuClosestResult results[];
};
layout(push_constant) uniform Push { ClosestQueryPush pc; };

float g_best;
uint g_segment;
float g_u;
vec3 g_point;
float g_floor;  // the least lower bound of what was not refined

void consider(Piece piece, uint segment, float u, vec3 q) {
  vec3 p;
  vec3 d;
  piece_evaluate(piece, u, p, d);
  const float dist = length(p - q);
  if (dist < g_best) {
    g_best = dist;
    g_segment = segment;
    g_u = u;
    g_point = p;
  }
}

// The second-order bound of core/closest_point.cpp on a sub-piece over its own v in [0, 1]:
// f = |C - q|^2 >= f(1/2) - |f'(1/2)| / 2 - M2 / 8, M2 = 2 (R1^2 + (|C(1/2) - q| + R1 / 2) R2),
// less 16u of those terms (their float rounding), then the slack as for a box.
float taylor_lower_bound(Piece sub, vec3 q, float slack) {
  const RationalMeasure m = piece_measure(sub);
  vec3 c;
  vec3 dc;
  piece_evaluate(sub, 0.5, c, dc);
  const vec3 r = c - q;
  const float dist = length(r);
  const float f = dist * dist;
  const float df = 0.5 * abs(2.0 * dot(r, dc));
  const float m2 = 0.25 * (m.r1 * m.r1 + (dist + 0.5 * m.r1) * m.r2);
  const float low = (f - df - m2) - 16.0 * kUnitRoundoff * (f + df + m2);
  const float lb = low > 0.0 ? sqrt(low) : 0.0;
  const float mag = max(abs(c.x), max(abs(c.y), abs(c.z))) + max(abs(q.x), max(abs(q.y), abs(q.z)));
  return lb - 2.0 * slack - 8.0 * kUnitRoundoff * mag;
}

void search_segment(uint segment, vec3 q, float tolerance) {
  Piece piece;
  const uint base = segment * (kDegree + 1u);
  for (uint j = 0u; j <= kDegree; ++j) piece.q[j] = pieces[base + j];
  const float slack = piece_slack(piece);
  consider(piece, segment, 0.0, q);
  consider(piece, segment, 1.0, q);
  float stack_a[VKS_CLOSEST_INTERVAL_STACK];
  uint stack_level[VKS_CLOSEST_INTERVAL_STACK];
  float stack_lower[VKS_CLOSEST_INTERVAL_STACK];
  uint top = 0u;
  stack_a[0] = 0.0;
  stack_level[0] = 0u;
  stack_lower[0] = -kEmptyBox;
  top = 1u;
  for (uint step = 0u; step < VKS_CLOSEST_MAX_STEPS; ++step) {
    if (top == 0u) break;
    --top;
    const float a = stack_a[top];
    const uint level = stack_level[top];
    const float lower = stack_lower[top];
    if (lower >= g_best - tolerance) continue;
    const float w = exp2(-float(level));
    const float b = a + w;
    consider(piece, segment, a + 0.5 * w, q);
    if (level >= VKS_CLOSEST_MAX_LEVEL) {
      g_floor = min(g_floor, lower);
      continue;
    }
    const Piece sub = piece_restrict(piece, a, b);
    const Piece halves[2] = {piece_half(sub, false), piece_half(sub, true)};
    float lowers[2];
    for (uint side = 0u; side < 2u; ++side) {
      vec3 lo;
      vec3 hi;
      piece_hull(halves[side], lo, hi);
      lowers[side] = box_lower_bound(q, lo, hi, slack);
      if (lowers[side] < g_best - tolerance) {
        lowers[side] = max(lowers[side], taylor_lower_bound(halves[side], q, slack));
      }
    }
    // Push the farther half first so that the nearer comes off first.
    const uint first = lowers[0] <= lowers[1] ? 1u : 0u;
    for (uint k = 0u; k < 2u; ++k) {
      const uint side = k == 0u ? first : 1u - first;
      if (lowers[side] >= g_best - tolerance) continue;
      if (top >= VKS_CLOSEST_INTERVAL_STACK) {
        g_floor = min(g_floor, lowers[side]);
        continue;
      }
      stack_a[top] = a + 0.5 * w * float(side);
      stack_level[top] = level + 1u;
      stack_lower[top] = lowers[side];
      ++top;
    }
  }
  // Whatever the step limit left is not refined: it bounds the answer instead.
  for (uint k = 0u; k < VKS_CLOSEST_INTERVAL_STACK; ++k) {
    if (k < top && stack_lower[k] < g_best - tolerance) g_floor = min(g_floor, stack_lower[k]);
  }
}

float node_lower_bound(uint node, vec3 q) {
  return box_lower_bound(q, tree[node].lo.xyz, tree[node].hi.xyz, 0.0);
}

void main() {
  const uint index = gl_GlobalInvocationID.x;
  if (index >= pc.query_count) return;
  const float tolerance = pc.tolerance;  // loaded once (evaluate.comp says why)
  const uint leaf_first = pc.leaf_first;
  const uint segment_count = pc.segment_count;
  const vec3 q = queries[index].xyz;
  g_best = kEmptyBox;
  g_segment = 0u;
  g_u = 0.0;
  g_point = vec3(0.0);
  g_floor = kEmptyBox;
  uint examined = 0u;

  if (pc.use_tree == 0u) {
    for (uint k = 0u; k < segment_count; ++k) {
      if (node_lower_bound(leaf_first + k, q) >= g_best - tolerance) continue;
      search_segment(k, q, tolerance);
      ++examined;
    }
  } else {
    uint stack[VKS_CLOSEST_NODE_STACK];
    float lowers[VKS_CLOSEST_NODE_STACK];
    stack[0] = 1u;
    lowers[0] = node_lower_bound(1u, q);
    uint top = 1u;
    // Each node is pushed at most once: 2 leaf_first - 1 pops at most.
    for (uint guard = 0u; guard < 2u * leaf_first; ++guard) {
      if (top == 0u) break;
      --top;
      const uint node = stack[top];
      if (lowers[top] >= g_best - tolerance) continue;
      if (node >= leaf_first) {
        search_segment(node - leaf_first, q, tolerance);
        ++examined;
        continue;
      }
      const float l0 = node_lower_bound(2u * node, q);
      const float l1 = node_lower_bound(2u * node + 1u, q);
      const bool left_nearer = l0 <= l1;
      const uint far_node = left_nearer ? 2u * node + 1u : 2u * node;
      const float far_lower = left_nearer ? l1 : l0;
      const uint near_node = left_nearer ? 2u * node : 2u * node + 1u;
      const float near_lower = left_nearer ? l0 : l1;
      if (far_lower < g_best - tolerance && top < VKS_CLOSEST_NODE_STACK) {
        stack[top] = far_node;
        lowers[top] = far_lower;
        ++top;
      }
      if (near_lower < g_best - tolerance && top < VKS_CLOSEST_NODE_STACK) {
        stack[top] = near_node;
        lowers[top] = near_lower;
        ++top;
      }
    }
  }

  GpuClosestResult r;
  r.segment = g_segment;
  r.u = g_u;
  r.distance = g_best;
  r.certified = max(tolerance, g_best - g_floor);
  r.point[0] = g_point.x;
  r.point[1] = g_point.y;
  r.point[2] = g_point.z;
  r.segments_examined = examined;
  results[index] = r;
}
