// The tight and hull boxes of a resident curve's segments and of the whole curve on the GPU
// (shaders/bounds_pieces.comp), the counterpart of vks::curve_bounds (core/curve_bounds.hpp),
// whose method it runs in float. docs/CLOSEST_POINT.md derives the error bound:
// each tight face is a value of the curve at the face's u (GpuSegmentBounds::tight_*_u),
// evaluated by piece_evaluate, so it is within the evaluation bound E(u) of the curve there,
// and falls short of the true face by at most E + eps_N / W_min^2 (a root missed where float
// rounding of the derivative's coefficients, eps_N, hid a sign change).
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "vkspline/core/curve_bounds.hpp"
#include "vkspline/gpu/curve_source.hpp"
#include "vkspline/shaders/closest_point_layout.h"
#include "vkspline/shaders/spline_layout.h"

namespace vks::gpu {

class ComputePipeline;
class Context;

using GpuSegmentBounds = layout::GpuSegmentBounds;

// Owns the bounds pipelines (one per degree, built on first use). Calls block until their
// GPU work is done. Not thread-safe: one call at a time per Context.
class BoundsPass {
 public:
  explicit BoundsPass(Context& context);
  ~BoundsPass();
  BoundsPass(const BoundsPass&) = delete;
  BoundsPass& operator=(const BoundsPass&) = delete;

  // Every segment's boxes as the shader wrote them: float, relative to source.origin(), with
  // the u of each tight face. A uniform cubic is first converted to pieces
  // (ResidentPieces::bezier: a pipeline, a pieces buffer of 64 bytes a segment and a
  // submission); then costs an output buffer of 72 bytes a segment, one submission and wait
  // and a readback of it. Throws Error(BadInput) for a source of another context,
  // Error(LimitExceeded) past one dispatch (maxComputeWorkGroupCount x 64 segments) or
  // maxStorageBufferRange, and VulkanError.
  std::vector<GpuSegmentBounds> segment_bounds(const CurveSource& source);

  // The same in world coordinates (origin added in double) as the core's CurveBounds: per
  // segment tight and hull boxes and their unions.
  CurveBounds bounds(const CurveSource& source);

 private:
  const ComputePipeline& pipeline(int degree);
  Context* context_;
  std::array<std::unique_ptr<ComputePipeline>, VKS_MAX_PIECE_DEGREE + 1> pipelines_;
};

}  // namespace vks::gpu
