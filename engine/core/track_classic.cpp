// The classic formats: course spline files (.sp) and track lists, and load_track, which reads
// any track file from disk.
//
// Every input is untrusted: sizes are checked before anything is allocated from them, each
// token is parsed with std::from_chars (locale independent, no silent partial parses) and
// every failure is a TrackError naming the file, the 1-based line and what was expected.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <optional>
#include <system_error>
#include <utility>

#include "core/track_json_dom.hpp"
#include "core/track_text.hpp"
#include "vkspline/core/repeated_points.hpp"
#include "vkspline/core/track.hpp"

namespace vks {

namespace fs = std::filesystem;
using track_text::is_blank;
using track_text::is_space;
using track_text::lower;
using track_text::plural;
using track_text::quote;

namespace {

// "0 0 0\n" is the shortest a point line can be, so a file of B bytes holds at most B / 6 + 1
// points: reserving more than that would let a lying header allocate for nothing.
constexpr std::size_t kMinBytesPerPoint = 6;
// Track lists may name lists; deeper nesting than this is a cycle or a mistake.
constexpr std::size_t kMaxListDepth = 8;
// All the files one load may open through lists, so that a few small lists naming each other
// many times cannot make the load exponential.
constexpr std::size_t kMaxFilesPerLoad = 4096;
// The read buffer of a streamed JSON file.
constexpr std::size_t kStreamBufferBytes = std::size_t{1} << 20;

// ---- Tokens -------------------------------------------------------------------------------

// Splits a line at blanks (spaces, TABs, a CR left by CRLF endings). Keeps the first
// out.size() tokens and returns how many there are in all.
template <std::size_t N>
std::size_t split_line(std::string_view line, std::array<std::string_view, N>& out) {
  std::size_t count = 0;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_blank(line[i])) ++i;
    if (i == line.size()) break;
    const std::size_t start = i;
    while (i < line.size() && !is_blank(line[i])) ++i;
    if (count < N) out[count] = line.substr(start, i - start);
    ++count;
  }
  return count;
}

// Walks a text line by line (1-based), whatever the final newline.
class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text) {}
  bool next(std::string_view& line) {
    if (pos_ > text_.size() || (pos_ == text_.size() && number_ > 0)) return false;
    const std::size_t end = std::min(text_.find('\n', pos_), text_.size());
    line = text_.substr(pos_, end - pos_);
    pos_ = end + 1;
    ++number_;
    return true;
  }
  std::size_t number() const { return number_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t number_ = 0;
};

// Walks whitespace-separated tokens across lines, remembering each token's line.
class Tokens {
 public:
  explicit Tokens(std::string_view text) : text_(text) {}
  bool next(std::string_view& token) {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ == text_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    token = text_.substr(start, pos_ - start);
    return true;
  }
  std::size_t line() const { return line_; }  // of the last token returned

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

enum class NumberStatus { Ok, NotANumber, OutOfRange, NotFinite };

NumberStatus parse_double(std::string_view token, double& value) {
  // from_chars rejects the '+' that scanf accepts; allow one, but not "+-1".
  if (token.size() > 1 && token[0] == '+' && token[1] != '-' && token[1] != '+') {
    token.remove_prefix(1);
  }
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ec == std::errc::result_out_of_range) return NumberStatus::OutOfRange;
  if (ec != std::errc() || ptr != end) return NumberStatus::NotANumber;
  // from_chars reads "nan" and "inf": legal numbers to it, never legal coordinates.
  if (!std::isfinite(value)) return NumberStatus::NotFinite;
  return NumberStatus::Ok;
}

enum class IntegerStatus { Ok, NotAnInteger, Negative, TooLarge };

IntegerStatus parse_count(std::string_view token, std::uint64_t& value) {
  if (!token.empty() && token[0] == '+') token.remove_prefix(1);
  if (!token.empty() && token[0] == '-') {
    std::uint64_t magnitude = 0;
    const auto [ptr, ec] =
        std::from_chars(token.data() + 1, token.data() + token.size(), magnitude);
    const bool integer = (ec == std::errc() || ec == std::errc::result_out_of_range) &&
                         ptr == token.data() + token.size() && token.size() > 1;
    if (!integer) return IntegerStatus::NotAnInteger;
    if (magnitude != 0) return IntegerStatus::Negative;
    value = 0;  // "-0"
    return IntegerStatus::Ok;
  }
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ec == std::errc::result_out_of_range && ptr == end) return IntegerStatus::TooLarge;
  if (ec != std::errc() || ptr != end) return IntegerStatus::NotAnInteger;
  return IntegerStatus::Ok;
}

