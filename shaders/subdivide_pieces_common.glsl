// Shared by subdivide_pieces_count.comp and subdivide_pieces_emit.comp: a piece from the
// source buffer and the Flatness / ScreenFlatness plan of vks::rational_flatness_plan (the
// count pass and the emit pass compute it with the same code, so they agree bit for bit).
//
// Include after subdivide_common.glsl and rational.glsl.
#ifndef VKSPLINE_SUBDIVIDE_PIECES_COMMON_GLSL
#define VKSPLINE_SUBDIVIDE_PIECES_COMMON_GLSL

Piece load_piece(uint k) {
  Piece piece;
  const uint base = k * (kDegree + 1u);
  for (uint i = 0u; i <= kDegree; ++i) piece.q[i] = source[base + i];
  return piece;
}

// The lines of a piece: uniform over the piece, or, for a rational curve where that is fewer,
// uniform within each of the 8 sub-pieces (their weights lie closer together, so their bounds
// are tighter). in_front: ScreenFlatness found every control point in front.
struct FlatnessPlan {
  uint total;
  bool split;
  bool in_front;
  uint sub[VKS_SPEED_BOUND_PIECES];
};

// x for `piece` in the plan's space; false where the screen measure does not exist.
bool plan_measure(Piece piece, bool screen, float tolerance, out float x) {
  if (screen) {
    const mat4 vp = params.screen_view_projection;
    return piece_screen_measure(piece, vp, vec2(params.half_width, params.half_height),
                                params.min_w, tolerance, params.rational != 0u, x);
  }
  x = piece_flatness_measure(piece, tolerance);
  return true;
}

FlatnessPlan flatness_plan(Piece piece) {
  FlatnessPlan plan;
  plan.split = false;
  plan.in_front = true;
  bool screen = kMode == VKS_SUBDIVIDE_SCREEN_FLATNESS;
  float tolerance = params.tolerance;
  float x;
  if (screen && !plan_measure(piece, true, tolerance, x)) {
    screen = false;
    plan.in_front = false;
    tolerance = params.fallback_tolerance;
  }
  if (!screen) plan_measure(piece, false, tolerance, x);
  plan.total = count_of(x);
  for (uint m = 0u; m < VKS_SPEED_BOUND_PIECES; ++m) plan.sub[m] = 0u;
  if (params.rational == 0u) return plan;
  uint sum = 0u;
  for (uint m = 0u; m < VKS_SPEED_BOUND_PIECES; ++m) {
    float xm;
    if (!plan_measure(piece_sub(piece, m), screen, tolerance, xm)) return plan;
    const uint c = count_of(xm);
    if (c == VKS_SCAN_SATURATED) return plan;
    plan.sub[m] = c;
    sum = sum + c < sum ? VKS_SCAN_SATURATED : sum + c;  // saturating
  }
  if (sum < plan.total) {
    plan.split = true;
    plan.total = sum;
  }
  return plan;
}

// u of line i's start (i < plan.total): i / total, or (m + j / sub[m]) / 8.
float flatness_break(FlatnessPlan plan, uint i) {
  if (!plan.split) {
    precise float u = float(i) / float(plan.total);
    return u;
  }
  uint first = 0u;
  for (uint m = 0u; m < VKS_SPEED_BOUND_PIECES; ++m) {
    if (i < first + plan.sub[m] || m + 1u == VKS_SPEED_BOUND_PIECES) {
      precise float u = (float(m) + float(i - first) / float(plan.sub[m])) * kBoundPieceWidth;
      return u;
    }
    first += plan.sub[m];
  }
  return 1.0;
}

// flatness_break laid out for the emit loop, as table_break is for max_length_break
// (subdivide_common.glsl): a piece keeps its plan's split flag, total and sub-piece counts,
// and a vertex forms the sub-pieces' first lines (the same uint sums flatness_break walks),
// then both u and a select, eight compares, one division.
struct BreakPlan {
  bool split;
  uint total;
  uint sub[VKS_SPEED_BOUND_PIECES];
};

BreakPlan break_plan(FlatnessPlan plan) {
  BreakPlan t;
  t.split = plan.split;
  t.total = plan.total;
  for (uint m = 0u; m < VKS_SPEED_BOUND_PIECES; ++m) t.sub[m] = plan.sub[m];
  return t;
}

// flatness_break(plan, i) for i < plan.total, from the piece's BreakPlan.
float plan_break(BreakPlan t, uint i) {
  precise float uniform_u = float(i) / float(t.total);
  uint first[VKS_SPEED_BOUND_PIECES + 1];  // first[m] = sub[0] + ... + sub[m - 1]
  first[0] = 0u;
  for (uint m = 0u; m < VKS_SPEED_BOUND_PIECES; ++m) first[m + 1u] = first[m] + t.sub[m];
  // The first m with i < first[m] + sub[m] = first[m + 1], else the last sub-piece.
  const uint last = VKS_SPEED_BOUND_PIECES - 1u;
  float m = float(last);
  uint base = first[last];
  uint sub = t.sub[last];
  for (int k = int(last) - 1; k >= 0; --k) {
    const bool hit = i < first[k + 1];
    m = hit ? float(k) : m;
    base = hit ? first[k] : base;
    sub = hit ? t.sub[k] : sub;
  }
  precise float split_u = (m + float(i - base) / float(sub)) * kBoundPieceWidth;
  return t.split ? split_u : uniform_u;
}

#endif
