#include "gpu_session.hpp"

#include <cstdio>
#include <string>

#include "vkspline/core/error.hpp"

namespace vks::cli {

std::unique_ptr<gpu::Context> open_context(int device, bool validation) {
  gpu::ContextOptions options;
  if (device >= 0) options.device_index = static_cast<std::uint32_t>(device);
  options.validation = validation;
  auto context = std::make_unique<gpu::Context>(options);
  std::fprintf(stderr, "gpu: %s\n", context->selection().c_str());
  return context;
}

void check_validation(const gpu::Context& context) {
  if (context.validation_message_count() > 0) {
    throw Error(ErrorCode::DeviceError, std::to_string(context.validation_message_count()) +
                                            " Vulkan validation message(s); see above");
  }
}

ResidentTrackCurve::ResidentTrackCurve(gpu::Context& context, const ReferenceCurve& curve) {
  switch (curve.kind) {
    case ReferenceCurve::Kind::Uniform:
      points_.emplace(context, curve.spline->points());
      source_.emplace(*points_, curve.spline->spec());
      return;
    case ReferenceCurve::Kind::Nurbs:
      pieces_.emplace(gpu::ResidentPieces::nurbs(context, *curve.nurbs, curve.closed));
      break;
    case ReferenceCurve::Kind::CatmullRomAlpha:
      points_.emplace(context, curve.control_points);
      pieces_.emplace(gpu::ResidentPieces::catmull_rom(*points_, curve.alpha, curve.closed));
      break;
  }
  source_.emplace(*pieces_);
}

}  // namespace vks::cli
