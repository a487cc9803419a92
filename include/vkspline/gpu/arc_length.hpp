// Arc length of a resident curve on the GPU (any kind: uniform cubics through
// ResidentPieces::bezier, NURBS, parameterized Catmull-Rom): per piece, panels of u by
// 8-point Gauss-Legendre with the disk certificate's bound, refined by bisection where it
// says so; then a float-float scan for the cumulative table. The float32 twin of
// core/arc_length.hpp; docs/ARC_LENGTH.md derives the bound and the passes. Breadth-first,
// one invocation per piece, item or panel (arc_length_panels.comp):
//
//   roots     each piece's own sum S and its level-0 item [0, 1]
//   level d   classify: each item's bound, decided once and stored (accept, or split in two);
//             gpu::ExclusiveScan of the 1-or-2 counts; expand (the next submission): the
//             accepted items copied and the split ones' halves written at the scanned counts.
//             The host sizes level d + 1 from the scan's total; no split ends the levels
//   panels    each panel's Gauss sum; each piece's first panel; a check that the panels tile
//             every piece's [0, 1] in order
//   table     (arc_length_scan.comp) the float-float exclusive scan of every panel's (Q, bound):
//             S_k, each piece's length and bound, each panel's prefix within its piece
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "vkspline/core/vec.hpp"
#include "vkspline/gpu/buffer.hpp"
#include "vkspline/gpu/curve_source.hpp"
#include "vkspline/gpu/resident_pieces.hpp"
#include "vkspline/shaders/arc_length_layout.h"
#include "vkspline/shaders/query_layout.h"

namespace vks::gpu {

class Context;
class ComputePipeline;
class ExclusiveScan;
class DescriptorPool;

using GpuArcPanel = layout::GpuArcPanel;

struct ArcLengthOptions {
  // tau: a panel is bisected while its bound exceeds tau (b - a) S (S: the piece's own 8-point
  // sum), so each piece's truncation bound is at most tau S unless the depth limit stops it.
  // float32's own evaluation error is ~1e-7 relative: asking below that buys nothing.
  float tolerance = 1e-7f;
  // Bisection levels below the piece, 0 .. VKS_ARC_MAX_DEPTH.
  std::uint32_t max_depth = 16;
};

// The lengths of one curve, kept on the device: the panels, the per-piece lengths and bounds,
// the float-float table. Holds the pieces it measured (a uniform cubic's converted pieces
// are owned here; a pieces source must outlive it). Move-only.
class ArcLengths {
 public:
  std::size_t piece_count() const { return piece_count_; }
  int degree() const { return degree_; }
  bool closed() const { return closed_; }
  // Every position derived from these pieces is relative to it.
  const Vec3& origin() const { return origin_; }
  // The total length, hi + lo of the table's last entry in double (read back once).
  double length() const { return length_; }
  // The sum of every panel's truncation bound as the GPU computed it in float32 (not the
  // evaluation's rounding: docs/ARC_LENGTH.md adds that).
  double truncation_bound() const { return truncation_bound_; }
  std::uint32_t panel_count() const { return panel_count_; }
  // Levels of the float-float scan over the panels (ceil(log_64 panels), at least 1): each
  // table entry is at most 65 additions per level deep (docs/ARC_LENGTH.md).
  std::uint32_t scan_levels() const { return scan_levels_; }

  // vec4 pieces (ResidentPieces layout), the panels (GpuArcPanel[panel_count], in order of
  // (piece, u)), the first panel of each piece (uint[piece_count + 1], the last =
  // panel_count), the table
  // (vec2[piece_count + 1]: S_k as (hi, lo)). Device-local; visible to later compute work.
  VkBuffer pieces_buffer() const { return pieces_buffer_; }
  VkBuffer panels_buffer() const { return panels_.get(); }
  VkBuffer panel_offsets_buffer() const { return offsets_.get(); }
  VkBuffer table_buffer() const { return table_.get(); }

  // Readbacks (read_device_buffer: a readback buffer, a transfer and a wait each): for tests
  // and tools.
  std::vector<double> read_table() const;  // S_0 .. S_n as hi + lo in double
  // The table as measure() read it back (no transfer).
  const std::vector<double>& table() const { return table_host_; }
  std::vector<GpuArcPanel> read_panels() const;
  std::vector<std::uint32_t> read_panel_offsets() const;
  std::vector<float> read_piece_bounds() const;