// ---- .sp ----------------------------------------------------------------------------------

// Reads the header "N" or "N T" at the first non-blank line and returns N; sets curve.line.
std::size_t read_sp_header(Lines& lines, Curve& curve, const LoadOptions& options) {
  const std::string& file = curve.file;
  std::string_view line;
  std::array<std::string_view, 4> tokens;
  std::size_t count = 0;
  while (lines.next(line) && (count = split_line(line, tokens)) == 0) {
  }
  if (count == 0) {
    throw TrackError(file, 1, "the file is empty: expected a header \"N\" or \"N T\" (N points)");
  }
  curve.line = lines.number();
  const auto header_error = [&](const std::string& message) {
    return TrackError(file, curve.line, "header: " + message);
  };
  if (count > 2) {
    throw header_error("expected \"N\" or \"N T\" (the point count, then an optional type), got " +
                       std::to_string(count) + " values; is the header missing?");
  }
  std::uint64_t n = 0;
  switch (parse_count(tokens[0], n)) {
    case IntegerStatus::Ok:
      break;
    case IntegerStatus::NotAnInteger:
      throw header_error("expected the point count N (a whole number), got " + quote(tokens[0]));
    case IntegerStatus::Negative:
      throw header_error("the point count must not be negative, got " + quote(tokens[0]));
    case IntegerStatus::TooLarge:
      throw header_error("the point count " + quote(tokens[0]) + " is too large");
  }
  if (count == 2) {
    // T, the course's spline "type": read so that it cannot be mistaken for a coordinate, and
    // ignored, as the course starter ignores it. Any whole number is accepted.
    std::uint64_t type = 0;
    if (parse_count(tokens[1], type) == IntegerStatus::NotAnInteger) {
      throw header_error("expected the type T (a whole number) after the point count, got " +
                         quote(tokens[1]));
    }
  }
  if (n > options.max_points) {
    throw header_error("says " + std::to_string(n) + " points, more than the limit of " +
                       std::to_string(options.max_points) +
                       " (LoadOptions::max_points): split the curve into files named by a "
                       "track list");
  }
  if (n == 0) throw header_error("says 0 points; a spline file needs at least one");
  return static_cast<std::size_t>(n);
}

// Point k's "x y z" (its 3 tokens), in the file's convention.
Vec3 read_sp_point(const std::array<std::string_view, 4>& tokens, std::size_t k,
                   const std::string& file, std::size_t line) {
  static constexpr std::array<const char*, 3> kAxes = {"x", "y", "z"};
  const std::string where = "point " + std::to_string(k) + ": ";
  Vec3 p{};
  for (int axis = 0; axis < 3; ++axis) {
    const std::string_view token = tokens[static_cast<std::size_t>(axis)];
    const std::string name = kAxes[static_cast<std::size_t>(axis)];
    switch (parse_double(token, p[axis])) {
      case NumberStatus::Ok:
        break;
      case NumberStatus::NotANumber:
        throw TrackError(file, line,
                         where + "expected a number for " + name + ", got " + quote(token));
      case NumberStatus::OutOfRange:
        throw TrackError(file, line,
                         where + name + " = " + quote(token) + " is out of range for a double");
      case NumberStatus::NotFinite:
        throw TrackError(file, line,
                         where + "expected a finite number for " + name + ", got " + quote(token));
    }
  }
  return p;
}

Curve parse_sp_impl(std::string_view text, const std::string& file, const LoadOptions& options,
                    std::vector<TrackWarning>& warnings) {
  track_text::check_size(text, file, options);
  text = track_text::strip_bom(text);
  Curve curve;
  curve.name = fs::path(file).stem().string();
  curve.file = file;

  Lines lines(text);
  const std::size_t expected = read_sp_header(lines, curve, options);
  curve.points.reserve(std::min(expected, text.size() / kMinBytesPerPoint + 1));
  std::vector<std::size_t> point_lines;  // for the repeated-point warnings
  point_lines.reserve(curve.points.capacity());
  std::string_view line;
  std::array<std::string_view, 4> tokens;
  while (lines.next(line)) {
    const std::size_t count = split_line(line, tokens);
    if (count == 0) continue;  // blank lines (trailing ones occur in the course files)
    const std::size_t k = curve.points.size() + 1;
    if (k > expected) {
      throw TrackError(file, lines.number(),
                       "header (line " + std::to_string(curve.line) + ") says " +
                           plural(expected, "point") +
                           ", but the file goes on: expected the end of the file after point " +
                           std::to_string(expected));
    }
    if (count != 3) {
      throw TrackError(file, lines.number(),
                       "point " + std::to_string(k) + ": expected 3 numbers \"x y z\", got " +
                           plural(count, "value"));
    }
    const Vec3 p = read_sp_point(tokens, k, file, lines.number());
    curve.points.push_back(to_z_up(p, options.classic_up));
    point_lines.push_back(lines.number());
  }
  if (curve.points.size() < expected) {
    throw TrackError(file, curve.line,
                     "header says " + plural(expected, "point") + ", file has " +
                         std::to_string(curve.points.size()));
  }
  warn_repeated_points(
      curve.points, curve.uniform_spec(), file, "", [&](std::size_t i) { return point_lines[i]; },
      warnings);
  return curve;
}

