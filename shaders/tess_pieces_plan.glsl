// The one adapter between the tessellation path and the compute subdivider's bounds for
// pieces (NURBS of degree 1..7, parameterized Catmull-Rom): every count and break point of a
// tess_pieces_* shader comes through the three functions below, which only call the entry
// points of subdivide_pieces_common.glsl (flatness_plan, break_plan, plan_break),
// rational.glsl (piece_speed_bounds) and subdivide_common.glsl (break_table, table_break,
// count_of) with the compute subdivider's own parameter block: no arithmetic of the bounds is
// repeated here, so the tessellator's lines and u are subdivide_pieces_count.comp's and
// subdivide_pieces_emit.comp's bit for bit (everything they decide with is `precise`).
//
// Include after spline_layout.h, the degree's specialization constant kDegree, and (in the
// tessellation stages, with VKS_SUBDIVIDE_NOT_COMPUTE defined) subdivide_common.glsl,
// rational.glsl and subdivide_pieces_common.glsl.
#ifndef VKSPLINE_TESS_PIECES_PLAN_GLSL
#define VKSPLINE_TESS_PIECES_PLAN_GLSL

// Written for VKS_SUBDIVIDE_MODE_COUNT 4: a new mode needs its plan in tess_piece_plan, its u
// in tess_piece_u, and tess_piece_known_mode (docs/CONTRIBUTING.md, "Add an adaptive mode").
#if VKS_SUBDIVIDE_MODE_COUNT != 4
#error "the subdivision modes changed: give the new mode its plan and u in tess_pieces_plan.glsl"
#endif

// What a patch needs to place its vertices: the count and, per mode, the emit pass's plan.
struct TessPiecePlan {
  uint lines;        // n: count_of(...) as the count pass computes it (VKS_SCAN_SATURATED: none)
  BreakTable table;  // MaxLength: break_table of the piece's speed bounds
  BreakPlan plan;    // Flatness, ScreenFlatness: break_plan(flatness_plan(piece))
  bool in_front;     // ScreenFlatness: false where the object-space fallback decided
};

bool tess_piece_known_mode() {
  return kMode == VKS_SUBDIVIDE_MAX_LENGTH || kMode == VKS_SUBDIVIDE_FLATNESS ||
         kMode == VKS_SUBDIVIDE_SCREEN_FLATNESS;
}

// subdivide_pieces_count.comp's piece_count_of and subdivide_pieces_emit.comp's prepare, for
// one piece (an unknown mode: 0 lines, which the count pass flags for the host).
TessPiecePlan tess_piece_plan(Piece piece) {
  TessPiecePlan t;
  t.lines = 0u;
  t.in_front = true;
  for (uint m = 0u; m < VKS_SPEED_BOUND_PIECES; ++m) {
    t.table.piece[m] = 0.0;
    t.plan.sub[m] = 0u;
  }
  t.plan.split = false;
  t.plan.total = 0u;
  if (kMode == VKS_SUBDIVIDE_MAX_LENGTH) {
    float s[VKS_SPEED_BOUND_PIECES];
    piece_speed_bounds(piece, s);
    t.table = break_table(s);
    t.lines = count_of(max_length_measure(s, params.line_length));
  } else if (kMode == VKS_SUBDIVIDE_FLATNESS || kMode == VKS_SUBDIVIDE_SCREEN_FLATNESS) {
    const FlatnessPlan f = flatness_plan(piece);
    t.plan = break_plan(f);
    t.lines = f.total;
    t.in_front = f.in_front;
  }
  return t;
}

uint tess_piece_lines(Piece piece) { return tess_piece_plan(piece).lines; }

// u of vertex i of the piece's n lines: the emit pass's table_break / plan_break for i < n,
// exactly 1 at i >= n (the emit pass's final vertex).
float tess_piece_u(TessPiecePlan t, uint i, uint n) {
  if (i >= n) return 1.0;
  if (kMode == VKS_SUBDIVIDE_MAX_LENGTH) return table_break(t.table, n, i);
  if (kMode == VKS_SUBDIVIDE_FLATNESS || kMode == VKS_SUBDIVIDE_SCREEN_FLATNESS) {
    return plan_break(t.plan, i);
  }
  return unknown_mode_u();
}

// The plan as the patch carries it (control -> evaluation shader): 8 table floats (as bits),
// the split flag, the total, 8 sub-piece counts. With tess_piece_plan, the only code that
// knows the fields of BreakTable and BreakPlan: a change of theirs is adapted here.
#define VKS_TESS_PIECE_PLAN_WORDS (2 * VKS_SPEED_BOUND_PIECES + 2)

void pack_plan(TessPiecePlan t, out uint words[VKS_TESS_PIECE_PLAN_WORDS]) {
  for (uint m = 0u; m < VKS_SPEED_BOUND_PIECES; ++m) {
    words[m] = floatBitsToUint(t.table.piece[m]);
    words[VKS_SPEED_BOUND_PIECES + 2u + m] = t.plan.sub[m];
  }
  words[VKS_SPEED_BOUND_PIECES] = t.plan.split ? 1u : 0u;
  words[VKS_SPEED_BOUND_PIECES + 1u] = t.plan.total;
}

TessPiecePlan unpack_plan(uint words[VKS_TESS_PIECE_PLAN_WORDS], uint lines) {
  TessPiecePlan t;
  for (uint m = 0u; m < VKS_SPEED_BOUND_PIECES; ++m) {
    t.table.piece[m] = uintBitsToFloat(words[m]);
    t.plan.sub[m] = words[VKS_SPEED_BOUND_PIECES + 2u + m];
  }
  t.plan.split = words[VKS_SPEED_BOUND_PIECES] != 0u;
  t.plan.total = words[VKS_SPEED_BOUND_PIECES + 1u];
  t.lines = lines;
  t.in_front = true;
  return t;
}

#endif
