// A picture of curves and their control points: an SVG with three orthographic views.
#pragma once

#include <string>
#include <vector>

#include "vkspline/core/vec.hpp"

namespace vks::cli {

struct PlotCurve {
  std::string label;
  std::vector<Vec3> control_points;
  std::vector<Vec3> samples;  // the curve as a polyline
};

// Writes top (x-y), front (x-z) and side (y-z) views, z up, one shared scale per view, the
// control polygon dashed and the control points as dots. Throws std::runtime_error when the
// file cannot be written.
void write_svg(const std::string& path, const std::string& title,
               const std::vector<PlotCurve>& curves);

}  // namespace vks::cli