// ---- Files and lists ----------------------------------------------------------------------

// What one top-level load shares across the lists it follows.
struct LoadContext {
  std::vector<fs::path> lists;  // the lists being read, outermost first (canonical paths)
  std::size_t files = 0;        // files opened so far
};

// What a track file must be before it is read: a regular file within the size limit. Returns
// its size.
std::uintmax_t check_file(const fs::path& path, const LoadOptions& options) {
  const std::string file = path.string();
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found) {
    throw TrackError(file, 0, "cannot open the track file: no such file");
  }
  if (ec) throw TrackError(file, 0, "cannot open the track file: " + ec.message());
  if (fs::is_directory(status)) {
    throw TrackError(file, 0, "cannot read a directory: expected a track file (.sp, .json, list)");
  }
  if (!fs::is_regular_file(status)) {
    throw TrackError(file, 0, "not a regular file: expected a track file (.sp, .json, list)");
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw TrackError(file, 0, "cannot read the track file's size: " + ec.message());
  if (size > options.max_file_bytes) {
    throw TrackError(file, 0,
                     "the file is " + std::to_string(size) + " bytes, more than the limit of " +
                         std::to_string(options.max_file_bytes) + " (LoadOptions::max_file_bytes)" +
                         std::string(track_text::kSplitFile));
  }
  return size;
}

std::string read_file(const fs::path& path, const LoadOptions& options) {
  const std::string file = path.string();
  const std::uintmax_t size = check_file(path, options);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TrackError(file, 0, "cannot open the track file for reading");
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (in.bad()) throw TrackError(file, 0, "reading the track file failed");
  // A file that shrank since file_size() ends early; what was read is all there is.
  text.resize(static_cast<std::size_t>(in.gcount()));
  return text;
}

fs::path canonical_or_same(const fs::path& path) {
  std::error_code ec;
  fs::path canonical = fs::weakly_canonical(path, ec);
  return ec ? path.lexically_normal() : canonical;
}

// Drops "." steps ("./a.sp" -> "a.sp") for tidier messages; ".." stays, since dropping it
// lexically could change which file a path names when a symlink is involved.
fs::path without_dot_steps(const fs::path& path) {
  fs::path out;
  for (const fs::path& step : path) {
    if (step != ".") out /= step;
  }
  return out.empty() ? path : out;
}

// The file a list's entry names, checked at the entry's line: that it exists, and for another
// list that it neither closes a cycle nor nests too deep.
fs::path resolve_entry(std::string_view token, const std::string& file, std::size_t line,
                       const LoadContext& context) {
  const fs::path entry(token);
  // Relative to the list's own folder: the course's track.txt lists "splines/x.sp" beside
  // itself (the starter resolved against the working directory, which only works when run
  // from that folder).
  const fs::path folder = fs::path(file).parent_path();
  const fs::path resolved = without_dot_steps(entry.is_absolute() ? entry : folder / entry);
  std::error_code ec;
  if (fs::status(resolved, ec).type() == fs::file_type::not_found) {
    std::uint64_t number = 0;
    const bool looks_numeric = parse_count(token, number) == IntegerStatus::Ok;
    throw TrackError(file, line,
                     "listed file " + quote(token) + " not found (looked for " +
                         quote(resolved.string()) + "; paths are relative to the list's folder)" +
                         (looks_numeric ? "; is this a .sp file? name it *.sp" : ""));
  }
  const std::string extension = lower(resolved.extension().string());
  if (extension == ".sp" || extension == ".json") return resolved;
  // Another list: stop cycles and deep nesting here, at the line that has to change.
  const fs::path canonical = canonical_or_same(resolved);
  if (std::find(context.lists.begin(), context.lists.end(), canonical) != context.lists.end()) {
    std::string chain;
    for (const fs::path& list : context.lists) chain += list.filename().string() + " -> ";
    throw TrackError(file, line,
                     "listed file " + quote(token) +
                         " is a track list already being read: the lists include themselves (" +
                         chain + canonical.filename().string() + ")");
  }
  if (context.lists.size() >= kMaxListDepth) {
    throw TrackError(file, line,
                     "track lists nest more than " + std::to_string(kMaxListDepth) +
                         " deep here (listing " + quote(token) +
                         "): flatten the lists (name the files in fewer levels of lists)");
  }
  return resolved;
}

