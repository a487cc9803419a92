// What every command that reads a track shares: the file, and how its curves are read.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vkspline/core/nurbs.hpp"
#include "vkspline/core/reference.hpp"
#include "vkspline/core/spline.hpp"
#include "vkspline/core/track.hpp"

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

// Loads the track and builds every curve's spline: the uniform cubics, which every path of
// the engine evaluates. Throws TrackError (file, line, what was expected; also for a NURBS or
// parameterized Catmull-Rom curve) or std::invalid_argument for a bad option. Warnings go to
// stderr.
LoadedTrack load_curves(const CurveOptions& options);

// Any curve the core reads, as the CPU reference evaluates it: pieces k = 0..count-1 with
// u in [0, 1] each. Uniform cubics and parameterized Catmull-Rom curves are polynomial
// Bezier segments; a NURBS is its rational Bezier pieces (one per non-empty knot span).
class ReferenceCurve {
 public:
  // The curve's kind as read (the core's): Uniform (`spline`; also any curve read with a
  // --basis), Nurbs (`nurbs`) or CatmullRomAlpha (control_points with knot exponent `alpha`).
  using Kind = CurveTag;
  std::string name;
  std::string description;  // "catmull-rom, open" / "nurbs degree 2, periodic"
  bool closed = false;
  std::vector<Vec3> control_points;
  Kind kind = Kind::Uniform;
  std::optional<Spline> spline;
  std::optional<NurbsCurve> nurbs;
  double alpha = 0.0;

  std::size_t segment_count() const {
    return polynomial_.empty() ? rational_.size() : polynomial_.size();
  }
  CurvePoint at(std::size_t segment, double u) const;
  // The segments as (rational) Bezier pieces, what vks::subdivide_pieces takes (weights 1
  // for the polynomial kinds).
  std::vector<BezierPiece> pieces() const;

  static ReferenceCurve from(const Curve& curve, const CurveOptions& options);

 private:
  std::vector<Segment> polynomial_;
  std::vector<BezierPiece> rational_;
};

struct LoadedReferenceTrack {
  Track track;
  std::vector<ReferenceCurve> curves;
};
LoadedReferenceTrack load_reference_curves(const CurveOptions& options);

// The spec a curve is read with under these options.
CurveSpec resolve_spec(const Curve& curve, const CurveOptions& options);

}  // namespace vks::cli
