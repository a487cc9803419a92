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

// closest_tree.comp: the implicit tree's leaves (mode 0) or one level of unions (mode 1).
#define VKS_CLOSEST_TREE_BINDING_PIECES 0
#define VKS_CLOSEST_TREE_BINDING_TREE 1
#define VKS_CLOSEST_TREE_BINDING_COUNT 2

// closest_query.comp: one invocation per query point.
#define VKS_CLOSEST_BINDING_PIECES 0
#define VKS_CLOSEST_BINDING_TREE 1
#define VKS_CLOSEST_BINDING_QUERIES 2
#define VKS_CLOSEST_BINDING_RESULTS 3
#define VKS_CLOSEST_BINDING_COUNT 4
// The u-intervals of a segment are halved down to 2^-VKS_CLOSEST_MAX_LEVEL. One query takes
// at most VKS_CLOSEST_STEP_BUDGET loop iterations in all (tree nodes, blocks of leaves,
// intervals); what is pending when it runs out counts into the certified bound instead of
// being refined. The budget is lavapipe's: gallivm ends every loop of a shader, silently,
// once the 8 lanes of a subgroup together have run 65535 loop iterations
// (LP_MAX_TGSI_LOOP_ITERATIONS, one counter shared by all loops), and 8 x 7680 = 61440 leaves
// the rest for loops the compiler does not unroll. The brute force tests the leaves in
// blocks of VKS_CLOSEST_BRUTE_BLOCK (unrolled), one iteration a block.
#define VKS_CLOSEST_MAX_LEVEL 22
#define VKS_CLOSEST_INTERVAL_STACK (VKS_CLOSEST_MAX_LEVEL + 2)
#define VKS_CLOSEST_STEP_BUDGET 7680
#define VKS_CLOSEST_BRUTE_BLOCK 32
// Node stack: the tree has at most 2^VKS_CLOSEST_MAX_TREE_DEPTH leaves, one pending sibling
// a level.
#define VKS_CLOSEST_MAX_TREE_DEPTH 30
#define VKS_CLOSEST_NODE_STACK (VKS_CLOSEST_MAX_TREE_DEPTH + 2)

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
  uint pad0;
  uint pad1;
  uint pad2;
};

// One query point's answer, 32 bytes: the nearest point `point` (relative to the origin) on
// segment `segment` at u, its float distance, and the bound `certified` >= distance - the
// true minimum over the GPU's pieces (the tolerance, or more where the halving ran out).
struct GpuClosestResult {
  uint segment;
  float u;
  float distance;
  float certified;
  float point[3];
  uint segments_examined;  // segments whose u-intervals were searched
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