Track load_any(const fs::path& path, const LoadOptions& options, LoadContext& context);

Track parse_list_impl(std::string_view text, const std::string& file, const LoadOptions& options,
                      LoadContext& context) {
  track_text::check_size(text, file, options);
  text = track_text::strip_bom(text);
  Tokens tokens(text);
  std::string_view token;
  if (!tokens.next(token)) {
    throw TrackError(file, 1, "the track list is empty: expected the number of files it names");
  }
  const std::size_t header_line = tokens.line();
  std::uint64_t n = 0;
  if (parse_count(token, n) != IntegerStatus::Ok) {
    throw TrackError(
        file, header_line,
        "expected the number of files the list names (a whole number >= 1), got " + quote(token));
  }
  if (n == 0) throw TrackError(file, header_line, "the list names 0 files; expected at least one");

  Track track;
  track.name = fs::path(file).stem().string();
  for (std::uint64_t k = 1; k <= n; ++k) {
    if (!tokens.next(token)) {
      throw TrackError(file, header_line,
                       "the list says " + plural(static_cast<std::size_t>(n), "file") +
                           ", it names " + std::to_string(k - 1));
    }
    const fs::path resolved = resolve_entry(token, file, tokens.line(), context);
    // An error inside a listed file names that file and its line, where it has to be fixed.
    Track part = load_any(resolved, options, context);
    for (Curve& curve : part.curves) track.curves.push_back(std::move(curve));
    for (TrackWarning& warning : part.warnings) track.warnings.push_back(std::move(warning));
  }
  if (tokens.next(token)) {
    throw TrackError(file, tokens.line(),
                     "the list says " + plural(static_cast<std::size_t>(n), "file") +
                         ", but it goes on with " + quote(token) +
                         ": expected the end of the file after the " + std::to_string(n) +
                         track_text::ordinal_suffix(static_cast<std::size_t>(n)) + " path");
  }
  return track;
}

Track parse_list_in_context(std::string_view text, const std::string& file,
                            const LoadOptions& options, LoadContext& context) {
  context.lists.push_back(canonical_or_same(fs::path(file)));
  Track track = parse_list_impl(text, file, options, context);
  context.lists.pop_back();
  return track;
}

Track load_any(const fs::path& path, const LoadOptions& options, LoadContext& context) {
  const std::string file = path.string();
  if (++context.files > kMaxFilesPerLoad) {
    throw TrackError(file, 0,
                     "the track lists name more than " + std::to_string(kMaxFilesPerLoad) +
                         " files in all: put several curves in one .json track");
  }
  const std::string extension = lower(path.extension().string());
  if (extension == ".json") {
    // Streamed: a large file's text is never in memory whole, only its points (a 1e7-point
    // file needs about 320 MB instead of 2.2 GB). Invalid JSON is read again as text, whose
    // reader says why and where.
    check_file(path, options);
    std::vector<char> buffer(kStreamBufferBytes);
    std::ifstream in;
    in.rdbuf()->pubsetbuf(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    in.open(path, std::ios::binary);
    if (!in) throw TrackError(file, 0, "cannot open the track file for reading");
    if (std::optional<Track> track = read_json_track(in, file, options)) return std::move(*track);
  }
  const std::string text = read_file(path, options);
  if (extension == ".sp") {
    Track track;
    track.name = path.stem().string();
    track.curves.push_back(parse_sp_impl(text, file, options, track.warnings));
    return track;
  }
  if (extension == ".json") return parse_json_track(text, file, options);
  return parse_list_in_context(text, file, options, context);
}

}  // namespace

Curve parse_sp(std::string_view text, const std::string& file, const LoadOptions& options) {
  std::vector<TrackWarning> warnings;
  return parse_sp_impl(text, file, options, warnings);
}

Curve parse_sp(std::string_view text, const std::string& file, const LoadOptions& options,
               std::vector<TrackWarning>& warnings) {
  return parse_sp_impl(text, file, options, warnings);
}

Track parse_track_list(std::string_view text, const std::string& file, const LoadOptions& options) {
  LoadContext context;
  return parse_list_in_context(text, file, options, context);
}

Track load_track(const std::filesystem::path& path, const LoadOptions& options) {
  LoadContext context;
  return load_any(path, options, context);
}

}  // namespace vks
