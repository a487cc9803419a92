// The GPU interface of the spline passes: buffer layouts, bindings, push constants and
// workgroup sizes, declared once for both C++ (engine/gpu) and GLSL (shaders/*.comp).
//
// Data flow (every buffer below is a std430 storage buffer):
//
//   control points   vec4[n], xyz = point (float32), w = 0. Uploaded once per curve.
//        |
//        |  natural_tangents.comp (Natural only): reads the points, writes
//        v
//   natural source   vec4[2n] = p0, D0, p1, D1, ... (w = 0): the interleaved list that the
//        |           Natural gather rule indexes, exactly like Hermite's p, t, p, t, ...
//        |
//        |  evaluate.comp: reads the gather source (the points, or the natural source),
//        v                 G row r of segment k = source[(stride*k + offsets[r]) mod n]
//   samples          GpuSample[rows]: position and dp/du, 6 tightly packed floats (24 B).
//                    Rows are segment-major: sample j of segment k is row k*N + j at
//                    u = j/N; an open curve adds one last row, segment S-1 at u = 1.
//
// C++ sees the structs with GLM types; GLSL sees them as written. Sizes and offsets are
// checked by static_asserts in engine/gpu/shader_binaries.cpp.
#ifndef VKSPLINE_SPLINE_LAYOUT_H
#define VKSPLINE_SPLINE_LAYOUT_H

#ifdef __cplusplus
#include <cstdint>
#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>
namespace vks::gpu::layout {
using uint = std::uint32_t;
using uvec4 = glm::uvec4;
using vec4 = glm::vec4;
#endif

// Invocations per workgroup of every spline pass (a multiple of lavapipe's 8 lanes and of
// the 32/64 of desktop GPUs).
#define VKS_WORKGROUP_SIZE 64

// evaluate.comp / write_only.comp: each invocation produces a run of this many consecutive
// samples of one segment (specialization constant VKS_SPEC_SAMPLES_PER_INVOCATION; set by
// EvaluatorOptions::samples_per_invocation). On lavapipe the per-invocation overhead
// dominates a one-sample invocation: catmull-rom, 1e5 segments x 128 samples, measured
// 28 / 61 / 77 / 84 / 93 / 97 M points/s for runs of 1 / 4 / 8 / 16 / 32 / 64 (the
// write-only ceiling ~150 from 4 up). 32 keeps most of the gain while a 64-sample segment
// still spreads over two invocations.
#define VKS_SAMPLES_PER_INVOCATION 32
#define VKS_SPEC_SAMPLES_PER_INVOCATION 0

// natural_tangents.comp: each invocation solves the rows of a run of
// VKS_NATURAL_RUN tangents plus VKS_NATURAL_HALF_WINDOW rows on each side (a local
// tridiagonal window, see natural_tangents.comp for why 32 rows make the truncation
// negligible against float rounding). VKS_NATURAL_WINDOW_ROWS is the longest window.
#define VKS_NATURAL_RUN 16
#define VKS_NATURAL_HALF_WINDOW 32
#define VKS_NATURAL_WINDOW_ROWS (2 * VKS_NATURAL_HALF_WINDOW + VKS_NATURAL_RUN)

// Bindings of evaluate.comp and write_only.comp (set 0).
#define VKS_EVALUATE_BINDING_SOURCE 0
#define VKS_EVALUATE_BINDING_SAMPLES 1
#define VKS_EVALUATE_BINDING_COUNT 2

// Bindings of natural_tangents.comp (set 0).
#define VKS_NATURAL_BINDING_POINTS 0
#define VKS_NATURAL_BINDING_SOURCE 1
#define VKS_NATURAL_BINDING_PIVOTS 2
#define VKS_NATURAL_BINDING_COUNT 3

// The reciprocal-pivot tables of natural_tangents.comp: VKS_NATURAL_PIVOT_TABLES rows of
// VKS_NATURAL_WINDOW_ROWS floats. Table t, entry k is 1/m_k, the k-th Thomas pivot of a
// window whose first row has diagonal 2 (t odd: the true open start) or 4 (t even: a
// truncated interior row), for an interior row k (t < 2) or a last row k of diagonal 2,
// the true open end (t >= 2). The pivots depend only on the matrix, never on the data, so
// the host computes them once in double: the shader divides nothing.
#define VKS_NATURAL_PIVOT_TABLES 4
#define VKS_NATURAL_PIVOT_INTERIOR 0
#define VKS_NATURAL_PIVOT_END 2

// One output row: p(u) and dp/du. Plain floats, not vec3: a std430 vec3 would be padded to
// 16 bytes, and the host reads these rows directly.
struct GpuSample {
  float position[3];
  float derivative[3];
};

// Push constants of evaluate.comp and write_only.comp (128 bytes: the guaranteed minimum
// of maxPushConstantsSize). One dispatch covers `invocation_count` runs, starting at run
// `first_run` of segment `first_segment`; it writes rows from 0 of its output buffer.
struct EvaluatePush {
  // B row by row: basis_rows[i][r] multiplies u^(3-i) in the weight of G row r, so the
  // weights are w = ((rows[0] u + rows[1]) u + rows[2]) u + rows[3] (Horner, per lane).
  vec4 basis_rows[4];
  uvec4 gather_offsets;  // gather rule: G row r = source[(stride*k + offsets[r]) mod n]
  uint gather_stride;
  uint source_count;      // n: the length of the gather source
  uint first_segment;     // the chunk's first segment
  uint first_run;         // the run of first_segment where the chunk starts
  uint invocation_count;  // runs in this chunk
  uint samples_per_segment;
  uint runs_per_segment;  // ceil(samples_per_segment / samples per invocation)
  uint final_segment;     // the segment that also gets u = 1 (open curves), else ~0u
  float inv_samples;      // float(1.0 / samples_per_segment), rounded once on the host
  uint pad0;
  uint pad1;
  uint pad2;
};

// Push constants of natural_tangents.comp.
struct NaturalPush {
  uint point_count;
  uint closed;  // 1: periodic (cyclic) system, 0: open with p'' = 0 at both ends
  uint pad0;
  uint pad1;
};

#ifdef __cplusplus
}  // namespace vks::gpu::layout
#endif

#endif
