// What the commands that run on the GPU share: the device, chosen as the options say and
// named on stderr; each curve made resident as the source the passes read; and the rule that
// a validation message fails the run. Only built with the GPU backend.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "track_selection.hpp"
#include "vkspline/gpu/context.hpp"
#include "vkspline/gpu/curve_source.hpp"
#include "vkspline/gpu/resident_curve.hpp"
#include "vkspline/gpu/resident_pieces.hpp"

namespace vks::cli {

// The context for `device` (-1: automatic) with or without the validation layer; prints the
// choice ("gpu: device 0 (...)") on stderr.
std::unique_ptr<gpu::Context> open_context(int device, bool validation);

// Throws Error(DeviceError) when the validation layer reported anything.
void check_validation(const gpu::Context& context);

// One curve on the device: a uniform cubic's points, or a NURBS's or parameterized
// Catmull-Rom curve's pieces (derived on the GPU), as the sources the passes read.
//
// A uniform cubic with more points than one storage buffer holds (maxStorageBufferRange / 16:
// 8.4 M on lavapipe) is made resident in windows: consecutive runs of its segments, each an
// open curve of the points those segments read (the first points again after the last, for
// a closed curve's wrap-around), all relative to the whole curve's origin, so that each
// segment's float inputs, and so its rows and vertices, are those of one resident curve.
// Natural splines are global (every tangent depends on every point) and are not split.
// VKSPLINE_TEST_MAX_RESIDENT_POINTS lowers the window size for the tests.
class ResidentTrackCurve {
 public:
  ResidentTrackCurve(gpu::Context& context, const ReferenceCurve& curve);
  ResidentTrackCurve(const ResidentTrackCurve&) = delete;
  ResidentTrackCurve& operator=(const ResidentTrackCurve&) = delete;

  // One source per window, in segment order (one for everything but a split curve).
  std::size_t source_count() const { return sources_.size(); }
  const gpu::CurveSource& source(std::size_t i = 0) const { return sources_.at(i); }
  // The curve's segment of window i's segment 0.
  std::size_t first_segment(std::size_t i) const { return first_segments_.at(i); }
  // Window i's own last row or vertex at u = 1 (an open curve's end) belongs to the curve
  // only for the last window of an open curve; the others leave it out.
  bool keeps_end(std::size_t i) const { return keeps_end_.at(i); }

 private:
  void split(gpu::Context& context, const ReferenceCurve& curve, std::size_t limit);

  std::optional<gpu::ResidentCurve> points_;
  std::optional<gpu::ResidentPieces> pieces_;
  std::vector<std::unique_ptr<gpu::ResidentCurve>> windows_;
  std::vector<gpu::CurveSource> sources_;
  std::vector<std::size_t> first_segments_;
  std::vector<bool> keeps_end_;
};

}  // namespace vks::cli
