// std430 layouts of the closest-point and bounds passes (gpu::ClosestPoints,
// gpu::CurveBounds), shared by C++ and GLSL like spline_layout.h. docs/CLOSEST_POINT.md
// describes the passes and derives their error bounds.
#ifndef VKSPLINE_CLOSEST_POINT_LAYOUT_H
#define VKSPLINE_CLOSEST_POINT_LAYOUT_H

#include "glsl_types.h"

// bounds_pieces.comp: one invocation per piece.
#define VKS_BOUNDS_BINDING_PIECES 0
#define VKS_BOUNDS_BINDING_OUT 1
#define VKS_BOUNDS_BINDING_COUNT 2
// The tight box's root isolation halves u-intervals down to 2^-VKS_BOUNDS_MAX_LEVEL.
#define VKS_BOUNDS_MAX_LEVEL 20
// Intervals one axis's search may pop on the GPU; past it (a derivative of rounding noise) the
// axis takes its hull faces, recorded with u = -1. It keeps an invocation's loops, all axes
// together, far below llvmpipe's 65535 iterations a call (docs/LAVAPIPE.md), past which every
// loop of the 8 lanes it runs together would end silently.
#define VKS_BOUNDS_AXIS_STEPS 2048u

// closest_tree.comp: the implicit tree's leaves (mode 0) or one level of unions (mode 1).
#define VKS_CLOSEST_TREE_BINDING_PIECES 0
#define VKS_CLOSEST_TREE_BINDING_TREE 1
#define VKS_CLOSEST_TREE_BINDING_COUNT 2

// closest_query.comp: one invocation per query point.
#define VKS_CLOSEST_BINDING_PIECES 0
#define VKS_CLOSEST_BINDING_TREE 1
#define VKS_CLOSEST_BINDING_QUERIES 2
#define VKS_CLOSEST_BINDING_RESULTS 3
#define VKS_CLOSEST_BINDING_STATE 4  // resumption: the saved searches, one a slot
#define VKS_CLOSEST_BINDING_SLOTS \
  5  // [0] slots left unfinished by the pass, [1 + s] slot s's query
#define VKS_CLOSEST_BINDING_COUNT 6
// The u-intervals of a segment are halved down to 2^-VKS_CLOSEST_MAX_LEVEL. One query takes
// at most the step budget of loop iterations a pass (tree nodes, blocks and candidates of the
// brute force, intervals); what is pending when it runs out is saved and resumed by the next
// pass (mode 1), or counts into the certified bound if no pass follows. The budget is the
// specialization constant VKS_SPEC_CLOSEST_BUDGET, chosen per device: on a CPU device
// VKS_CLOSEST_STEP_BUDGET, lavapipe's: gallivm ends every loop of a shader, silently, once the
// 8 lanes of a subgroup together have run 65535 loop iterations (LP_MAX_TGSI_LOOP_ITERATIONS,
// one counter shared by all loops), and 8 x 7680 = 61440 leaves the rest for loops the
// compiler does not unroll; elsewhere VKS_CLOSEST_STEP_BUDGET_GPU (no such limit is known on
// real GPUs: it only bounds one pass's longest invocation). The brute force tests the leaves
// in blocks of VKS_CLOSEST_BRUTE_BLOCK (unrolled), one iteration a block.
#define VKS_CLOSEST_MAX_LEVEL 22
#define VKS_CLOSEST_INTERVAL_STACK (VKS_CLOSEST_MAX_LEVEL + 2)
#define VKS_CLOSEST_STEP_BUDGET 7680
#define VKS_CLOSEST_STEP_BUDGET_GPU 1048576
#define VKS_SPEC_CLOSEST_BUDGET 2
#define VKS_CLOSEST_BRUTE_BLOCK 32
// Node stack: the tree has at most 2^VKS_CLOSEST_MAX_TREE_DEPTH leaves, one pending sibling
// a level.
#define VKS_CLOSEST_MAX_TREE_DEPTH 30
#define VKS_CLOSEST_NODE_STACK (VKS_CLOSEST_MAX_TREE_DEPTH + 2)

