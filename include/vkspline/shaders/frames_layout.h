// The frame pass (gpu::Framer, shaders/frames_*.comp): buffers, bindings and push constants,
// for C++ and GLSL like spline_layout.h. Include after spline_layout.h and query_layout.h.
//
//   samples   GpuSpacedPoint[count] (query_layout.h): where the frames are wanted
//      |  frames_eval.comp: C, C', C'', C''' of the piece at (segment, u)
//      v
//   frames    GpuFrame[count (+ 1: a closed curve's return to its start)]: position, tangent,
//      |      curvature, torsion, the Frenet normal where defined
//      |  frames_step.comp: the scan element of each sample
//      v
//   maps      GpuFrameMap[the same]: "rotate the carried normal by q" (the double-reflection
//      |      step from the sample before) or "set it to n" (the first frame; Frenet samples)
//      |  frames_scan_blocks.comp / frames_scan_apply.comp: the inclusive prefix composition
//      v
//   maps      prefix i = the normal at sample i (every prefix starts with a "set")
//      |  frames_finish.comp: Gram-Schmidt to the tangent, the holonomy, the binormal
//      v
//   frames    GpuFrame[count]
#ifndef VKSPLINE_FRAMES_LAYOUT_H
#define VKSPLINE_FRAMES_LAYOUT_H

#include "glsl_types.h"

#ifdef __cplusplus
namespace vks::gpu::layout {
using namespace vks::glsl;
#endif

// One frame, 64 bytes. Positions relative to the source's origin.
struct GpuFrame {
  float s;
  float position[3];
  float tangent[3];
  float curvature;
  float normal[3];  // after frames_eval: the Frenet normal where `frenet` is 1
  float torsion;
  float binormal[3];
  uint frenet;  // 1 where the Frenet frame is defined (frenet_defined in core/curve_frames.hpp)
};

// One element of the scan, 32 bytes: with n.w = 0 the rotation by the unit quaternion q
// (xyz vector part, w real part); with n.w = 1 the constant map "normal := n.xyz".
struct GpuFrameMap {
  vec4 q;
  vec4 n;
};

#define VKS_FRAMES_METHOD_RMF 0u
#define VKS_FRAMES_METHOD_FRENET 1u

// Bindings of frames_eval / frames_step / frames_finish (set 0).
#define VKS_FRAMES_BINDING_PIECES 0
#define VKS_FRAMES_BINDING_SAMPLES 1
#define VKS_FRAMES_BINDING_FRAMES 2
#define VKS_FRAMES_BINDING_MAPS 3
#define VKS_FRAMES_BINDING_COUNT 4

struct FramesPush {
  vec4 up;           // xyz: the first normal's `up`, unit (float)
  uint count;        // samples read from the samples buffer
  uint total;        // frames computed: count, + 1 on a closed curve (its return to the start)
  uint first;        // the dispatch's first sample (dispatches split at the group limit)
  uint method;       // VKS_FRAMES_METHOD_*
  float arc_length;  // the curve's arc length (the holonomy's s / length; the Frenet test)
  float zero_curvature;
  uint distribute;   // 1: spread the holonomy (closed curves, RMF)
  uint piece_count;  // a sample's segment is clamped below it, its u to [0, 1] (NaN: 0)
};

// Bindings of frames_scan_blocks / frames_scan_apply (set 0): the same multi-level scan as
// scan_blocks / scan_add (spline_layout.h's ScanPush), of GpuFrameMap under composition.
#define VKS_FRAMES_SCAN_BINDING_DATA 0
#define VKS_FRAMES_SCAN_BINDING_SUMS 1
#define VKS_FRAMES_SCAN_BINDING_COUNT 2
#define VKS_FRAMES_SCAN_ITEMS 4
#define VKS_FRAMES_SCAN_BLOCK (VKS_WORKGROUP_SIZE * VKS_FRAMES_SCAN_ITEMS)

#ifdef __cplusplus
}  // namespace vks::gpu::layout
#endif

#endif
