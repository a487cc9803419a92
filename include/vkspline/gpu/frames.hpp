// Frames along a resident curve on the GPU (shaders/frames_*.comp): the rotation-minimizing
// frame (RMF) and the Frenet frame (with its zero-curvature fallback), with curvature and
// torsion, at given samples (segment, u, s): for example gpu::ArcLength's even spacing,
// GpuSpacedPoint[count]. The CPU reference is vks::curve_frames (core/curve_frames.hpp): the
// same definitions, options and zero-curvature rule; docs/FRAMES.md derives the bound on the
// angle between the two frames.
//
// The RMF is a prefix product: the double-reflection step (Wang, Juttler, Zheng, Liu, ACM TOG
// 27(1), 2008) from sample i - 1 to i is a rotation R_i that depends only on the curve, so
// N_i = R_i ... R_1 N_0, computed by a multi-level parallel scan (like the engine's uint
// scan: one dispatch a level and a barrier, no forward-progress assumption) of scan elements
// "rotate by R" (a unit quaternion, renormalized at each composition) or "set the normal to
// n" (the first frame; for the Frenet method every sample where the Frenet frame is defined).
#pragma once

#include <vulkan/vulkan.h>

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "vkspline/core/curve_frames.hpp"
#include "vkspline/core/vec.hpp"
#include "vkspline/gpu/buffer.hpp"
#include "vkspline/gpu/curve_source.hpp"
#include "vkspline/shaders/frames_layout.h"
#include "vkspline/shaders/query_layout.h"
#include "vkspline/shaders/spline_layout.h"

namespace vks::gpu {

class ComputePipeline;
class Context;

// One frame, float32, position relative to the source's origin (world = origin + position,
// in double): s, position, tangent, normal, binormal, curvature, torsion, frenet (64 bytes).
using GpuFrame = layout::GpuFrame;
using GpuSpacedPoint = layout::GpuSpacedPoint;

// The frames of one call: a device-local buffer of GpuFrame[count] that the caller may read
// from compute shaders (made visible by the call's final wait), and its origin. Move-only.
class FrameBuffer {
 public:
  VkBuffer buffer() const { return frames_.get(); }
  std::uint64_t count() const { return count_; }
  const Vec3& origin() const { return origin_; }
  // Copies the frames back (read_device_buffer: a readback buffer of count * 64 bytes, one
  // submission and wait). Throws VulkanError.
  std::vector<GpuFrame> read() const;

 private:
  friend class Framer;
  Context* context_ = nullptr;
  Buffer frames_;
  std::uint64_t count_ = 0;
  Vec3 origin_{0.0};
};

// Owns the frame pipelines. Calls block until their GPU work is done. Not thread-safe (one
// call at a time per Context).
class Framer {
 public:
  // Builds the step, finish and scan pipelines (frames_eval.comp is built on first use per
  // degree). Throws VulkanError.
  explicit Framer(Context& context);
  ~Framer();
  Framer(const Framer&) = delete;
  Framer& operator=(const Framer&) = delete;

  // The frames of `source` at samples[0, count) (GpuSpacedPoint: segment, u, s are read; the
  // position is not: the pass evaluates the piece itself), a device buffer the caller made
  // with VK_BUFFER_USAGE_STORAGE_BUFFER_BIT and whose writes it made visible to compute
  // shaders; `length` the curve's arc length (the holonomy's s / length and the Frenet test).
  // Samples must be in order along the curve (the RMF is carried from one to the next), u in
  // [0, 1], segment < source.segment_count() (not checked on the GPU: out-of-range samples
  // read other pieces or nothing). A uniform cubic (!source.is_pieces()) is first converted
  // with ResidentPieces::bezier (a pipeline, a 64-byte-a-segment buffer, one submission and
  // wait). Costs the frames buffer (64 bytes a sample, + 1 on closed curves with the RMF's
  // holonomy distributed), the scan elements (32 bytes a sample, plus 1/256 of that a level),
  // and one submission and wait with 4 + 2 levels dispatches. Throws Error(BadInput) for
  // count 0, a length that is not positive and finite, a zero or non-finite up, a negative
  // zero_curvature, or a source of another context; Error(LimitExceeded) when the buffers
  // would pass maxStorageBufferRange; VulkanError.
  FrameBuffer frames(const CurveSource& source, VkBuffer samples, std::uint64_t count,
                     double length, const CurveFrameOptions& options = {});
  // The same from host samples, uploaded first (upload_device_local: 32 bytes a sample).
  FrameBuffer frames(const CurveSource& source, std::span<const GpuSpacedPoint> samples,
                     double length, const CurveFrameOptions& options = {});

 private:
  const ComputePipeline& eval_pipeline(int degree);
  FrameBuffer run(const CurveSource& source, VkBuffer pieces, int degree, VkBuffer samples,
                  std::uint64_t count, double length, const CurveFrameOptions& options);

  struct Pipelines;
  Context* context_;
  std::unique_ptr<Pipelines> pipelines_;
};

// The (segment, u, s) of host samples as GpuSpacedPoint (position 0, index i): for tests and
// callers that have CPU samples (vks::FrameParameter). u and s are rounded to float32.
std::vector<GpuSpacedPoint> spaced_points(std::span<const FrameParameter> samples);

}  // namespace vks::gpu
