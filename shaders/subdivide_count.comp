#version 460
// Bounded modes, pass 1: the closed-form line count of every segment.
//
// Reads:  params, source[] (the gather source)
// Writes: counts[S + final]   lines of segment k (>= 1), entry S = 1 for an open curve's
//                             final vertex; VKS_SCAN_SATURATED where no count fits
//         header.segments_behind_camera (ScreenFlatness, atomic)
//
// Each count comes from the segment's Bezier form b = C . G (C = Mbez^-1 B from the host):
// MaxLength ceil(S(1) / L) with the piecewise speed bound, Flatness Wang's formula,
// ScreenFlatness the rational bound of core/subdivision.hpp (object-space Flatness with the
// fallback tolerance where a control point is not in front of the camera). No recursion, no
// loop over the curve: the count is one formula per segment.
#extension GL_GOOGLE_include_directive : require
#include "spline_layout.h"
#include "subdivide_common.glsl"

layout(std430, set = 0, binding = VKS_COUNT_BINDING_COUNTS) restrict writeonly buffer Counts {
  uint counts[];
};
layout(std430, set = 0, binding = VKS_COUNT_BINDING_HEADER) restrict buffer Header {
  SubdivideHeader header;
};
layout(push_constant) uniform Push { SubdividePush pc; };

uint segment_count_of(uint k) {
  const Bezier b = bezier_form(gather_geometry(k));
  switch (params.mode) {
    case VKS_SUBDIVIDE_MAX_LENGTH:
      return count_of(max_length_measure(b));
    case VKS_SUBDIVIDE_FLATNESS:
      return count_of(flatness_measure(b, params.tolerance));
    case VKS_SUBDIVIDE_SCREEN_FLATNESS: {
      float x;
      if (screen_measure(b, x)) return count_of(x);
      atomicAdd(header.segments_behind_camera, 1u);
      return count_of(flatness_measure(b, params.fallback_tolerance));
    }
  }
  return VKS_SCAN_SATURATED;  // an unknown mode reaches the host as an overflow
}

void main() {
  load_params();
  const uint begin = pc.first + gl_GlobalInvocationID.x * kRun;
  const uint end = min(begin + kRun, pc.count);
  for (uint k = begin; k < end; ++k) {
    counts[k] = k < params.segment_count ? segment_count_of(k) : params.final_vertex;
  }
}
