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
// (kStepBudget, closest_point_layout.h says why) has run out, or when its bound
// is limited by rounding rather than by its width: the bound without its rounding terms
// would prune it, those terms are at least half the tolerance, so no halving could. docs/CLOSEST_POINT.md
// derives the bounds.
//
// Resumption (mode 1): one invocation per slot, each a query the pass before left with
// pending work (status VKS_CLOSEST_UNFINISHED). A slot's first pass starts the search over
// with the query's best point so far as the upper bound (it prunes more); when the budget
// runs out, the search's stacks (the tree's pending nodes, the segment in progress and its
// pending intervals, the brute force's block and candidates) are saved in the slot's state
// and the next pass continues from them, so no pass repeats another's work.
//
// Reads:  pieces[], tree[], queries[] (vec4: xyz relative to the origin); mode 1: slots[],
//         state[], results[]
// Writes: results[] GpuClosestResult, one per query, in order; mode 1: state[], slots[0]
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#define VKS_UNROLL_LOOPS
#include "spline_layout.h"
#include "closest_point_layout.h"

layout(local_size_x = VKS_WORKGROUP_SIZE) in;
layout(constant_id = VKS_SPEC_DEGREE) const uint kDegree = 3u;
layout(constant_id = VKS_SPEC_CLOSEST_BUDGET) const uint kStepBudget = VKS_CLOSEST_STEP_BUDGET;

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
layout(std430, set = 0, binding = VKS_CLOSEST_BINDING_RESULTS) restrict buffer Results {
  GpuClosestResult results[];
};
layout(std430, set = 0, binding = VKS_CLOSEST_BINDING_STATE) restrict buffer State {
  uint state[];
};
layout(std430, set = 0, binding = VKS_CLOSEST_BINDING_SLOTS) restrict buffer Slots {
  uint slots[];
};
layout(push_constant) uniform Push { ClosestQueryPush pc; };

const uint kNone = 0xffffffffu;

float g_best;
uint g_segment;
float g_u;
vec3 g_point;
float g_floor;  // the least lower bound of what was not refined (rounding, level 22)
uint g_steps;   // loop iterations left this pass
uint g_examined;
// The search's state (saved between passes in mode 1).
uint g_nodes[VKS_CLOSEST_NODE_STACK];  // the tree's pending nodes
float g_node_lower[VKS_CLOSEST_NODE_STACK];
uint g_node_top;  // the brute force: the next block
uint g_mask;      // the brute force: candidates left in the block before g_node_top
uint g_current;   // the segment in progress, or kNone
float g_int_a[VKS_CLOSEST_INTERVAL_STACK];
uint g_int_level[VKS_CLOSEST_INTERVAL_STACK];
float g_int_lower[VKS_CLOSEST_INTERVAL_STACK];
uint g_int_top;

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

// Continues the search of g_current from its interval stack until it is empty or the budget
// runs out (then g_current stays set and the stack holds what is pending).
void search_current(vec3 q, float tolerance) {
  const uint segment = g_current;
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
  while (g_int_top != 0u && g_steps != 0u) {
    --g_steps;
    --g_int_top;
    const float a = g_int_a[g_int_top];
    const uint level = g_int_level[g_int_top];
    const float lower = g_int_lower[g_int_top];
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
      if (g_int_top >= VKS_CLOSEST_INTERVAL_STACK) {
        g_floor = min(g_floor, lowers[side]);
        continue;
      }
      g_int_a[g_int_top] = a + 0.5 * w * float(side);
      g_int_level[g_int_top] = level + 1u;
      g_int_lower[g_int_top] = lowers[side];
      ++g_int_top;
    }
  }
  if (g_int_top == 0u) g_current = kNone;
}

// lower0: the segment's leaf bound, the root interval's.
void search_segment(uint segment, vec3 q, float tolerance, float lower0) {
  g_current = segment;
  g_int_a[0] = 0.0;
  g_int_level[0] = 0u;
  g_int_lower[0] = lower0;
  g_int_top = 1u;
  ++g_examined;
  search_current(q, tolerance);
}

float node_lower_bound(uint node, vec3 q) {
  float noise;
  const float raw = box_distance(q, tree[node].lo.xyz, tree[node].hi.xyz, 0.0, noise);
  return raw - noise;
}

