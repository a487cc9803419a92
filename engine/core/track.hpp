// Tracks: one or more curves read from a file, and the loaders of every track format.
//
// Formats (see README.md, "Track files"):
//  - classic course spline files `.sp`: a header `N` or `N T` (T, the course's unused
//    "type", is read and ignored), then N lines `x y z`, z up unless LoadOptions says y;
//  - classic track lists (any other extension, e.g. `track.txt`): a count, then that many
//    whitespace-separated paths relative to the list's folder, each a `.sp`, a `.json` or
//    another list (nesting is limited, so a list including itself fails cleanly);
//  - the native JSON format `.json`, which also carries basis, tension, closed flag, axis
//    convention, name, and the non-uniform curves' degree, knots, weights and alpha:
//
//      {"format": "vkspline-track", "version": 1, "name": "showcase", "up": "z",
//       "curves": [{"name": "main", "basis": "catmull-rom", "tension": 0.5, "closed": true,
//                   "alpha": 0.5, "points": [[x, y, z], ...]},
//                  {"name": "arc", "basis": "nurbs", "closed": false, "degree": 2,
//                   "knots": [...] or "clamped", "weights": [...], "points": [...]}]}
//
//    "format", "version" and "curves" (a non-empty array) and each curve's "points" are
//    required; everything else is optional ("up" defaults to "z", a curve without "basis"
//    gets the default CurveSpec). Unknown keys are errors naming the key, so a typo such as
//    "tensoin" cannot be silently ignored.
//
//    "basis": "nurbs" (case-insensitive, like every basis name) makes the curve a NURBS
//    (Curve::nurbs, built by make_nurbs; see core/nurbs.hpp), with
//      - "degree": a whole number from 1 to 7 (default 3), at most the point count - 1;
//      - "knots": for an open curve n + p + 1 numbers (n points, degree p), or "clamped"
//        (the default: the curve starts and ends at its end points) or "uniform" (u_i = i - p:
//        the uniform B-spline); for a closed curve ("closed": true) the n + 1 knots around
//        the loop (the last minus the first is the period) or "periodic" (the default,
//        tau_i = i). Knots are finite and non-decreasing, the range [u_p, u_n] is not empty,
//        no knot repeats more than p + 1 times, nor more than p times inside the range
//        (around a closed curve's loop, where tau_0 and tau_n are the same knot);
//      - "weights": one positive number per point (default all 1);
//      - no "tension" (a NURBS has none).
//    For the uniform bases "degree" must be 3 (they are cubic), and "knots" (an array of
//    non-decreasing numbers) and "weights" (positive, one per point) are kept in the Curve
//    but unused, so their presence adds a TrackWarning.
//
//    "alpha" (Catmull-Rom only, a number from 0 to 1, default 0) selects the parameterization
//    of Yuksel et al.: 0 uniform, 0.5 centripetal, 1 chordal (core/catmull_rom_param.hpp,
//    built by make_catmull_rom). A curve with alpha > 0 has no tension: "tension" must then
//    be absent or 0.5.
// Every loaded point is in the engine's convention: z is up.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/nurbs.hpp"
#include "core/spline.hpp"
#include "core/vec.hpp"

