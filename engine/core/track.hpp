// Tracks: one or more curves read from a file, and the loaders of every track format.
//
// Formats (see README.md, "Track files"):
//  - classic course spline files `.sp`: a header `N` or `N T`, then N lines `x y z` (z up);
//  - classic track lists (any other extension, e.g. `track.txt`): a count, then that many
//    `.sp` paths relative to the list's folder;
//  - the native JSON format `.json`, which also carries basis, tension, closed flag, axis
//    convention, name, and room for knots and weights.
// Every loaded point is in the engine's convention: z is up.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/spline.hpp"
#include "core/vec.hpp"

namespace vks {

// The axis a file calls "up". Loaders convert y-up data to z-up:
// (x, y, z)_zup = (x, -z, y)_yup, the inverse of the 2023 starter's (x, z, -y) remap.
enum class UpAxis { Z, Y };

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

// Legal but worth telling: consecutive duplicate points (they make zero tangents).
struct TrackWarning {
  std::string file;
  std::size_t line = 0;
  std::string message;
};

struct Curve {
  std::string name;
  std::vector<Vec3> points;
  CurveSpec spec;             // from the file where it says; defaults otherwise
  bool spec_from_file = false;  // true when the file named the basis (JSON does, .sp cannot)
  std::string file;           // where the curve came from, for error messages
  std::size_t line = 0;       // the line of its header (or of its JSON object)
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

// Loads any supported track file, chosen by extension (.sp, .json, else a track list).
// Throws TrackError for a missing or unreadable file, an empty file, a header claiming more
// points than the file has, non-numeric tokens, NaN/Inf, a count above the limits.
Track load_track(const std::filesystem::path& path, const LoadOptions& options = {});

// The same parsers on text already in memory; `file` is only used in messages and to
// resolve a track list's relative paths (against its parent folder).
Curve parse_sp(std::string_view text, const std::string& file, const LoadOptions& options = {});
Track parse_json_track(std::string_view text, const std::string& file,
                       const LoadOptions& options = {});

// Builds the curve as a spline with the given spec. Throws TrackError naming the curve's
// file and header line when the point count does not suit the basis (saying the minimum
// or the required form).
Spline make_spline(const Curve& curve, const CurveSpec& spec);

// Writes the native JSON format (z up), loadable by load_track.
std::string to_json(const Track& track);

}  // namespace vks