// Every leaf in turn, VKS_CLOSEST_BRUTE_BLOCK a step: the block's candidates as a mask, then
// each candidate still below best - tolerance searched (a step each).
void brute_force(vec3 q, float tolerance, uint leaf_first, uint segment_count) {
  const uint blocks = (segment_count + VKS_CLOSEST_BRUTE_BLOCK - 1u) / VKS_CLOSEST_BRUTE_BLOCK;
  if (g_current != kNone) search_current(q, tolerance);
  while (g_steps != 0u && (g_mask != 0u || g_node_top < blocks)) {
    --g_steps;
    if (g_mask == 0u) {
      const uint block = g_node_top;
      [[unroll]] for (uint j = 0u; j < VKS_CLOSEST_BRUTE_BLOCK; ++j) {
        const uint k = block * VKS_CLOSEST_BRUTE_BLOCK + j;
        if (k < segment_count && node_lower_bound(leaf_first + k, q) < g_best - tolerance) {
          g_mask |= 1u << j;
        }
      }
      ++g_node_top;
      continue;
    }
    const uint j = uint(findLSB(g_mask));
    g_mask &= g_mask - 1u;
    const uint k = (g_node_top - 1u) * VKS_CLOSEST_BRUTE_BLOCK + j;
    const float leaf_lower = node_lower_bound(leaf_first + k, q);
    if (leaf_lower < g_best - tolerance) search_segment(k, q, tolerance, leaf_lower);
  }
}

// The tree depth first, nearer child first.
void walk_tree(vec3 q, float tolerance, uint leaf_first) {
  if (g_current != kNone) search_current(q, tolerance);
  while (g_node_top != 0u && g_steps != 0u) {
    --g_steps;
    --g_node_top;
    const uint node = g_nodes[g_node_top];
    const float lower = g_node_lower[g_node_top];
    if (lower >= g_best - tolerance) continue;
    if (node >= leaf_first) {
      search_segment(node - leaf_first, q, tolerance, lower);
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
      g_nodes[g_node_top] = far_node;
      g_node_lower[g_node_top] = far_lower;
      ++g_node_top;
    }
    if (near_lower < g_best - tolerance) {
      g_nodes[g_node_top] = near_node;
      g_node_lower[g_node_top] = near_lower;
      ++g_node_top;
    }
  }
}

// The least lower bound of what is pending (kEmptyBox if nothing is).
float pending_floor(vec3 q, bool use_tree, uint segment_count) {
  float f = kEmptyBox;
  // The accounting loops are unrolled, so a cut loop could not skip them.
  [[unroll]] for (uint k = 0u; k < VKS_CLOSEST_INTERVAL_STACK; ++k) {
    if (g_current != kNone && k < g_int_top) f = min(f, g_int_lower[k]);
  }
  if (use_tree) {
    [[unroll]] for (uint k = 0u; k < VKS_CLOSEST_NODE_STACK; ++k) {
      if (k < g_node_top) f = min(f, g_node_lower[k]);
    }
  } else if (g_mask != 0u ||
             g_node_top < (segment_count + VKS_CLOSEST_BRUTE_BLOCK - 1u) / VKS_CLOSEST_BRUTE_BLOCK) {
    // Blocks or candidates not looked at: the root's box bounds them.
    f = min(f, node_lower_bound(1u, q));
  }
  return f;
}

void save_state(uint base) {
  state[base + 1u] = g_node_top;
  state[base + 2u] = g_mask;
  state[base + 3u] = g_current;
  state[base + 4u] = g_int_top;
  state[base + 5u] = floatBitsToUint(g_floor);
  [[unroll]] for (uint k = 0u; k < VKS_CLOSEST_NODE_STACK; ++k) {
    state[base + VKS_CLOSEST_STATE_NODES + k] = g_nodes[k];
    state[base + VKS_CLOSEST_STATE_NODES + VKS_CLOSEST_NODE_STACK + k] =
        floatBitsToUint(g_node_lower[k]);
  }
  [[unroll]] for (uint k = 0u; k < VKS_CLOSEST_INTERVAL_STACK; ++k) {
    const uint at = base + VKS_CLOSEST_STATE_INTERVALS + 3u * k;
    state[at] = floatBitsToUint(g_int_a[k]);
    state[at + 1u] = g_int_level[k];
    state[at + 2u] = floatBitsToUint(g_int_lower[k]);
  }
}

