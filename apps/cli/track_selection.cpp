#include "track_selection.hpp"

#include <cstdio>
#include <stdexcept>

#include "vkspline/core/error.hpp"

namespace vks::cli {

CurveSpec resolve_spec(const Curve& curve, const CurveOptions& options) {
  CurveSpec spec = curve.uniform_spec();
  if (!options.basis.empty()) {
    const auto basis = parse_basis(options.basis);
    if (!basis) {
      throw_bad_input("unknown basis '" + options.basis + "'; expected one of " +
                      basis_name_list());
    }
    spec.basis = *basis;
  }
  if (options.tension) spec.tension = *options.tension;
  if (options.closed) spec.closed = true;
  if (options.open) spec.closed = false;
  return spec;
}

namespace {

Track load_reporting_warnings(const CurveOptions& options) {
  LoadOptions load_options;
  load_options.classic_up = options.y_up ? UpAxis::Y : UpAxis::Z;
  Track track = load_track(options.track, load_options);
  for (const TrackWarning& warning : track.warnings) {
    std::fprintf(stderr, "warning: %s:%zu: %s\n", warning.file.c_str(), warning.line,
                 warning.message.c_str());
  }
  return track;
}

}  // namespace

LoadedTrack load_curves(const CurveOptions& options) {
  LoadedTrack loaded{load_reporting_warnings(options), {}};
  loaded.curves.reserve(loaded.track.curves.size());
  for (const Curve& curve : loaded.track.curves) {
    loaded.curves.push_back({&curve, make_spline(curve, resolve_spec(curve, options))});
  }
  return loaded;
}

ReferenceCurve ReferenceCurve::from(const Curve& curve, const CurveOptions& options) {
  ReferenceCurve out;
  out.name = curve.name;
  out.control_points = curve.points;
  if (curve.as<NurbsParams>() && options.basis.empty()) {
    NurbsCurve nurbs = make_nurbs(curve);
    out.kind = Kind::Nurbs;
    out.closed = curve.closed();
    out.description =
        "nurbs degree " + std::to_string(nurbs.degree()) + (out.closed ? ", periodic" : ", open");
    out.rational_ = bezier_pieces(nurbs);
    out.nurbs = std::move(nurbs);
    return out;
  }
  const CatmullRomAlpha* parameterized = curve.as<CatmullRomAlpha>();
  if (parameterized && options.basis.empty() && !options.tension) {
    Curve adjusted = curve;
    adjusted.set_closed(resolve_spec(curve, options).closed);
    out.closed = adjusted.closed();
    out.description = "catmull-rom alpha " + std::to_string(parameterized->alpha) +
                      (out.closed ? ", closed" : ", open");
    out.polynomial_ = make_catmull_rom(adjusted);
    out.kind = Kind::CatmullRomAlpha;
    out.alpha = parameterized->alpha;
    return out;
  }
  // A uniform cubic; options naming a basis read any curve's points as that basis.
  const CurveSpec spec = resolve_spec(curve, options);
  Curve uniform = curve;
  uniform.kind = UniformCubic{.spec = spec};
  const Spline spline = make_spline(uniform, spec);
  out.closed = spline.spec().closed;
  out.description =
      std::string(basis_name(spline.spec().basis)) + (out.closed ? ", closed" : ", open");
  for (std::size_t k = 0; k < spline.segment_count(); ++k)
    out.polynomial_.push_back(spline.bezier(k));
  out.spline = spline;
  return out;
}

std::vector<BezierPiece> ReferenceCurve::pieces() const {
  return polynomial_.empty() ? rational_ : polynomial_pieces(polynomial_);
}

CurvePoint ReferenceCurve::at(std::size_t segment, double u) const {
  if (!polynomial_.empty()) return de_casteljau(polynomial_[segment], u);
  return rational_de_casteljau(rational_[segment].points, u);
}

LoadedReferenceTrack load_reference_curves(const CurveOptions& options) {
  LoadedReferenceTrack loaded{load_reporting_warnings(options), {}};
  for (const Curve& curve : loaded.track.curves) {
    loaded.curves.push_back(ReferenceCurve::from(curve, options));
  }
  return loaded;
}

}  // namespace vks::cli
