#include "gpu_session.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <span>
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

namespace {

// The most points one resident curve takes on this device (vec4 each), or the tests' limit.
std::size_t max_resident_points(const gpu::Context& context) {
  std::size_t limit = context.limits().maxStorageBufferRange / 16;
  if (const char* text = std::getenv("VKSPLINE_TEST_MAX_RESIDENT_POINTS"); text != nullptr) {
    limit = std::min<std::size_t>(limit, std::strtoull(text, nullptr, 10));
  }
  return limit;
}

// How a basis reads its points: segment k starts at entry stride * k and reads 4 entries.
std::size_t segment_stride(BasisType basis) {
  switch (basis) {
    case BasisType::Bezier:
      return 3;
    case BasisType::Hermite:
      return 2;
    case BasisType::CatmullRom:
    case BasisType::BSpline:
      return 1;
    case BasisType::Natural:
      return 0;  // global: no windows
  }
  return 0;
}

}  // namespace

ResidentTrackCurve::ResidentTrackCurve(gpu::Context& context, const ReferenceCurve& curve) {
  first_segments_.push_back(0);
  keeps_end_.push_back(true);
  switch (curve.kind) {
    case ReferenceCurve::Kind::Uniform: {
      const CurveSpec& spec = curve.spline->spec();
      const std::span<const Vec3> points = curve.spline->points();
      const gpu::ResidentOptions options{.roles = point_roles(spec.basis)};
      const std::size_t stride = segment_stride(spec.basis);
      const std::size_t limit = max_resident_points(context);
      if (points.size() <= limit || stride == 0 || limit < 8) {
        points_.emplace(context, points, options);
        sources_.emplace_back(*points_, spec);
        return;
      }
      split(context, curve, limit);
      return;
    }
    case ReferenceCurve::Kind::Nurbs:
      pieces_.emplace(gpu::ResidentPieces::nurbs(context, *curve.nurbs, curve.closed));
      break;
    case ReferenceCurve::Kind::CatmullRomAlpha:
      points_.emplace(context, curve.control_points);
      pieces_.emplace(gpu::ResidentPieces::catmull_rom(*points_, curve.alpha, curve.closed));
      break;
  }
  sources_.emplace_back(*pieces_);
}

void ResidentTrackCurve::split(gpu::Context& context, const ReferenceCurve& curve,
                               std::size_t limit) {
  const CurveSpec& spec = curve.spline->spec();
  const std::span<const Vec3> points = curve.spline->points();
  const std::size_t n = points.size();
  const std::size_t stride = segment_stride(spec.basis);
  const std::size_t segments = curve.spline->segment_count();
  // (m - 1) stride + 4 entries for m segments.
  const std::size_t per_window = (limit - 4) / stride + 1;
  // The whole curve's origin for every window: the same float inputs per segment.
  const gpu::ResidentOptions options{.roles = point_roles(spec.basis),
                                     .origin = local_origin(points, point_roles(spec.basis))};
  const CurveSpec open{spec.basis, spec.tension, false};
  first_segments_.clear();
  keeps_end_.clear();
  std::vector<Vec3> run;
  for (std::size_t first = 0; first < segments; first += per_window) {
    const std::size_t count = std::min(per_window, segments - first);
    run.clear();
    for (std::size_t i = 0; i < (count - 1) * stride + 4; ++i) {
      run.push_back(points[(first * stride + i) % n]);
    }
    windows_.push_back(std::make_unique<gpu::ResidentCurve>(context, run, options));
    sources_.emplace_back(*windows_.back(), open);
    first_segments_.push_back(first);
    keeps_end_.push_back(!spec.closed && first + count == segments);
  }
}

}  // namespace vks::cli
