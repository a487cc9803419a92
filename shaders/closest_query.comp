#version 460
// The nearest point of a curve's pieces to each query point (gpu::ClosestPoints): one
// invocation per query. The tree (closest_tree.comp) is walked depth first with a fixed
// stack, the nearer child first; a node is skipped when its lower bound (the distance to its
// box, less the rounding of that distance) is >= best - tolerance, so nothing in it can be
// nearer than best - tolerance. Each leaf's segment is searched by branch and bound over
// u-intervals [a, a + 2^-l] (dyadic, exact in float): the lower bound of an interval is the
// distance from q to the Cartesian box of its sub-piece (piece_restrict, then piece_half)
// less the sub-piece's rounding slack, the candidate the piece evaluated at the interval's
// midpoint (piece_evaluate, as the evaluator); the nearer half first. Where the box does not
// prune, the second-order bound of the sub-piece (closest_point.glsl: taylor_lower_bound,
// with its rounding covered) may. An interval is not
// refined but enters `certified` (through g_floor, the least lower bound of what was not
// refined) when it is at level VKS_CLOSEST_MAX_LEVEL, when the budget of loop iterations
// (VKS_CLOSEST_STEP_BUDGET, closest_point_layout.h says why) has run out, or when its bound
// is limited by rounding rather than by its width: the bound without its rounding terms
// would prune it, those terms are at least half the tolerance, so no halving could. docs/CLOSEST_POINT.md
// derives the bounds.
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
uint g_steps;   // loop iterations left (VKS_CLOSEST_STEP_BUDGET)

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

