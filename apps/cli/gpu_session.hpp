// What the commands that run on the GPU share: the device, chosen as the options say and
// named on stderr; each curve made resident as the source the passes read; and the rule that
// a validation message fails the run. Only built with the GPU backend.
#pragma once

#include <memory>
#include <optional>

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
// Catmull-Rom curve's pieces (derived on the GPU), and the source every pass reads.
class ResidentTrackCurve {
 public:
  ResidentTrackCurve(gpu::Context& context, const ReferenceCurve& curve);
  ResidentTrackCurve(const ResidentTrackCurve&) = delete;
  ResidentTrackCurve& operator=(const ResidentTrackCurve&) = delete;

  const gpu::CurveSource& source() const { return *source_; }

 private:
  std::optional<gpu::ResidentCurve> points_;
  std::optional<gpu::ResidentPieces> pieces_;
  std::optional<gpu::CurveSource> source_;
};

}  // namespace vks::cli
