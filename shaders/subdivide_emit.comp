#version 460
// Bounded modes, last pass: every vertex at its offset, in the CPU reference's order.
//
// Reads:  params, source[], offsets[S + final] (the exclusive scan of the counts),
//         header.vertex_count / header.total
// Writes: vertices[] of one chunk: vertex chunk_first + j at index j
//
// Each invocation owns a run of consecutive output vertices, not a segment: counts differ by
// orders of magnitude between segments, and a run keeps every invocation's work the same.
// The run's first vertex finds its segment by binary search in the offsets (the largest e
// with offsets[e] <= v); the run then walks on, re-gathering when it crosses into the next
// segment. Entry S of an open curve is its final vertex: segment S-1 at u = 1.
#extension GL_GOOGLE_include_directive : require
#include "spline_layout.h"
#include "subdivide_common.glsl"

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
  // Vertices this chunk really holds: the chunk may reach past the end of the output.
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
    const uint mid = hi - (hi - lo) / 2u;  // the upper middle: lo < mid <= hi
    if (offsets[mid] <= v) {
      lo = mid;
    } else {
      hi = mid - 1u;
    }
  }

  // Every bounded count is at least 1, so a run moves to the next entry one vertex at a time.
  uint entry = lo;
  uint first_of_entry = offsets[entry];
  uint next = entry + 1u < entries ? offsets[entry + 1u] : header.total;
  uint segment = min(entry, segments - 1u);
  Geometry g = gather_geometry(segment);
  float s[VKS_SPEED_BOUND_PIECES];
  float total_bound = 0.0;
  if (max_length) {
    speed_bounds(bezier_form(g), s);
    total_bound = speed_bound_total(s);
  }
  for (uint j = j_begin; j < j_end; ++j, ++v) {
    if (v == next) {
      ++entry;
      first_of_entry = next;
      next = entry + 1u < entries ? offsets[entry + 1u] : header.total;
      segment = min(entry, segments - 1u);
      g = gather_geometry(segment);
      if (max_length) {
        speed_bounds(bezier_form(g), s);
        total_bound = speed_bound_total(s);
      }
    }
    const uint i = v - first_of_entry;
    const uint n = next - first_of_entry;
    float u;
    if (entry == segments) {
      u = 1.0;  // the final vertex of an open curve
    } else if (max_length) {
      u = max_length_break(s, total_bound, n, i);
    } else {
      precise float uniform_u = float(i) / float(n);
      u = uniform_u;
    }
    const vec3 p = evaluate_position(g, u);
    vertices[j].segment = segment;
    vertices[j].u = u;
    vertices[j].position[0] = p.x;
    vertices[j].position[1] = p.y;
    vertices[j].position[2] = p.z;
  }
}
