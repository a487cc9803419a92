#version 460
// Arc-length panels of pieces, breadth-first (gpu::ArcLength): one invocation per piece, item
// or panel, so that no invocation runs a long loop (llvmpipe cuts every shader invocation off
// after 65535 loop iterations in all, docs/ARC_LENGTH.md), and every bisection is decided once,
// by the classify mode, and stored: the expand mode only reads the decision, so the level it
// writes tiles its parent level by construction.
//
//   ROOTS     per piece k: wholes[k] = S (Q_8 on [0, 1]); items[k] = [0, 1] of piece k
//   CLASSIFY  per item: bound <= tolerance (b - a) S or depth = max_depth: accept (FINAL, bound,
//             certified stored in the item), counts = 1; else counts = 2 (split)
//   EXPAND    per item, counts scanned: FINAL copied to next[counts], else both halves
//   PANELS    per panel of the final level: its Gauss sum; sums = (Q, 0, bound, 0); the first
//             panel of each piece into offsets; the tiling check into status (atomicMin piece)
//   FINISH    per panel: prefix = Q-prefix - its piece's first; per piece: table, length, bound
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
layout(std430, set = 0, binding = VKS_ARC_BINDING_WHOLES) buffer Wholes { float wholes[]; };
layout(std430, set = 0, binding = VKS_ARC_BINDING_ITEMS) buffer Items { GpuArcPanel items[]; };
layout(std430, set = 0, binding = VKS_ARC_BINDING_COUNTS) buffer Counts { uint counts[]; };
layout(std430, set = 0, binding = VKS_ARC_BINDING_NEXT) writeonly buffer Next { GpuArcPanel next[]; };
layout(std430, set = 0, binding = VKS_ARC_BINDING_OFFSETS) buffer Offsets { uint offsets[]; };
layout(std430, set = 0, binding = VKS_ARC_BINDING_SUMS) writeonly buffer Sums { vec4 sums[]; };
layout(std430, set = 0, binding = VKS_ARC_BINDING_PREFIX) readonly buffer Prefix { vec4 prefix[]; };
layout(std430, set = 0, binding = VKS_ARC_BINDING_TABLE) writeonly buffer Table { vec2 table[]; };
layout(std430, set = 0, binding = VKS_ARC_BINDING_LENGTHS) writeonly buffer Lengths { vec2 lengths[]; };
layout(std430, set = 0, binding = VKS_ARC_BINDING_BOUNDS) writeonly buffer Bounds { float bounds[]; };
layout(std430, set = 0, binding = VKS_ARC_BINDING_STATUS) buffer Status { uint status[]; };
layout(push_constant) uniform Push { ArcLengthPush pc; };

Piece load_piece(uint k) {
  Piece piece;
  const uint base = k * (kDegree + 1u);
  for (uint i = 0u; i <= kDegree; ++i) piece.q[i] = pieces[base + i];
  return piece;
}

void load_rule(out float nodes[VKS_ARC_N], out float weights[VKS_ARC_N]) {
  for (uint i = 0u; i < VKS_ARC_N; ++i) {
    nodes[i] = pc.nodes[i / 4u][i % 4u];
    weights[i] = pc.weights[i / 4u][i % 4u];
  }
}

// Whether panel j (of `count`) follows its predecessor in the tiling of every piece's [0, 1]:
// the first panel starts piece 0 at 0, a panel continues its predecessor's piece at its b or
// starts the next piece at 0 after a predecessor that ended at 1, and the last ends the last
// piece at 1.
bool tiles(uint j, uint count, uint piece_count, GpuArcPanel panel) {
  bool ok = true;
  if (j == 0u) {
    ok = panel.piece == 0u && panel.a == 0.0;
  } else {
    const GpuArcPanel before = items[j - 1u];
    ok = before.piece == panel.piece ? before.b == panel.a
                                     : (before.piece + 1u == panel.piece && before.b == 1.0 &&
                                        panel.a == 0.0);
  }
  if (j + 1u == count) ok = ok && panel.piece + 1u == piece_count && panel.b == 1.0;
  return ok && panel.a < panel.b;
}

