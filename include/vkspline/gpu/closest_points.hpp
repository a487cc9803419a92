// The nearest point of a resident curve to each of a batch of query points, on the GPU
// (shaders/closest_tree.comp, closest_query.comp): the counterpart of vks::closest_points
// (core/closest_point.hpp), with the pruning by a tree over the segments.
//
// The tree is an implicit complete binary tree over the segments in curve order
// (consecutive segments lie close together, so curve order is a good leaf order, as an LBVH
// without the sort): leaf k is segment k's hull box (its Cartesian control points, grown by
// its rounding slack), inner nodes the unions, built on the GPU level by level. Each query
// walks it depth first, nearer child first, skipping a node whose lower bound is
// >= best - tolerance, and searches each leaf's segment by branch and bound over u.
//
// The guarantee (docs/CLOSEST_POINT.md derives it): with d* the true distance from q to the
// GPU's pieces (the exact curve of their float control points), the reported float distance
// d satisfies d - certified <= d*, and d >= |C(u) - q| - E(u) - eps_d with E the evaluation
// bound at the reported u; against the double curve the pieces' own rounding adds E at the
// true optimum. certified is the tolerance unless something was left unrefined: an interval
// at the finest level, one whose bound is limited by float rounding (then certified exceeds
// the tolerance by at most those rounding terms, a few hundred u of the curve's coordinates),
// or what was still pending when max_passes ran out. A pass gives each query a budget of loop
// iterations (default_step_budget: lavapipe silently ends every loop once the 8 lanes of a
// subgroup have run 65535 iterations together, so the shader stops first); the queries it
// stops are run again by further passes, each resuming its saved search (pending nodes and
// intervals) with the best point so far as the upper bound, until each is certified to the
// tolerance or limited by rounding (`status` says which). Weights spread widely within a
// piece can make certified vacuous.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "vkspline/core/closest_point.hpp"
#include "vkspline/gpu/curve_source.hpp"
#include "vkspline/shaders/closest_point_layout.h"
#include "vkspline/shaders/spline_layout.h"

namespace vks::gpu {

class ComputePipeline;
class Context;

using GpuClosestResult = layout::GpuClosestResult;

struct ClosestPointsOptions {
  // Absolute, in the curve's units, finite and > 0. Below the float resolution of the curve's
  // coordinates the halving runs out and `certified` reports what was reached.
  double tolerance = 1e-4;
  // false: every segment's leaf box is tested in turn (the brute force the benchmark
  // compares the tree with).
  bool use_tree = true;
  // Dispatches at most: the first over every query, each further one over the queries the
  // budget stopped (status VKS_CLOSEST_UNFINISHED), resuming their saved searches. 1: no
  // resumption. >= 1.
  std::uint32_t max_passes = 256;
  // Tests: caps the loop iterations a query takes a pass (0: the device's budget,
  // default_step_budget).
  std::uint32_t step_limit = 0;
};

// The loop iterations a query may take a pass on this device: VKS_CLOSEST_STEP_BUDGET
// (lavapipe's limit, closest_point_layout.h) on a CPU device (VkPhysicalDeviceProperties::
// deviceType CPU), VKS_CLOSEST_STEP_BUDGET_GPU elsewhere (no such limit is known on real GPUs;
// it bounds one pass's longest invocation).
std::uint32_t default_step_budget(const Context& context);

// One answer in world coordinates.
struct GpuClosestPoint {
  // segment, u, point = origin + the float point (in double), distance = |point - q| in
  // double.
  ClosestPoint nearest;
  double certified = 0.0;  // the shader's bound: distance <= true minimum + certified (+ E)
  std::uint32_t segments_examined = 0;
  // VKS_CLOSEST_CERTIFIED (certified is the tolerance), VKS_CLOSEST_ROUNDING (above it only
  // where float rounding stops the halving) or VKS_CLOSEST_UNFINISHED (max_passes ran out).
  std::uint32_t status = VKS_CLOSEST_CERTIFIED;
  std::uint32_t passes = 0;  // dispatches that worked on the query
};

// Owns the pipelines (one pair per degree, built on first use). Calls block until their GPU
// work is done. Not thread-safe: one call at a time per Context.
class ClosestPoints {
 public:
  explicit ClosestPoints(Context& context);
  ~ClosestPoints();
  ClosestPoints(const ClosestPoints&) = delete;
  ClosestPoints& operator=(const ClosestPoints&) = delete;

  // The rows as the shader wrote them (relative to source.origin()) for `queries` in world
  // coordinates: each is made relative to the origin in double, then rounded to float. A
  // uniform cubic is converted to pieces first (ResidentPieces::bezier: a pipeline, 64 bytes
  // a segment and a submission). Costs a tree buffer (64 bytes per leaf slot, the segment
  // count rounded up to a power of two), the queries' upload (16 bytes each, a staging copy
  // and a wait), a results buffer (48 bytes each), one submission (the tree's 1 + log2 levels
  // and the queries' dispatch) and wait, and the readback; then, for the U queries the budget
  // stopped, a state buffer of 576 bytes each (in chunks of maxStorageBufferRange) and a slot
  // list (4 bytes each), one submission, wait and 4-byte readback a further pass (the first
  // starts those searches over from their best point, the rest resume them), and a second
  // readback of the results. Throws Error(BadInput) for a source of another context, a
  // tolerance not finite and > 0, max_passes 0, or a query not finite;
  // Error(LimitExceeded) for more than 2^30 segments or more queries than one dispatch takes
  // (maxComputeWorkGroupCount x 64), or a buffer past maxStorageBufferRange; VulkanError.
  std::vector<GpuClosestResult> find_raw(const CurveSource& source, std::span<const Vec3> queries,
                                         const ClosestPointsOptions& options = {});

  // find_raw in world coordinates.
  std::vector<GpuClosestPoint> find(const CurveSource& source, std::span<const Vec3> queries,
                                    const ClosestPointsOptions& options = {});

 private:
  struct Pipelines;
  Pipelines& pipelines(int degree);
  Context* context_;
  std::array<std::unique_ptr<Pipelines>, VKS_MAX_PIECE_DEGREE + 1> pipelines_;
};

}  // namespace vks::gpu
