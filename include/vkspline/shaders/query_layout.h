// std430 layouts the geometry-query passes share with the host (C++ and GLSL, like
// spline_layout.h): the points an even-spacing pass writes, which the frame pass reads.
// Each query's own bindings and push constants live in its own header beside this one.
#ifndef VKSPLINE_QUERY_LAYOUT_H
#define VKSPLINE_QUERY_LAYOUT_H

#include "glsl_types.h"

#ifdef __cplusplus
namespace vks::gpu::layout {
using namespace vks::glsl;  // uint, vec4 as GLSL names them
#endif

// One point of an even spacing (gpu::ArcLength::resample), 32 bytes: point `index` along the
// curve, at arc length s (float32 here; the host knows index * spacing in double), on piece
// `segment` at its own parameter u, position relative to the curve's origin.
struct GpuSpacedPoint {
  uint segment;
  float u;
  float s;
  uint index;
  float position[3];
  uint pad0;
};

#ifdef __cplusplus
}  // namespace vks::gpu::layout
#endif

#endif