// A saved search (32-bit words; floats as their bits), one a slot: the header, then the node
// stack (nodes, their lower bounds), then the interval stack of the segment in progress
// (a, level, lower bound). Header: phase (0 not started: the slot's first pass starts over
// from the query's best so far; 1 saved; 2 finished), the node stack's height (the brute
// force: the next block), the brute force's candidates left in the block before, the segment
// in progress (0xffffffff none), the interval stack's height, the least lower bound of what
// was not refined (rounding-limited), 2 unused.
#define VKS_CLOSEST_STATE_HEADER 8
#define VKS_CLOSEST_STATE_NODES VKS_CLOSEST_STATE_HEADER
#define VKS_CLOSEST_STATE_INTERVALS (VKS_CLOSEST_STATE_NODES + 2 * VKS_CLOSEST_NODE_STACK)
#define VKS_CLOSEST_STATE_WORDS (VKS_CLOSEST_STATE_INTERVALS + 3 * VKS_CLOSEST_INTERVAL_STACK)

// GpuClosestResult::status.
#define VKS_CLOSEST_CERTIFIED 0  // certified == the tolerance
#define VKS_CLOSEST_ROUNDING \
  1  // above it only where float rounding (or level 22) stopped the halving
#define VKS_CLOSEST_UNFINISHED 2  // work was still pending when the passes ran out

#ifdef __cplusplus
namespace vks::gpu::layout {
using namespace vks::glsl;  // uint, vec4 as GLSL names them
#endif

// A tree node: the box [lo.xyz, hi.xyz] (w unused), relative to the curve's origin. An
// empty node has lo = +3e38, hi = -3e38. Node i (1-based heap order) has children 2i, 2i + 1;
// leaf k (segment k) is node leaf_first + k, leaf_first a power of two.
struct GpuBoxNode {
  vec4 lo;
  vec4 hi;
};

struct ClosestTreePush {
  uint mode;        // 0: leaves [leaf_first, 2 leaf_first); 1: nodes [first, first + count)
  uint first;       // mode 1: the first node of the level
  uint count;       // mode 1: nodes in the level
  uint leaf_first;  // leaves: the number of leaf slots (a power of two)
  uint segment_count;
  uint pad0;
  uint pad1;
  uint pad2;
};

struct ClosestQueryPush {
  uint query_count;
  uint leaf_first;
  uint segment_count;
  uint use_tree;    // 0: every segment in turn, each leaf box tested (the brute force)
  float tolerance;  // absolute, in the curve's units
  uint mode;        // 0: query i = invocation i, from scratch; 1: the slots (query_count of them)
  uint step_limit;  // caps the step budget a pass (tests); 0: the specialization constant's
  uint pad0;
};

// One query point's answer, 48 bytes: the nearest point `point` (relative to the origin) on
// segment `segment` at u, its float distance, and the bound `certified` >= distance - the
// true minimum over the GPU's pieces (the tolerance, or more where the halving ran out).
struct GpuClosestResult {
  uint segment;
  float u;
  float distance;
  float certified;
  float point[3];
  uint segments_examined;  // segments whose u-intervals were searched (all passes)
  uint status;             // VKS_CLOSEST_CERTIFIED, _ROUNDING or _UNFINISHED
  uint passes;             // dispatches that worked on the query
  uint pad0;
  uint pad1;
};

struct BoundsPush {
  uint piece_count;
  uint pad0;
  uint pad1;
  uint pad2;
};

// One piece's boxes, 72 bytes, relative to the origin: tight (from the roots of dC/du) and
// hull (the Cartesian control points), and the u of each tight face (where it was reached).
struct GpuSegmentBounds {
  float tight_lo[3];
  float tight_hi[3];
  float hull_lo[3];
  float hull_hi[3];
  float tight_lo_u[3];
  float tight_hi_u[3];
};

#ifdef __cplusplus
}  // namespace vks::gpu::layout
#endif

#endif