// lower0: the segment's leaf bound, the root interval's (what it contributes if the budget
// runs out before it is looked at).
void search_segment(uint segment, vec3 q, float tolerance, float lower0) {
  Piece piece;
  const uint base = segment * (kDegree + 1u);
  [[unroll]] for (uint j = 0u; j <= kDegree; ++j) piece.q[j] = pieces[base + j];
  float x;
  const float delta = piece_slack(piece, x);
  // The second restriction's v = (b - a) / (1 - a) is within 5u v of itself (division is
  // 2.5 ulp): the sub-piece covers [a, b~] with |b~ - b| <= 5u (b - a), and the points of the
  // gap lie within 5u (b - a) sup |C'| of C(b~). R1 >= sup |C'| (raised by its rounding).
  const float r1 = (piece_measure(piece).r1 + 16.0 * float(kDegree) * kUnitRoundoff * x) * 1.01;
  consider(piece, segment, 0.0, q);
  consider(piece, segment, 1.0, q);
  float stack_a[VKS_CLOSEST_INTERVAL_STACK];
  uint stack_level[VKS_CLOSEST_INTERVAL_STACK];
  float stack_lower[VKS_CLOSEST_INTERVAL_STACK];
  stack_a[0] = 0.0;
  stack_level[0] = 0u;
  stack_lower[0] = lower0;
  uint top = 1u;
  while (top != 0u && g_steps != 0u) {
    --g_steps;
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
    const float slack = delta + 5.0001 * kUnitRoundoff * w * r1;
    const Piece sub = piece_restrict(piece, a, b);
    const Piece halves[2] = {piece_half(sub, false), piece_half(sub, true)};
    float lowers[2];
    bool settled[2];
    [[unroll]] for (uint side = 0u; side < 2u; ++side) {
      vec3 lo;
      vec3 hi;
      piece_hull(halves[side], lo, hi);
      float noise;
      float raw = box_distance(q, lo, hi, slack, noise);
      lowers[side] = raw - noise;
      if (lowers[side] < g_best - tolerance) {
        float taylor_raw;
        lowers[side] =
            max(lowers[side], taylor_lower_bound(halves[side], q, slack, x, taylor_raw));
        raw = max(raw, taylor_raw);
      }
      // Limited by rounding, not by width (the bound without its rounding terms prunes, and
      // those terms are at least half the tolerance): halving cannot prune it, so it is not
      // refined.
      settled[side] = lowers[side] < g_best - tolerance && raw >= g_best - tolerance &&
                      raw - lowers[side] >= 0.5 * tolerance;
      if (settled[side]) g_floor = min(g_floor, lowers[side]);
    }
    // Push the farther half first so that the nearer comes off first.
    const uint first = lowers[0] <= lowers[1] ? 1u : 0u;
    [[unroll]] for (uint k = 0u; k < 2u; ++k) {
      const uint side = k == 0u ? first : 1u - first;
      if (settled[side] || lowers[side] >= g_best - tolerance) continue;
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
  // Whatever the budget left is not refined: it bounds the answer instead.
  [[unroll]] for (uint k = 0u; k < VKS_CLOSEST_INTERVAL_STACK; ++k) {
    if (k < top) g_floor = min(g_floor, stack_lower[k]);
  }
}

float node_lower_bound(uint node, vec3 q) {
  float noise;
  const float raw = box_distance(q, tree[node].lo.xyz, tree[node].hi.xyz, 0.0, noise);
  return raw - noise;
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
  g_steps = VKS_CLOSEST_STEP_BUDGET;
  uint examined = 0u;

  if (pc.use_tree == 0u) {
    // Every leaf in turn, VKS_CLOSEST_BRUTE_BLOCK a step: the block's candidates as a mask,
    // then each candidate still below best - tolerance searched.
    const uint blocks = (segment_count + VKS_CLOSEST_BRUTE_BLOCK - 1u) / VKS_CLOSEST_BRUTE_BLOCK;
    uint block = 0u;
    for (; block < blocks && g_steps != 0u; ++block) {
      --g_steps;
      uint mask = 0u;
      [[unroll]] for (uint j = 0u; j < VKS_CLOSEST_BRUTE_BLOCK; ++j) {
        const uint k = block * VKS_CLOSEST_BRUTE_BLOCK + j;
        if (k < segment_count && node_lower_bound(leaf_first + k, q) < g_best - tolerance) {
          mask |= 1u << j;
        }
      }
      while (mask != 0u && g_steps != 0u) {
        const uint j = uint(findLSB(mask));
        mask &= mask - 1u;
        const uint k = block * VKS_CLOSEST_BRUTE_BLOCK + j;
        const float leaf_lower = node_lower_bound(leaf_first + k, q);
        if (leaf_lower >= g_best - tolerance) continue;
        search_segment(k, q, tolerance, leaf_lower);
        ++examined;
      }
      // The budget ran out inside the block: the rest of it bounds the answer below.
      if (mask != 0u) g_floor = min(g_floor, node_lower_bound(1u, q));
    }
    // Blocks never looked at (the budget ran out): the root's box bounds them.
    if (block < blocks) g_floor = min(g_floor, node_lower_bound(1u, q));
  } else {
    uint stack[VKS_CLOSEST_NODE_STACK];
    float lowers[VKS_CLOSEST_NODE_STACK];
    stack[0] = 1u;
    lowers[0] = node_lower_bound(1u, q);
    uint top = 1u;
    while (top != 0u && g_steps != 0u) {
      --g_steps;
      --top;
      const uint node = stack[top];
      if (lowers[top] >= g_best - tolerance) continue;
      if (node >= leaf_first) {
        search_segment(node - leaf_first, q, tolerance, lowers[top]);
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
      // One pending sibling a level: the stack never overflows (VKS_CLOSEST_NODE_STACK).
      if (far_lower < g_best - tolerance) {
        stack[top] = far_node;
        lowers[top] = far_lower;
        ++top;
      }
      if (near_lower < g_best - tolerance) {
        stack[top] = near_node;
        lowers[top] = near_lower;
        ++top;
      }
    }
    // Nodes the budget left: their boxes bound the answer below.
    [[unroll]] for (uint k = 0u; k < VKS_CLOSEST_NODE_STACK; ++k) {
      if (k < top) g_floor = min(g_floor, lowers[k]);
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