void load_state(uint base) {
  g_node_top = state[base + 1u];
  g_mask = state[base + 2u];
  g_current = state[base + 3u];
  g_int_top = state[base + 4u];
  g_floor = uintBitsToFloat(state[base + 5u]);
  [[unroll]] for (uint k = 0u; k < VKS_CLOSEST_NODE_STACK; ++k) {
    g_nodes[k] = state[base + VKS_CLOSEST_STATE_NODES + k];
    g_node_lower[k] = uintBitsToFloat(state[base + VKS_CLOSEST_STATE_NODES + VKS_CLOSEST_NODE_STACK + k]);
  }
  [[unroll]] for (uint k = 0u; k < VKS_CLOSEST_INTERVAL_STACK; ++k) {
    const uint at = base + VKS_CLOSEST_STATE_INTERVALS + 3u * k;
    g_int_a[k] = uintBitsToFloat(state[at]);
    g_int_level[k] = state[at + 1u];
    g_int_lower[k] = uintBitsToFloat(state[at + 2u]);
  }
}

void start_search(vec3 q, bool use_tree) {
  g_floor = kEmptyBox;
  g_current = kNone;
  g_int_top = 0u;
  g_mask = 0u;
  if (use_tree) {
    g_nodes[0] = 1u;
    g_node_lower[0] = node_lower_bound(1u, q);
    g_node_top = 1u;
  } else {
    g_node_top = 0u;  // the next block
  }
}

void main() {
  const uint invocation = gl_GlobalInvocationID.x;
  // Push constants loaded once (evaluate.comp says why).
  const uint count = pc.query_count;
  const float tolerance = pc.tolerance;
  const uint leaf_first = pc.leaf_first;
  const uint segment_count = pc.segment_count;
  const bool use_tree = pc.use_tree != 0u;
  const bool resume = pc.mode != 0u;
  const uint step_limit = pc.step_limit;
  if (invocation >= count) return;
  const uint base = invocation * VKS_CLOSEST_STATE_WORDS;
  uint index = invocation;
  uint passes = 0u;
  uint phase = 0u;
  if (resume) {
    phase = state[base];
    if (phase == 2u) return;
    index = slots[1u + invocation];
  }
  const vec3 q = queries[index].xyz;
  g_steps = step_limit != 0u ? min(step_limit, kStepBudget) : kStepBudget;
  if (resume) {
    // The best point so far is the upper bound.
    const GpuClosestResult before = results[index];
    g_best = before.distance;
    g_segment = before.segment;
    g_u = before.u;
    g_point = vec3(before.point[0], before.point[1], before.point[2]);
    g_examined = before.segments_examined;
    passes = before.passes;
  } else {
    g_best = kEmptyBox;
    g_segment = 0u;
    g_u = 0.0;
    g_point = vec3(0.0);
    g_examined = 0u;
  }
  if (phase == 1u) {
    load_state(base);
  } else {
    start_search(q, use_tree);
  }

  if (use_tree) {
    walk_tree(q, tolerance, leaf_first);
  } else {
    brute_force(q, tolerance, leaf_first, segment_count);
  }

  const float pending = pending_floor(q, use_tree, segment_count);
  GpuClosestResult r;
  r.segment = g_segment;
  r.u = g_u;
  r.distance = g_best;
  r.certified = max(tolerance, g_best - min(g_floor, pending));
  r.point[0] = g_point.x;
  r.point[1] = g_point.y;
  r.point[2] = g_point.z;
  r.segments_examined = g_examined;
  r.status = pending < g_best - tolerance ? VKS_CLOSEST_UNFINISHED
             : g_floor < g_best - tolerance ? VKS_CLOSEST_ROUNDING
                                            : VKS_CLOSEST_CERTIFIED;
  r.passes = passes + 1u;
  r.pad0 = 0u;
  r.pad1 = 0u;
  results[index] = r;
  if (resume) {
    if (r.status == VKS_CLOSEST_UNFINISHED) {
      save_state(base);
      state[base] = 1u;
      atomicAdd(slots[0], 1u);
    } else {
      state[base] = 2u;
    }
  }
}
