// Shared by the subdivide_*.comp shaders that read the curve: the parameter block, the
// gather source, a segment's geometry and Bezier form, and the position p(u). The closed-form
// counts and MaxLength's break points come from shaders/shared/bounds.glsl (one definition
// for the subdivider and the tessellator).
//
// Every quantity that decides a count, a split or a break point is `precise`: no fused
// multiply-add, no reassociation, each + - * rounded once as written. That is what the
// running error analysis of tests/gpu/subdivider_test.cpp (the ambiguity policy of
// docs/SUBDIVISION.md) assumes. Positions are not: they follow evaluate.comp, whose bound
// (docs/GPU_ERROR_BOUND.md) holds with or without contraction.
//
// The includer defines nothing before this file but the #extension and spline_layout.h, and
// calls load_params() first thing in main.

#include "bounds.glsl"
#include "uniform_cubic.glsl"

layout(local_size_x = VKS_WORKGROUP_SIZE) in;
layout(constant_id = VKS_SPEC_ITEMS_PER_INVOCATION) const uint kRun = VKS_ITEMS_PER_INVOCATION;

layout(std430, set = 0, binding = VKS_SUBDIVIDE_BINDING_PARAMS) restrict readonly buffer Params {
  SubdivideParams params;
};
layout(std430, set = 0, binding = VKS_SUBDIVIDE_BINDING_SOURCE) restrict readonly buffer Source {
  vec4 source[];
};

// The parameters every item reads, copied once per invocation (load_params() first thing in
// main): read from the storage buffer inside the loops, each use is a load per lane, which
// on lavapipe cost more than the arithmetic (measured 3x on the emit pass).
vec4 g_basis_rows[4];
vec4 g_bezier_rows[4];
uvec4 g_gather_offsets;
uint g_gather_stride;
uint g_source_count;

void load_params() {
  for (int i = 0; i < 4; ++i) {
    g_basis_rows[i] = params.basis_rows[i];
    g_bezier_rows[i] = params.bezier_rows[i];
  }
  g_gather_offsets = params.gather_offsets;
  g_gather_stride = params.gather_stride;
  g_source_count = params.source_count;
}

struct Geometry {
  vec3 g0, g1, g2, g3;
};

// (base + offset) mod n. The index never reaches 2n for a valid curve (a closed curve wraps
// once at its end), so a subtraction replaces the integer modulo, which lavapipe computes
// lane by lane; the modulo stays as the fallback for anything else.
vec3 gather_row(uint base, uint offset) {
  uint index = base + offset;
  if (index >= g_source_count) index -= g_source_count;
  if (index >= g_source_count) index %= g_source_count;
  return source[index].xyz;
}

Geometry gather_geometry(uint segment) {
  const uint base = g_gather_stride * segment;
  Geometry g;
  g.g0 = gather_row(base, g_gather_offsets.x);
  g.g1 = gather_row(base, g_gather_offsets.y);
  g.g2 = gather_row(base, g_gather_offsets.z);
  g.g3 = gather_row(base, g_gather_offsets.w);
  return g;
}

// p(u) exactly as evaluate.comp computes it (uniform_cubic.glsl), so the evaluator's error
// bound applies.
vec3 evaluate_position(Geometry g, float u) {
  const vec4 w = cubic_weights(g_basis_rows[0], g_basis_rows[1], g_basis_rows[2], g_basis_rows[3], u);
  return cubic_combine(w, g.g0, g.g1, g.g2, g.g3);
}

vec3 bezier_point(vec4 c, Geometry g) {
  precise vec3 b = c.x * g.g0 + c.y * g.g1 + c.z * g.g2 + c.w * g.g3;
  return b;
}

Bezier bezier_form(Geometry g) {
  Bezier b;
  b.b0 = bezier_point(g_bezier_rows[0], g);
  b.b1 = bezier_point(g_bezier_rows[1], g);
  b.b2 = bezier_point(g_bezier_rows[2], g);
  b.b3 = bezier_point(g_bezier_rows[3], g);
  return b;
}

// ceil(x) as a count of at least 1; VKS_SCAN_SATURATED for what no count holds (NaN, inf,
// 2^32 and more), which saturates the scan's total and so reaches the host as an error.
uint count_of(float x) {
  return x < 4294967040.0 ? max(1u, uint(ceil(x))) : VKS_SCAN_SATURATED;
}

// --- The measures of the bounded modes with this call's parameters (bounds.glsl has the
// arithmetic, shared with the tessellator so both choose the same counts) ---

float max_length_measure(Bezier b) {
  float s[VKS_SPEED_BOUND_PIECES];
  speed_bounds(b, s);
  return max_length_measure(s, params.line_length);
}

bool screen_measure(Bezier b, out float x) {
  const mat4 vp = mat4(params.view_projection[0], params.view_projection[1],
                       params.view_projection[2], params.view_projection[3]);
  return screen_measure(b, vp, vec2(params.half_width, params.half_height), params.min_w,
                        params.tolerance, x);
}
