// The bounded modes (MaxLength, Flatness, ScreenFlatness) of one gpu::Subdivider call:
// count -> scan -> finish, then the emit pass over any range of the output. What the passes
// read and write is in spline_layout.h ("Adaptive subdivision"). Internal to engine/gpu.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "gpu/pipeline.hpp"
#include "gpu/scan.hpp"
#include "gpu/subdivision/plan.hpp"
#include "vkspline/gpu/buffer.hpp"

namespace vks::gpu {

class Context;
class GatherSource;
class SubdivisionPipelines;

class BoundedRun {
 public:
  // The run's buffers; `capacity`: the vertices its output holds (VKS_SCAN_SATURATED when
  // the output is streamed in chunks).
  // With `own_tables`, the MaxLength break tables live in the run instead of the pipelines'
  // shared scratch buffer: for commands that may still be pending when the next call runs.
  BoundedRun(Context& context, const SubdivisionPlan& plan, SubdivisionPipelines& pipelines,
             std::uint64_t capacity, bool own_tables = false);

  // count -> scan -> finish, the gather source made current first. Ends with the header
  // visible to the indirect dispatch, compute and the host.
  void record_counts(VkCommandBuffer commands, GatherSource& gather);
  // Vertices [first, first + count) into `output` from index 0.
  void record_emit(VkCommandBuffer commands, VkBuffer output, std::uint64_t first,
                   std::uint64_t count);
  // Every vertex the GPU counted, up to `capacity`, into `output`: dispatched indirectly
  // from the header, so no host decision comes between the count and the emit.
  void record_indirect_emit(VkCommandBuffer commands, VkBuffer output, std::uint64_t capacity);

  const Buffer& header() const { return header_; }
  Buffer take_header() { return std::move(header_); }

 private:
  VkDescriptorSet emit_set(VkBuffer output);
  std::uint64_t block_count() const;

  const SubdivisionPlan* plan_;
  SubdivisionPipelines* pipelines_;
  Buffer params_;  // host-written parameter block
  // The two-level offsets (subdivide_common.glsl): uint[entries], each entry's first vertex
  // within its block of `run` entries (the count pass scans its block), and uint[blocks],
  // each block's total, then (scanned in place) its first vertex.
  Buffer counts_;
  Buffer blocks_;
  Buffer header_;
  // MaxLength: every segment's break table (kSpeedBoundPieces floats), which the count pass
  // computes and the emit pass reads instead of computing it again for each run that reaches
  // the segment: SubdivisionPipelines::tables_for's buffer.
  Buffer own_tables_;
  VkBuffer tables_ = VK_NULL_HANDLE;
  VkBuffer source_ = VK_NULL_HANDLE;
  DescriptorPool descriptors_;
  std::unique_ptr<ExclusiveScan::Recording> scan_;
  std::vector<std::pair<VkBuffer, VkDescriptorSet>> emit_sets_;  // one per output buffer
};

}  // namespace vks::gpu
