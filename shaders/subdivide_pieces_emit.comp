#version 460
// Bounded modes over pieces, last pass: every vertex at its offset (subdivide_emit.comp's
// contract and search, with pieces in place of the gather source). u is MaxLength's break
// S^-1(i S(1) / n) on the pieces' speed bounds or the flatness plan's break; C(u) as evaluate_pieces.comp
// computes it, so the evaluator's error bound applies to every vertex.
#extension GL_GOOGLE_include_directive : require
#include "spline_layout.h"

layout(constant_id = VKS_SPEC_DEGREE) const uint kDegree = 3u;

#include "subdivide_common.glsl"
#include "rational.glsl"
#include "subdivide_pieces_common.glsl"

layout(std430, set = 0, binding = VKS_EMIT_BINDING_OFFSETS) restrict readonly buffer Offsets {
  uint offsets[];
};
layout(std430, set = 0, binding = VKS_EMIT_BINDING_HEADER) restrict readonly buffer Header {
  SubdivideHeader header;
};
layout(std430, set = 0, binding = VKS_EMIT_BINDING_VERTICES) restrict writeonly buffer Vertices {
  GpuVertex vertices[];
};
layout(push_constant) uniform Push { SubdividePush pc; };

void main() {
  load_params();
  const uint present = header.vertex_count - min(pc.chunk_first, header.vertex_count);
  const uint limit = min(pc.chunk_count, present);
  const uint j_begin = pc.first + gl_GlobalInvocationID.x * kRun;
  if (j_begin >= limit) return;
  const uint j_end = min(j_begin + kRun, limit);
  const uint segments = params.segment_count;
  const uint entries = segments + params.final_vertex;
  const bool max_length = params.mode == VKS_SUBDIVIDE_MAX_LENGTH;

  uint v = pc.chunk_first + j_begin;
  uint lo = 0u;
  uint hi = entries - 1u;
  while (lo < hi) {
    const uint mid = hi - (hi - lo) / 2u;
    if (offsets[mid] <= v) {
      lo = mid;
    } else {
      hi = mid - 1u;
    }
  }

  uint entry = lo;
  uint first_of_entry = offsets[entry];
  uint next = entry + 1u < entries ? offsets[entry + 1u] : header.total;
  uint segment = min(entry, segments - 1u);
  Piece piece = load_piece(segment);
  float s[VKS_SPEED_BOUND_PIECES];
  float total_bound = 0.0;
  FlatnessPlan plan;
  if (max_length) {
    piece_speed_bounds(piece, s);
    total_bound = speed_bound_total(s);
  } else if (entry < segments) {
    plan = flatness_plan(piece);
  }
  for (uint j = j_begin; j < j_end; ++j, ++v) {
    if (v == next) {
      ++entry;
      first_of_entry = next;
      next = entry + 1u < entries ? offsets[entry + 1u] : header.total;
      segment = min(entry, segments - 1u);
      piece = load_piece(segment);
      if (max_length) {
        piece_speed_bounds(piece, s);
        total_bound = speed_bound_total(s);
      } else if (entry < segments) {
        plan = flatness_plan(piece);
      }
    }
    const uint i = v - first_of_entry;
    const uint n = next - first_of_entry;
    float u;
    if (entry == segments) {
      u = 1.0;
    } else if (max_length) {
      u = max_length_break(s, total_bound, n, i);
    } else {
      u = flatness_break(plan, i);  // plan.total == n: the count pass computed the same plan
    }
    const vec3 p = piece_position(piece, u);
    vertices[j].segment = segment;
    vertices[j].u = u;
    vertices[j].position[0] = p.x;
    vertices[j].position[1] = p.y;
    vertices[j].position[2] = p.z;
  }
}
