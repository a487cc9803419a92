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

// arc_length_count.comp / arc_length_emit.comp
#define VKS_ARC_BINDING_PIECES 0   // vec4: the pieces (ResidentPieces)
#define VKS_ARC_BINDING_OFFSETS 1  // uint per piece: panel count (count), first panel (emit)
#define VKS_ARC_BINDING_PANELS 2   // GpuArcPanel (emit)
#define VKS_ARC_BINDING_LENGTHS 3  // vec2 per piece: its length as (hi, lo) (emit)
#define VKS_ARC_BINDING_BOUNDS 4   // float per piece: the sum of its panels' bounds (emit)
#define VKS_ARC_BINDING_COUNT 5

// arc_length_scan.comp: the float-float exclusive scan
#define VKS_ARC_SCAN_BINDING_IN 0       // vec2[count]
#define VKS_ARC_SCAN_BINDING_OFFSETS 1  // vec2 per run (down, when has_offsets)
#define VKS_ARC_SCAN_BINDING_OUT 2      // reduce: vec2 per run; down: vec2[count + 1]
#define VKS_ARC_SCAN_BINDING_COUNT 3

// arc_length_spacing.comp (mode 0 count, 1 emit)
#define VKS_SPACING_BINDING_PIECES 0   // vec4: the pieces
#define VKS_SPACING_BINDING_TABLE 1    // vec2[piece_count + 1]: S_k as (hi, lo)
#define VKS_SPACING_BINDING_FIRST 2    // uint per piece: first panel (the lengths' offsets)
#define VKS_SPACING_BINDING_PANELS 3   // GpuArcPanel
#define VKS_SPACING_BINDING_OFFSETS 4  // uint per piece: point count (count), first (emit)
#define VKS_SPACING_BINDING_POINTS 5   // GpuSpacedPoint (emit)
#define VKS_SPACING_BINDING_COUNT 6

#ifdef __cplusplus
namespace vks::gpu::layout {
using namespace vks::glsl;
#endif

// One accepted panel [a, b] of a piece's u: its Gauss sum, its truncation bound (float), the
// sum of the earlier panels' lengths in its piece (float, in order), and its depth.
struct GpuArcPanel {
  float a;
  float b;
  float sum;  // Q_8 on [a, b] (GLSL reserves .length)
  float bound;
  float prefix;
  uint depth;
  uint certified;  // 1: the disk certificate, 0: the R1 fallback
  uint pad0;
};

struct ArcLengthPush {
  vec4 nodes[VKS_ARC_GAUSS_POINTS / 4];    // x_i ascending, float32
  vec4 weights[VKS_ARC_GAUSS_POINTS / 4];  // w_i, float32
  uint piece_count;
  uint max_depth;
  float tolerance;
  uint mode;  // 0: count the panels, 1: emit them
};

struct ArcScanPush {
  uint count;        // values in
  uint mode;         // 0: reduce runs, 1: down-sweep
  uint has_offsets;  // down: 0 for the top level (one run, offset 0)
  uint pad0;
};

struct SpacingPush {
  vec4 nodes[VKS_ARC_GAUSS_POINTS / 4];
  vec4 weights[VKS_ARC_GAUSS_POINTS / 4];
  uint piece_count;
  uint mode;         // 0: count, 1: emit
  uint open_end;     // 1: an open curve, whose last piece adds the end point
  float spacing_hi;  // D as (hi, lo)
  float spacing_lo;
  uint pad0;
  uint pad1;
  uint pad2;
};

#ifdef __cplusplus
}  // namespace vks::gpu::layout
#endif

#endif
