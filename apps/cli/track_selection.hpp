// What every command that reads a track shares: the file, and how its curves are read.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/spline.hpp"
#include "core/track.hpp"

namespace vks::cli {

// The options that say how to read a track's curves; unset ones come from the file (JSON
// names basis, tension and closed) or the defaults (catmull-rom, 1/2, open).
struct CurveOptions {
  std::string track;
  std::string basis;  // empty: from the file
  std::optional<double> tension;
  bool closed = false;
  bool open = false;
  bool y_up = false;  // classic files written y-up (the 2023 starter's convention)
};

struct LoadedCurve {
  const Curve* curve;
  Spline spline;
};

struct LoadedTrack {
  Track track;
  std::vector<LoadedCurve> curves;
};

// Loads the track and builds every curve's spline. Throws TrackError (file, line, what was
// expected) or std::invalid_argument for a bad option. Warnings go to stderr.
LoadedTrack load_curves(const CurveOptions& options);

// The spec a curve is read with under these options.
CurveSpec resolve_spec(const Curve& curve, const CurveOptions& options);

}  // namespace vks::cli
