// The curves of a track: their kinds, and building each kind's curve.
#include "vkspline/core/track.hpp"

#include <utility>

#include "core/overloaded.hpp"
#include "core/track_text.hpp"
#include "vkspline/core/catmull_rom_param.hpp"
#include "vkspline/core/error.hpp"

namespace vks {

using track_text::quote;

TrackError::TrackError(std::string file, std::size_t line, std::string message)
    : Error(ErrorCode::BadInput, file + ":" + std::to_string(line) + ": " + message),
      file_(std::move(file)),
      line_(line),
      message_(std::move(message)) {}

Vec3 to_z_up(const Vec3& point, UpAxis up) {
  // y-up (x, y, z) -> z-up (x, -z, y): the y-up "up" becomes z, and the y-up z axis (toward
  // the viewer) becomes -y, keeping the frame right-handed.
  return up == UpAxis::Y ? Vec3(point.x, -point.z, point.y) : point;
}

std::string_view basis_name(const CurveKind& kind) {
  return std::visit(Overloaded{
                        [](const UniformCubic& uniform) { return basis_name(uniform.spec.basis); },
                        [](const NurbsParams&) { return track_schema::kNurbsBasisName; },
                        [](const CatmullRomAlpha&) { return basis_name(BasisType::CatmullRom); },
                    },
                    kind);
}

bool Curve::closed() const {
  return std::visit(Overloaded{
                        [](const UniformCubic& uniform) { return uniform.spec.closed; },
                        [](const auto& other) { return other.closed; },
                    },
                    kind);
}

void Curve::set_closed(bool closed) {
  std::visit(Overloaded{
                 [&](UniformCubic& uniform) { uniform.spec.closed = closed; },
                 [&](auto& other) { other.closed = closed; },
             },
             kind);
}

bool Curve::spec_from_file() const {
  const FileKeys* keys = file_keys();
  return keys == nullptr || keys->spec_from_file;
}

const FileKeys* Curve::file_keys() const {
  return std::visit(
      Overloaded{
          [](const NurbsParams&) -> const FileKeys* { return nullptr; },
          [](const auto& polynomial) -> const FileKeys* { return &polynomial.file_keys; },
      },
      kind);
}

FileKeys* Curve::file_keys() {
  return const_cast<FileKeys*>(std::as_const(*this).file_keys());
}

CurveSpec Curve::uniform_spec() const {
  if (const UniformCubic* uniform = as<UniformCubic>()) return uniform->spec;
  return {.basis = track_schema::kDefaultBasis,
          .tension = track_schema::kDefaultTension,
          .closed = closed()};
}

Spline make_spline(const Curve& curve, const CurveSpec& spec) {
  if (const NurbsParams* nurbs = curve.as<NurbsParams>()) {
    throw TrackError(curve.file, curve.line,
                     "curve " + quote(curve.name) + " is a NURBS of degree " +
                         std::to_string(nurbs->degree) +
                         ": build it with make_nurbs (a uniform Spline cannot represent it)");
  }
  const CatmullRomAlpha* alpha = curve.as<CatmullRomAlpha>();
  if (spec.basis == BasisType::CatmullRom && alpha != nullptr && alpha->alpha != 0.0) {
    throw TrackError(curve.file, curve.line,
                     "curve " + quote(curve.name) + " is a Catmull-Rom curve with alpha " +
                         track_text::json_number(alpha->alpha) +
                         ": build it with make_catmull_rom (a uniform Spline would draw another "
                         "curve)");
  }
  try {
    return Spline(curve.points, spec);
  } catch (const SplineError& error) {
    throw TrackError(curve.file, curve.line, "curve " + quote(curve.name) + ": " + error.what());
  }
}

NurbsCurve nurbs_curve(const NurbsParams& nurbs, std::span<const Vec3> points_in) {
  const int p = nurbs.degree;
  std::vector<Vec3> points(points_in.begin(), points_in.end());
  const std::size_t n = points.size();
  if (nurbs.closed) {
    if (nurbs.knot_form == KnotForm::Clamped || nurbs.knot_form == KnotForm::Uniform) {
      throw SplineError("a closed NURBS has periodic knots, not \"" +
                        std::string(track_schema::knot_form_name(nurbs.knot_form)) + "\"");
    }
    if (nurbs.knot_form == KnotForm::Explicit) {
      // An empty list would read as make_periodic_nurbs's uniform default.
      if (auto error = periodic_knots_error(p, n, nurbs.knots)) throw SplineError(*error);
      return make_periodic_nurbs(p, std::move(points), nurbs.weights, nurbs.knots);
    }
    return make_periodic_nurbs(p, std::move(points), nurbs.weights);
  }
  if (nurbs.knot_form == KnotForm::Periodic) {
    throw SplineError("periodic knots need a closed curve (\"closed\": true)");
  }
  if (auto error = nurbs_degree_error(p, n)) throw SplineError(*error);
  std::vector<double> knots = nurbs.knot_form == KnotForm::Explicit  ? nurbs.knots
                              : nurbs.knot_form == KnotForm::Clamped ? clamped_knots(p, n)
                                                                     : uniform_knots(p, n);
  return NurbsCurve(p, std::move(points), nurbs.weights, std::move(knots));
}

NurbsCurve make_nurbs(const Curve& curve) {
  const NurbsParams* nurbs = curve.as<NurbsParams>();
  if (nurbs == nullptr) {
    throw TrackError(curve.file, curve.line,
                     "curve " + quote(curve.name) + " is not a NURBS (\"basis\": \"" +
                         std::string(track_schema::kNurbsBasisName) + "\")");
  }
  try {
    return nurbs_curve(*nurbs, curve.points);
  } catch (const SplineError& error) {
    throw TrackError(curve.file, curve.line, "curve " + quote(curve.name) + ": " + error.what());
  }
}

std::vector<Segment> make_catmull_rom(const Curve& curve) {
  const UniformCubic* uniform = curve.as<UniformCubic>();
  const CatmullRomAlpha* parameterized = curve.as<CatmullRomAlpha>();
  if (parameterized == nullptr &&
      (uniform == nullptr || uniform->spec.basis != BasisType::CatmullRom)) {
    throw TrackError(curve.file, curve.line,
                     "curve " + quote(curve.name) + " is not a catmull-rom curve");
  }
  const double alpha = parameterized != nullptr ? parameterized->alpha : kUniformAlpha;
  try {
    return catmull_rom_segments(curve.points, alpha, curve.closed());
  } catch (const SplineError& error) {
    throw TrackError(curve.file, curve.line, "curve " + quote(curve.name) + ": " + error.what());
  }
}

}  // namespace vks