void main() {
  const uint i = gl_GlobalInvocationID.x;
  const uint mode = pc.mode;
  const uint piece_count = pc.piece_count;
  const uint count = pc.count;
  float nodes[VKS_ARC_N];
  float weights[VKS_ARC_N];
  load_rule(nodes, weights);

  if (mode == VKS_ARC_MODE_ROOTS) {
    if (i >= piece_count) return;
    wholes[i] = arc_gauss(arc_translate(load_piece(i), 0u), 0.0, 1.0, nodes, weights);
    GpuArcPanel root;
    root.a = 0.0;
    root.b = 1.0;
    root.sum = 0.0;
    root.bound = 0.0;
    root.prefix = 0.0;
    root.depth = 0u;
    root.certified = 0u;
    root.piece = i;
    items[i] = root;
  } else if (mode == VKS_ARC_MODE_CLASSIFY) {
    if (i >= count) return;
    GpuArcPanel item = items[i];
    if ((item.certified & VKS_ARC_FLAG_FINAL) != 0u) {
      counts[i] = 1u;
      return;
    }
    const uint max_depth = pc.max_depth;
    const float tolerance = pc.tolerance;
    // a = index 2^-depth exactly (dyadic, depth <= VKS_ARC_MAX_DEPTH < 24).
    const uint index = uint(ldexp(item.a, int(item.depth)));
    const Piece panel = arc_panel(load_piece(item.piece), item.depth, index);
    bool certified;
    precise float bound = arc_panel_bound(panel, certified);
    precise float allowed = (tolerance * (item.b - item.a)) * wholes[item.piece];
    if (!(bound <= allowed) && item.depth < max_depth) {
      counts[i] = 2u;
      return;
    }
    item.bound = bound;
    item.certified = VKS_ARC_FLAG_FINAL | (certified ? VKS_ARC_FLAG_CERTIFIED : 0u);
    items[i] = item;
    counts[i] = 1u;
  } else if (mode == VKS_ARC_MODE_EXPAND) {
    if (i >= count) return;
    const GpuArcPanel item = items[i];
    const uint at = counts[i];
    if ((item.certified & VKS_ARC_FLAG_FINAL) != 0u) {
      next[at] = item;
      return;
    }
    precise float mid = 0.5 * (item.a + item.b);  // exact: dyadic
    GpuArcPanel child = item;
    child.depth = item.depth + 1u;
    child.certified = 0u;
    child.b = mid;
    next[at] = child;
    child.a = mid;
    child.b = item.b;
    next[at + 1u] = child;
  } else if (mode == VKS_ARC_MODE_PANELS) {
    if (i >= count) return;
    const GpuArcPanel panel = items[i];
    const float q =
        arc_gauss(arc_translate(load_piece(panel.piece), 0u), panel.a, panel.b, nodes, weights);
    if (!tiles(i, count, piece_count, panel)) atomicMin(status[0], panel.piece);
    sums[i] = vec4(q, 0.0, panel.bound, 0.0);
    if (i == 0u || items[i - 1u].piece != panel.piece) offsets[panel.piece] = i;
    if (i + 1u == count) offsets[piece_count] = count;
    // Only fields no other invocation reads (they read .piece, .a, .b of their predecessor).
    items[i].sum = q;
    items[i].certified = panel.certified & VKS_ARC_FLAG_CERTIFIED;
  } else {  // VKS_ARC_MODE_FINISH
    if (i < count) {
      const GpuArcPanel panel = items[i];
      const vec4 here = prefix[i];
      const vec4 first = prefix[offsets[panel.piece]];
      const vec2 within = ff_add(here.xy, -first.xy);
      items[i].prefix = within.x + within.y;
    }
    if (i <= piece_count) {
      const vec4 at = prefix[offsets[i]];
      table[i] = at.xy;
      if (i < piece_count) {
        const vec4 end = prefix[offsets[i + 1u]];
        lengths[i] = ff_add(end.xy, -at.xy);
        const vec2 b = ff_add(end.zw, -at.zw);
        bounds[i] = b.x + b.y;
      }
    }
  }
}
