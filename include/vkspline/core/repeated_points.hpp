// The track readers' warning about consecutive equal points (zero tangents, zero-length
// segments): legal, but worth telling.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "vkspline/core/spline.hpp"
#include "vkspline/core/track.hpp"

namespace vks {

// Appends a TrackWarning for each point that repeats its predecessor (a closed curve's last
// point also its first), the first few listed by line and the rest summed up in one. For
// Hermite the list interleaves positions and tangents, so only consecutive positions are
// compared. `line_of(i)` gives the line of point i (0-based); `prefix` starts every message.
void warn_repeated_points(const std::vector<Vec3>& points, const CurveSpec& spec,
                          const std::string& file, const std::string& prefix,
                          const std::function<std::size_t(std::size_t)>& line_of,
                          std::vector<TrackWarning>& warnings);

}  // namespace vks