namespace vks {

// The native format's identification: "format" and the newest "version" this loader reads.
inline constexpr std::string_view kTrackFormat = "vkspline-track";
inline constexpr int kTrackFormatVersion = 1;

// The axis a file calls "up". Loaders convert y-up data to z-up:
// (x, y, z)_zup = (x, -z, y)_yup, the inverse of the 2023 starter's (x, z, -y) remap.
enum class UpAxis { Z, Y };

// A point of a file whose up axis is `up`, in the engine's z-up convention.
Vec3 to_z_up(const Vec3& point, UpAxis up);

// A bad track file: which file, which line (1-based; 0 when not tied to a line) and what
// was expected. what() is "FILE:LINE: MESSAGE".
class TrackError : public std::runtime_error {
 public:
  TrackError(std::string file, std::size_t line, std::string message);
  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  std::size_t line_;
  std::string message_;
};

// How a NURBS curve's file gives its knots: listed, or by name.
enum class KnotForm {
  Explicit,  // Curve::knots lists them
  Clamped,   // clamped_knots(): open curves' default
  Uniform,   // uniform_knots()
  Periodic,  // closed curves' default: tau_i = i around the loop
};

// What a "basis": "nurbs" curve adds to its points, weights and knots.
struct NurbsParams {
  int degree = 3;
  KnotForm knots = KnotForm::Clamped;
};

// Legal but worth telling: consecutive duplicate points (they make zero tangents), knots
// or weights the uniform bases ignore.
struct TrackWarning {
  std::string file;
  std::size_t line = 0;
  std::string message;
};

struct Curve {
  std::string name;  // .sp: the file's stem; JSON: "name", else "curve K" (1-based)
  std::vector<Vec3> points;
  CurveSpec spec;               // from the file where it says; defaults otherwise
  bool spec_from_file = false;  // true when the file named the basis (JSON does, .sp cannot)
  std::string file;             // where the curve came from, for error messages
  std::size_t line = 0;         // the line of its header (or of its JSON object)
  // JSON "knots": for a NURBS with KnotForm::Explicit its knots (n + p + 1 values, or n + 1
  // for a closed curve), otherwise kept but unused.
  std::vector<double> knots;
  // JSON "weights", one per point: a NURBS's weights (empty: all 1), otherwise unused.
  std::vector<double> weights;
  // Set for "basis": "nurbs": the curve is make_nurbs(curve), not a Spline (spec.basis and
  // spec.tension are then unused; spec.closed says whether it is periodic).
  std::optional<NurbsParams> nurbs;
  // JSON "alpha": the Catmull-Rom parameterization (0 uniform, 0.5 centripetal, 1 chordal).
  // Above 0 the curve is make_catmull_rom(curve), not a Spline.
  double alpha = 0.0;
};

struct Track {
  std::string name;
  std::vector<Curve> curves;
  std::vector<TrackWarning> warnings;
};

struct LoadOptions {
  // Classic files carry no axis convention; the course data is z-up. JSON says its own.
  UpAxis classic_up = UpAxis::Z;
  // Refuse files larger than this (bytes) and point counts larger than this, so a hostile
  // header cannot make the loader allocate without bound.
  std::size_t max_file_bytes = std::size_t{1} << 30;
  std::size_t max_points = std::size_t{1} << 26;
};

// Loads any supported track file, chosen by extension (.sp, .json, case-insensitive; else
// a track list). Throws TrackError for a missing or unreadable file, an empty file, a file
// over the size limit, a bad header, a header claiming more or fewer points than the file
// has, non-numeric tokens, a line without exactly 3 numbers, NaN/Inf, a count above the
// limits, invalid JSON or JSON that does not follow the schema above.
Track load_track(const std::filesystem::path& path, const LoadOptions& options = {});

// The same parsers on text already in memory; `file` is only used in messages and to
// resolve a track list's relative paths (against its parent folder). The Track's name is
// the file's stem unless the JSON names it.
Curve parse_sp(std::string_view text, const std::string& file, const LoadOptions& options = {});
// As above, appending the file's warnings (duplicate points) to `warnings`.
Curve parse_sp(std::string_view text, const std::string& file, const LoadOptions& options,
               std::vector<TrackWarning>& warnings);
Track parse_json_track(std::string_view text, const std::string& file,
                       const LoadOptions& options = {});
// A track list; its entries are loaded from disk with load_track's rules.
Track parse_track_list(std::string_view text, const std::string& file,
                       const LoadOptions& options = {});

// Builds the curve as a spline with the given spec. Throws TrackError naming the curve's
// file and header line when the point count does not suit the basis (saying the minimum
// or the required form), and for a NURBS or a Catmull-Rom curve with alpha > 0 (when spec
// asks for Catmull-Rom), which a uniform Spline cannot represent: rather than draw another
// curve, it says which builder to use.
Spline make_spline(const Curve& curve, const CurveSpec& spec);

// Builds a "basis": "nurbs" curve: its points, weights (empty: all 1), degree and knots
// (by KnotForm), periodic (make_periodic_nurbs) when spec.closed. Throws TrackError naming
// the curve's file and line when it is not a NURBS or its data cannot form one.
NurbsCurve make_nurbs(const Curve& curve);

// The Bezier segments of a Catmull-Rom curve with the curve's alpha and closed flag
// (catmull_rom_segments); alpha 0 gives the uniform curve with tension 0.5. Throws
// TrackError naming the curve's file and line for a curve of another basis or too few points.
std::vector<Segment> make_catmull_rom(const Curve& curve);

// Writes the native JSON format (z up), loadable by load_track, one point per line. Doubles
// are written in a form that parses back to the same bits (nlohmann's), so loading the
// output gives back identical points. "basis" is written only when spec_from_file is set,
// "closed" and "tension" also when they differ from the defaults, so that the spec and
// spec_from_file round-trip too; "alpha" when it is not 0; a NURBS's "degree" always and its
// "knots" as the list or the form's name ("clamped", ...), never a "tension". Throws TrackError for
// what load_track would refuse: a non-finite value (JSON cannot hold one), a curve without points,
// a track without curves.
std::string to_json(const Track& track);

}  // namespace vks
