// std430 layouts of the arc-length passes (gpu::ArcLength; shaders/arc_length_*.comp), shared
// by C++ and GLSL like spline_layout.h. docs/ARC_LENGTH.md describes the passes.
#ifndef VKSPLINE_ARC_LENGTH_LAYOUT_H
#define VKSPLINE_ARC_LENGTH_LAYOUT_H

#include "glsl_types.h"

// The GPU's Gauss-Legendre rule has this many points (nodes and weights in the push block).
#define VKS_ARC_GAUSS_POINTS 8
// The deepest bisection of a piece the GPU walks (panels of width 2^-VKS_ARC_MAX_DEPTH).
#define VKS_ARC_MAX_DEPTH 20
// Values one invocation of the float-float scan adds in a row.
#define VKS_ARC_SCAN_RUN 64

// arc_length_panels.comp: one pipeline, five modes (ArcLengthPush::mode), one level of the
// breadth-first bisection per classify/expand pair (docs/ARC_LENGTH.md, "The GPU lengths")
#define VKS_ARC_MODE_ROOTS 0     // per piece: S (the whole piece's sum) and the level-0 item
#define VKS_ARC_MODE_CLASSIFY 1  // per item: decide once (accept: FINAL + bound; split), count
#define VKS_ARC_MODE_EXPAND 2    // per item: copy (FINAL) or write both halves at the scanned count
#define VKS_ARC_MODE_PANELS 3    // per panel: Gauss sum, sums to scan, first panels, tiling check
#define VKS_ARC_MODE_FINISH 4    // per panel: prefix; per piece: table, length, bound
#define VKS_ARC_FLAG_CERTIFIED 1u
#define VKS_ARC_FLAG_FINAL 2u

#define VKS_ARC_BINDING_PIECES 0   // vec4: the pieces (ResidentPieces)
#define VKS_ARC_BINDING_WHOLES 1   // float per piece: S, the piece's own 8-point sum
#define VKS_ARC_BINDING_ITEMS 2    // GpuArcPanel per item of this level (the panels at the end)
#define VKS_ARC_BINDING_COUNTS 3   // uint per item: 1 or 2, then scanned: its first child
#define VKS_ARC_BINDING_NEXT 4     // GpuArcPanel per item of the next level (expand)
#define VKS_ARC_BINDING_OFFSETS 5  // uint[piece_count + 1]: each piece's first panel
#define VKS_ARC_BINDING_SUMS 6     // vec4 per panel: (Q, 0, bound, 0), two float-float values
#define VKS_ARC_BINDING_PREFIX 7   // vec4[panels + 1]: their float-float exclusive scan
#define VKS_ARC_BINDING_TABLE 8    // vec2[piece_count + 1]: S_k as (hi, lo)
#define VKS_ARC_BINDING_LENGTHS 9  // vec2 per piece: its length as (hi, lo)
#define VKS_ARC_BINDING_BOUNDS 10  // float per piece: the sum of its panels' bounds
#define VKS_ARC_BINDING_STATUS 11  // uint: the first piece whose panels do not tile [0, 1]
#define VKS_ARC_BINDING_COUNT 12
#define VKS_ARC_STATUS_OK 0xFFFFFFFFu

// arc_length_scan.comp: the float-float exclusive scan of vec4 = two (hi, lo) values
#define VKS_ARC_SCAN_BINDING_IN 0       // vec4[count]
#define VKS_ARC_SCAN_BINDING_OFFSETS 1  // vec4 per run (down, when has_offsets)
#define VKS_ARC_SCAN_BINDING_OUT 2      // reduce: vec4 per run; down: vec4[count + 1]
#define VKS_ARC_SCAN_BINDING_COUNT 3

// arc_length_spacing.comp: one invocation per point (a 2D dispatch, rows of
// SpacingPush::row_width invocations)
#define VKS_SPACING_BINDING_PIECES 0  // vec4: the pieces
#define VKS_SPACING_BINDING_TABLE 1   // vec2[piece_count + 1]: S_k as (hi, lo)
#define VKS_SPACING_BINDING_FIRST 2   // uint[piece_count + 1]: each piece's first panel
#define VKS_SPACING_BINDING_PANELS 3  // GpuArcPanel
#define VKS_SPACING_BINDING_STARTS 4  // GpuSpacingStart per piece
#define VKS_SPACING_BINDING_POINTS 5  // GpuSpacedPoint[point_count]
#define VKS_SPACING_BINDING_COUNT 6
// Newton steps (bisection-safeguarded) of one point at most.
#define VKS_SPACING_MAX_STEPS 40

#ifdef __cplusplus
namespace vks::gpu::layout {
using namespace vks::glsl;
#endif

// One accepted panel [a, b] = [index, index + 1] 2^-depth of piece `piece`'s u: its Gauss sum,
// its truncation bound (float), the sum of the earlier panels' lengths in its piece (float,
// rounded from the float-float scan), its depth. While the levels are built the same struct is
// an item, with `certified` holding VKS_ARC_FLAG_* bits.
struct GpuArcPanel {
  float a;
  float b;
  float sum;  // Q_8 on [a, b] (GLSL reserves .length)
  float bound;
  float prefix;
  uint depth;
  uint certified;  // 1: the disk certificate, 0: the R1 fallback
  uint piece;
};

struct ArcLengthPush {
  vec4 nodes[VKS_ARC_GAUSS_POINTS / 4];    // x_i ascending, float32
  vec4 weights[VKS_ARC_GAUSS_POINTS / 4];  // w_i, float32
  uint piece_count;
  uint max_depth;
  float tolerance;
  uint mode;   // VKS_ARC_MODE_*
  uint count;  // items of this level (classify, expand), panels (panels, finish)
  uint pad0;
  uint pad1;
  uint pad2;
};

struct ArcScanPush {
  uint count;        // values in
  uint mode;         // 0: reduce runs, 1: down-sweep
  uint has_offsets;  // down: 0 for the top level (one run, offset 0)
  uint pad0;
};

// Piece k's first point index (#{i : i D < S_k}, from the double table on the host) and
// base = first D - S_k (float), the arc length of that point past the piece's start.
struct GpuSpacingStart {
  uint first;
  float base;
};

struct SpacingPush {
  vec4 nodes[VKS_ARC_GAUSS_POINTS / 4];
  vec4 weights[VKS_ARC_GAUSS_POINTS / 4];
  uint piece_count;
  uint point_count;    // every point, the end of an open curve included
  uint regular_count;  // #{i : i D < L}; point_count - 1 for an open curve (the end: s = L)
  uint row_width;      // invocations per row of the 2D dispatch
  float spacing;       // D, float
  uint pad0;
  uint pad1;
  uint pad2;
};

#ifdef __cplusplus
}  // namespace vks::gpu::layout
#endif

#endif