 private:
  friend class ArcLength;
  Context* context_ = nullptr;
  std::optional<ResidentPieces> owned_;
  VkBuffer pieces_buffer_ = VK_NULL_HANDLE;
  std::size_t piece_count_ = 0;
  int degree_ = 0;
  bool closed_ = false;
  Vec3 origin_{0.0};
  double length_ = 0.0;
  double truncation_bound_ = 0.0;
  std::uint32_t panel_count_ = 0;
  std::uint32_t scan_levels_ = 1;
  std::vector<double> table_host_;
  Buffer offsets_;
  Buffer panels_;
  Buffer lengths_;
  Buffer bounds_;
  Buffer table_;
};

using GpuSpacedPoint = layout::GpuSpacedPoint;

// The points of an even spacing of one curve (ArcLength::space), kept on the device in order
// of their index: GpuSpacedPoint[count] (segment = the piece, u its parameter, s = i D in
// float, position relative to origin()). The rule is core/arc_length.hpp's: open curves end
// with the point at s = length(), closed ones do not repeat the start. Move-only.
class SpacedPoints {
 public:
  VkBuffer buffer() const { return points_.get(); }
  std::uint64_t count() const { return count_; }
  double spacing() const { return spacing_; }
  double length() const { return length_; }
  const Vec3& origin() const { return origin_; }
  bool closed() const { return closed_; }
  // A readback of every point (a readback buffer, a transfer and a wait).
  std::vector<GpuSpacedPoint> read() const;

 private:
  friend class ArcLength;
  Context* context_ = nullptr;
  std::uint64_t count_ = 0;
  double spacing_ = 0.0;
  double length_ = 0.0;
  Vec3 origin_{0.0};
  bool closed_ = false;
  Buffer points_;
};

// Owns the arc-length pipelines. Calls block until their GPU work is done; not thread-safe
// (one call at a time per Context).
class ArcLength {
 public:
  // Builds the scans' pipelines; the panel pipelines of each degree are built on first use.
  // Throws Error(BadInput) for options outside their ranges, and VulkanError.
  explicit ArcLength(Context& context, const ArcLengthOptions& options = {});
  ~ArcLength();
  ArcLength(const ArcLength&) = delete;
  ArcLength& operator=(const ArcLength&) = delete;

  const ArcLengthOptions& options() const { return options_; }

  // Measures `source`. A uniform cubic is converted first (ResidentPieces::bezier: a
  // pipeline, 64 bytes a segment and a submission and wait). Then one submission and wait per
  // level of bisection (at most max_depth + 1) and one for the panels and the table. Kept:
  // 32 bytes a panel, 28 bytes a piece (offsets, lengths, bounds, table); while it runs, two
  // levels of items (36 bytes an item each), 36 bytes a panel (sums, prefix) and the scans'
  // block sums. Throws Error(BadInput) for a source of another context, Error(LimitExceeded)
  // when a buffer would pass maxStorageBufferRange, Error(Internal) when the panels of a piece
  // come back not tiling its [0, 1] (naming the piece: a bug), and VulkanError.
  ArcLengths measure(const CurveSource& source) const;

  // The even spacing D of `lengths` (finite, > 0): count = even_spacing_count(length(), D,
  // closed) points. Each piece's first point index and offset come from the double table on
  // the host (O(pieces), an upload of 8 bytes a piece), then one invocation a point
  // (arc_length_spacing.comp): the piece and the panel by binary search, bisection-safeguarded
  // Newton on the partial Gauss sum, at most VKS_SPACING_MAX_STEPS steps. One submission and
  // wait; 32 bytes a point. docs/ARC_LENGTH.md derives its error. Throws Error(BadInput) for
  // another D or lengths of another context, Error(LimitExceeded) past max_points or
  // maxStorageBufferRange, and VulkanError.
  SpacedPoints space(const ArcLengths& lengths, double spacing,
                     std::uint64_t max_points = 100'000'000) const;
  // measure(source), then space(): the lengths are dropped after.
  SpacedPoints space(const CurveSource& source, double spacing,
                     std::uint64_t max_points = 100'000'000) const;

 private:
  const ComputePipeline& spacing_pipeline(int degree) const;
  void record_ff_scan(VkCommandBuffer commands, DescriptorPool& sets, std::vector<Buffer>& scratch,
                      VkBuffer in, VkBuffer out, std::uint64_t count) const;
  static std::uint32_t ff_scan_levels(std::uint64_t count);
  const ComputePipeline& panels_pipeline(int degree) const;
  Context* context_;
  ArcLengthOptions options_;
  std::unique_ptr<ExclusiveScan> scan_;
  std::unique_ptr<ComputePipeline> table_scan_;
  mutable std::map<int, std::unique_ptr<ComputePipeline>> panels_;
  mutable std::map<int, std::unique_ptr<ComputePipeline>> spacing_;
};

}  // namespace vks::gpu
