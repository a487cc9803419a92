#include "gpu/detail/subdivision_modes.hpp"

#include <string>

#include "gpu/detail/float_params.hpp"
#include "vkspline/core/error.hpp"
#include "vkspline/core/local_origin.hpp"

namespace vks::gpu {

const ModeInfo& mode_info(SubdivisionMode mode) {
  for (const ModeInfo& info : kSubdivisionModes) {
    if (info.mode == mode) return info;
  }
  throw_bad_input("unknown subdivision mode " + std::to_string(static_cast<int>(mode)));
}

ModeParams mode_params(const SubdivisionOptions& options, const Vec3& origin) {
  ModeParams p;
  p.code = mode_info(options.mode).code;
  switch (options.mode) {
    case SubdivisionMode::Recursive:
    case SubdivisionMode::MaxLength:
      p.line_length = positive_float32(options.length, "the maximum line length");
      break;
    case SubdivisionMode::Flatness:
      p.tolerance = positive_float32(options.tolerance, "the tolerance");
      break;
    case SubdivisionMode::ScreenFlatness: {
      const ScreenSpace& s = options.screen;
      p.tolerance = positive_float32(options.tolerance, "the screen tolerance (pixels)");
      p.fallback_tolerance = positive_float32(s.fallback_tolerance, "the fallback tolerance");
      p.min_w = finite_float32(s.min_w, "min_w");
      p.half_width = positive_float32(0.5 * s.viewport_width, "half the viewport width");
      p.half_height = positive_float32(0.5 * s.viewport_height, "half the viewport height");
      const glm::dmat4 camera = relative_to_origin(s.view_projection, origin);
      for (int col = 0; col < 4; ++col) {
        for (int row = 0; row < 4; ++row) {
          p.view_projection[col][row] =
              finite_float32(camera[col][row], "the view-projection matrix");
        }
      }
      break;
    }
  }
  return p;
}

}  // namespace vks::gpu
