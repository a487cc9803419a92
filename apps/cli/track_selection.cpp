#include "track_selection.hpp"

#include <cstdio>
#include <stdexcept>

namespace vks::cli {

CurveSpec resolve_spec(const Curve& curve, const CurveOptions& options) {
  CurveSpec spec = curve.spec;
  if (!options.basis.empty()) {
    const auto basis = parse_basis(options.basis);
    if (!basis) {
      throw std::invalid_argument("unknown basis '" + options.basis + "'; expected one of " +
                                  basis_name_list());
    }
    spec.basis = *basis;
  }
  if (options.tension) spec.tension = *options.tension;
  if (options.closed) spec.closed = true;
  if (options.open) spec.closed = false;
  return spec;
}

LoadedTrack load_curves(const CurveOptions& options) {
  LoadOptions load_options;
  load_options.classic_up = options.y_up ? UpAxis::Y : UpAxis::Z;
  LoadedTrack loaded{load_track(options.track, load_options), {}};
  for (const TrackWarning& warning : loaded.track.warnings) {
    std::fprintf(stderr, "warning: %s:%zu: %s\n", warning.file.c_str(), warning.line,
                 warning.message.c_str());
  }
  loaded.curves.reserve(loaded.track.curves.size());
  for (const Curve& curve : loaded.track.curves) {
    loaded.curves.push_back({&curve, make_spline(curve, resolve_spec(curve, options))});
  }
  return loaded;
}

}  // namespace vks::cli
