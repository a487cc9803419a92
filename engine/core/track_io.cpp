// The track loaders (.sp, track lists, native JSON) and the JSON writer.
//
// Every input is untrusted: sizes are checked before anything is allocated from them, each
// token is parsed with std::from_chars (locale independent, no silent partial parses) and
// every failure is a TrackError naming the file, the 1-based line and what was expected.
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <system_error>
#include <unordered_map>
#include <utility>

#include "core/catmull_rom_param.hpp"
#include "core/error.hpp"
#include "core/track.hpp"

namespace vks {

namespace fs = std::filesystem;

TrackError::TrackError(std::string file, std::size_t line, std::string message)
    : std::runtime_error(file + ":" + std::to_string(line) + ": " + message),
      file_(std::move(file)),
      line_(line),
      message_(std::move(message)) {}

Vec3 to_z_up(const Vec3& point, UpAxis up) {
  // y-up (x, y, z) -> z-up (x, -z, y): the y-up "up" becomes z, and the y-up z axis (toward
  // the viewer) becomes -y, keeping the frame right-handed.
  return up == UpAxis::Y ? Vec3(point.x, -point.z, point.y) : point;
}

namespace {

using Json = nlohmann::json;

// "0 0 0\n" is the shortest a point line can be, so a file of B bytes holds at most B / 6 + 1
// points: reserving more than that would let a lying header allocate for nothing.
constexpr std::size_t kMinBytesPerPoint = 6;
// Track lists may name lists; deeper nesting than this is a cycle or a mistake.
constexpr std::size_t kMaxListDepth = 8;
// All the files one load may open through lists, so that a few small lists naming each other
// many times cannot make the load exponential.
constexpr std::size_t kMaxFilesPerLoad = 4096;
// Repeated-point warnings listed per curve; the rest are summarised in one more warning.
constexpr std::size_t kMaxDuplicateWarnings = 10;
// Tokens echoed in messages are cut to this many characters.
constexpr std::size_t kMaxEcho = 40;
constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";

std::string quote(std::string_view token) {
  if (token.size() <= kMaxEcho) return "'" + std::string(token) + "'";
  return "'" + std::string(token.substr(0, kMaxEcho)) + "...'";
}

std::string ordinal_suffix(std::size_t n) {
  if (n % 100 >= 11 && n % 100 <= 13) return "th";
  switch (n % 10) {
    case 1:
      return "st";
    case 2:
      return "nd";
    case 3:
      return "rd";
    default:
      return "th";
  }
}

std::string plural(std::size_t n, std::string_view word) {
  return std::to_string(n) + " " + std::string(word) + (n == 1 ? "" : "s");
}

std::string lower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::string_view strip_bom(std::string_view text) {
  return text.starts_with(kUtf8Bom) ? text.substr(kUtf8Bom.size()) : text;
}

bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}
bool is_space(char c) {
  return is_blank(c) || c == '\n';
}

bool all_space(std::string_view text) {
  return std::all_of(text.begin(), text.end(), is_space);
}

std::size_t line_at(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  return 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + offset, '\n'));
}

void check_size(std::string_view text, const std::string& file, const LoadOptions& options) {
  if (text.size() > options.max_file_bytes) {
    throw TrackError(file, 0,
                     "the file is " + std::to_string(text.size()) +
                         " bytes, more than the limit of " +
                         std::to_string(options.max_file_bytes) + " (LoadOptions::max_file_bytes)");
  }
}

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

// ---- Repeated points ----------------------------------------------------------------------

// Warns about consecutive equal points (zero tangents, zero-length segments). For Hermite the
// list interleaves positions and tangents, so only consecutive positions are compared.
// `line_of(i)` gives the line of point i (0-based).
template <typename LineOf>
void warn_repeats(const std::vector<Vec3>& points, const CurveSpec& spec, const std::string& file,
                  const std::string& prefix, LineOf line_of, std::vector<TrackWarning>& warnings) {
  const std::size_t n = points.size();
  const bool hermite = spec.basis == BasisType::Hermite;
  const std::size_t step = hermite ? 2 : 1;
  if (n < 2 * step) return;
  std::size_t listed = 0;
  std::size_t unlisted = 0;
  std::size_t first_unlisted_line = 0;
  // Pairs (i - step, i); a closed curve also pairs its last position with its first.
  const std::size_t last = hermite ? (n / 2 - 1) * 2 : n - 1;
  const std::size_t positions = last / step + 1;
  // With two positions the wrap pair is the same pair again.
  const std::size_t pairs = positions - 1 + (spec.closed && positions > 2 ? 1 : 0);
  for (std::size_t k = 1; k <= pairs; ++k) {
    const bool wrap = k * step > last;
    const std::size_t cur = wrap ? 0 : k * step;
    const std::size_t prev = wrap ? last : cur - step;
    if (points[cur] != points[prev]) continue;
    // The repeating point is the later one in the file; for the wrap that is the last.
    const std::size_t at = wrap ? prev : cur;
    const std::size_t other = wrap ? cur : prev;
    if (listed == kMaxDuplicateWarnings) {
      if (unlisted++ == 0) first_unlisted_line = line_of(at);
      continue;
    }
    ++listed;
    std::string message;
    if (hermite) {
      message = "position " + std::to_string(at / 2 + 1) + " (point " + std::to_string(at + 1) +
                ") repeats position " + std::to_string(other / 2 + 1) + " (point " +
                std::to_string(other + 1) + ")" +
                (wrap ? " (the curve is closed, so they are neighbours)" : "") +
                ": zero-length segment there";
    } else {
      message = "point " + std::to_string(at + 1) + " repeats point " + std::to_string(other + 1) +
                (wrap ? " (the curve is closed, so they are neighbours)" : "") +
                ": zero tangent there";
    }
    warnings.push_back({file, line_of(at), prefix + message});
  }
  if (unlisted > 0) {
    warnings.push_back({file, first_unlisted_line,
                        prefix + std::to_string(unlisted) + " more repeated points not listed"});
  }
}

// ---- .sp ----------------------------------------------------------------------------------

Curve parse_sp_impl(std::string_view text, const std::string& file, const LoadOptions& options,
                    std::vector<TrackWarning>& warnings) {
  check_size(text, file, options);
  text = strip_bom(text);
  Curve curve;
  curve.name = fs::path(file).stem().string();
  curve.file = file;

  Lines lines(text);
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
                       std::to_string(options.max_points) + " (LoadOptions::max_points)");
  }
  if (n == 0) throw header_error("says 0 points; a spline file needs at least one");
  const std::size_t expected = static_cast<std::size_t>(n);
  curve.points.reserve(std::min(expected, text.size() / kMinBytesPerPoint + 1));

  std::vector<std::size_t> point_lines;  // for the repeated-point warnings
  point_lines.reserve(curve.points.capacity());
  static constexpr std::array<const char*, 3> kAxes = {"x", "y", "z"};
  while (lines.next(line)) {
    count = split_line(line, tokens);
    if (count == 0) continue;  // blank lines (trailing ones occur in the course files)
    const std::size_t k = curve.points.size() + 1;
    if (k > expected) {
      throw TrackError(file, lines.number(),
                       "header (line " + std::to_string(curve.line) + ") says " +
                           plural(expected, "point") +
                           ", but the file goes on: expected the end of the file after point " +
                           std::to_string(expected));
    }
    const std::string where = "point " + std::to_string(k) + ": ";
    if (count != 3) {
      throw TrackError(file, lines.number(),
                       where + "expected 3 numbers \"x y z\", got " + plural(count, "value"));
    }
    Vec3 p{};
    for (int axis = 0; axis < 3; ++axis) {
      const std::string_view token = tokens[static_cast<std::size_t>(axis)];
      const std::string name = kAxes[static_cast<std::size_t>(axis)];
      switch (parse_double(token, p[axis])) {
        case NumberStatus::Ok:
          break;
        case NumberStatus::NotANumber:
          throw TrackError(file, lines.number(),
                           where + "expected a number for " + name + ", got " + quote(token));
        case NumberStatus::OutOfRange:
          throw TrackError(file, lines.number(),
                           where + name + " = " + quote(token) + " is out of range for a double");
        case NumberStatus::NotFinite:
          throw TrackError(
              file, lines.number(),
              where + "expected a finite number for " + name + ", got " + quote(token));
      }
    }
    curve.points.push_back(to_z_up(p, options.classic_up));
    point_lines.push_back(lines.number());
  }
  if (curve.points.size() < expected) {
    throw TrackError(file, curve.line,
                     "header says " + plural(expected, "point") + ", file has " +
                         std::to_string(curve.points.size()));
  }
  warn_repeats(
      curve.points, curve.spec, file, "", [&](std::size_t i) { return point_lines[i]; }, warnings);
  return curve;
}

// ---- Files and lists ----------------------------------------------------------------------

// What one top-level load shares across the lists it follows.
struct LoadContext {
  std::vector<fs::path> lists;  // the lists being read, outermost first (canonical paths)
  std::size_t files = 0;        // files opened so far
};

std::string read_file(const fs::path& path, const LoadOptions& options) {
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
                         std::to_string(options.max_file_bytes) + " (LoadOptions::max_file_bytes)");
  }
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

Track load_any(const fs::path& path, const LoadOptions& options, LoadContext& context);

Track parse_list_impl(std::string_view text, const std::string& file, const LoadOptions& options,
                      LoadContext& context) {
  check_size(text, file, options);
  text = strip_bom(text);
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
  const fs::path folder = fs::path(file).parent_path();
  for (std::uint64_t k = 1; k <= n; ++k) {
    if (!tokens.next(token)) {
      throw TrackError(file, header_line,
                       "the list says " + plural(static_cast<std::size_t>(n), "file") +
                           ", it names " + std::to_string(k - 1));
    }
    const std::size_t line = tokens.line();
    const fs::path entry(token);
    // Relative to the list's own folder: the course's track.txt lists "splines/x.sp" beside
    // itself (the starter resolved against the working directory, which only works when run
    // from that folder).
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
    if (extension != ".sp" && extension != ".json") {
      // Another list: stop cycles and deep nesting here, at the line that has to change.
      const fs::path canonical = canonical_or_same(resolved);
      if (std::find(context.lists.begin(), context.lists.end(), canonical) != context.lists.end()) {
        std::string chain;
        for (const fs::path& list : context.lists) chain += list.filename().string() + " -> ";
        throw TrackError(file, line,
                         "listed file " + quote(token) +
                             " is a track list already being read: the lists include "
                             "themselves (" +
                             chain + canonical.filename().string() + ")");
      }
      if (context.lists.size() >= kMaxListDepth) {
        throw TrackError(file, line,
                         "track lists nest more than " + std::to_string(kMaxListDepth) +
                             " deep here (listing " + quote(token) + ")");
      }
    }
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
                         ordinal_suffix(static_cast<std::size_t>(n)) + " path");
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

Track parse_json_impl(std::string_view text, const std::string& file, const LoadOptions& options);

Track load_any(const fs::path& path, const LoadOptions& options, LoadContext& context) {
  const std::string file = path.string();
  if (++context.files > kMaxFilesPerLoad) {
    throw TrackError(
        file, 0,
        "the track lists name more than " + std::to_string(kMaxFilesPerLoad) + " files in all");
  }
  const std::string text = read_file(path, options);
  const std::string extension = lower(path.extension().string());
  if (extension == ".sp") {
    Track track;
    track.name = path.stem().string();
    track.curves.push_back(parse_sp_impl(text, file, options, track.warnings));
    return track;
  }
  if (extension == ".json") return parse_json_impl(text, file, options);
  return parse_list_in_context(text, file, options, context);
}

// nlohmann writes doubles in a form that parses back to the same bits (and -0.0 as "-0.0");
// invalid UTF-8 in names is replaced rather than thrown on.
std::string json_value(const Json& value) {
  return value.dump(-1, ' ', false, Json::error_handler_t::replace);
}

// ---- NURBS ---------------------------------------------------------------------------------

constexpr std::string_view kNurbsBasisName = "nurbs";
// make_periodic_nurbs's minimum: fewer points enclose nothing.
constexpr std::size_t kMinClosedNurbsPoints = 3;

std::string_view knot_form_name(KnotForm form) {
  switch (form) {
    case KnotForm::Clamped:
      return "clamped";
    case KnotForm::Uniform:
      return "uniform";
    case KnotForm::Periodic:
      return "periodic";
    case KnotForm::Explicit:
      break;
  }
  return "explicit";
}

// The curve a "basis": "nurbs" Curve describes; SplineError when it cannot form one.
NurbsCurve build_nurbs(const Curve& curve) {
  const NurbsParams& params = *curve.nurbs;
  const int p = params.degree;
  const std::size_t n = curve.points.size();
  if (curve.spec.closed) {
    if (params.knots == KnotForm::Clamped || params.knots == KnotForm::Uniform) {
      throw SplineError("a closed NURBS has periodic knots, not \"" +
                        std::string(knot_form_name(params.knots)) + "\"");
    }
    if (params.knots == KnotForm::Explicit) {
      // An empty list would read as make_periodic_nurbs's uniform default.
      if (auto error = periodic_knots_error(p, n, curve.knots)) throw SplineError(*error);
      return make_periodic_nurbs(p, curve.points, curve.weights, curve.knots);
    }
    return make_periodic_nurbs(p, curve.points, curve.weights);
  }
  if (params.knots == KnotForm::Periodic) {
    throw SplineError("periodic knots need a closed curve (\"closed\": true)");
  }
  if (auto error = nurbs_degree_error(p, n)) throw SplineError(*error);
  std::vector<double> knots = params.knots == KnotForm::Explicit  ? curve.knots
                              : params.knots == KnotForm::Clamped ? clamped_knots(p, n)
                                                                  : uniform_knots(p, n);
  return NurbsCurve(p, curve.points, curve.weights, std::move(knots));
}

// ---- JSON ---------------------------------------------------------------------------------

std::string escape_pointer_token(std::string_view key) {
  std::string out;
  for (char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

// Where the values of a valid JSON text start, so that schema errors can name a line
// (nlohmann's DOM keeps no positions). Keeps the values down to depth 3 by JSON pointer
// (the top keys, the curves, their keys) and the elements of arrays at depth 3 by index
// (points, knots, weights: one number each); deeper values report their parent's line.
class JsonLines {
 public:
  explicit JsonLines(std::string_view text) { scan(text); }

  std::size_t line(std::string pointer) const {
    while (true) {
      if (const auto it = values_.find(pointer); it != values_.end()) return it->second;
      const std::size_t slash = pointer.rfind('/');
      if (slash == std::string::npos) return 1;
      std::string parent = pointer.substr(0, slash);
      if (const auto it = elements_.find(parent); it != elements_.end()) {
        std::size_t index = 0;
        const std::string_view digits = std::string_view(pointer).substr(slash + 1);
        const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
        if (ec == std::errc() && index < it->second.size()) return it->second[index];
      }
      pointer = std::move(parent);
    }
  }

 private:
  static constexpr std::size_t kKeptDepth = 3;

  struct Frame {
    bool object;
    std::string pointer;  // empty below kKeptDepth, where it is not needed
    std::size_t count = 0;
  };

  // The text was accepted by nlohmann, so this walk only needs to be correct for valid JSON;
  // on anything unexpected it stops, leaving the remaining values at their parents' lines.
  // Iterative, so that deep nesting cannot overflow the stack.
  void scan(std::string_view text) {
    std::vector<Frame> stack;
    std::size_t pos = 0;
    std::size_t line_number = 1;
    const auto skip_space = [&] {
      for (; pos < text.size(); ++pos) {
        const char c = text[pos];
        if (c == '\n') {
          ++line_number;
        } else if (c != ' ' && c != '\t' && c != '\r') {
          break;
        }
      }
    };
    const auto skip_string = [&] {  // at the opening quote; returns the raw contents
      const std::size_t start = ++pos;
      while (pos < text.size() && text[pos] != '"') pos += text[pos] == '\\' ? 2 : 1;
      const std::string_view contents = text.substr(start, std::min(pos, text.size()) - start);
      ++pos;
      return contents;
    };
    const auto value = [&](std::string pointer) {
      skip_space();
      if (pos >= text.size()) return false;
      const std::size_t depth = stack.size();
      if (depth <= kKeptDepth) {
        values_[pointer] = line_number;
      } else if (depth == kKeptDepth + 1 && !stack.back().object) {
        elements_[stack.back().pointer].push_back(line_number);
      }
      const char c = text[pos];
      if (c == '{' || c == '[') {
        stack.push_back({c == '{', depth <= kKeptDepth ? std::move(pointer) : std::string()});
        ++pos;
      } else if (c == '"') {
        skip_string();
      } else {
        while (pos < text.size() && !is_space(text[pos]) && text[pos] != ',' && text[pos] != ']' &&
               text[pos] != '}') {
          ++pos;
        }
      }
      return true;
    };

    if (!value("")) return;
    while (!stack.empty()) {
      skip_space();
      if (pos >= text.size()) return;
      if (text[pos] == '}' || text[pos] == ']') {
        stack.pop_back();
        ++pos;
        continue;
      }
      if (text[pos] == ',') {
        ++pos;
        skip_space();
        if (pos >= text.size()) return;
      }
      Frame& top = stack.back();
      const bool keep = stack.size() <= kKeptDepth;
      std::string child;
      if (top.object) {
        if (text[pos] != '"') return;
        const std::string_view key = skip_string();
        skip_space();
        if (pos >= text.size() || text[pos] != ':') return;
        ++pos;
        if (keep) child = top.pointer + "/" + escape_pointer_token(key);
      } else if (keep) {
        child = top.pointer + "/" + std::to_string(top.count);
      }
      ++top.count;
      if (!value(std::move(child))) return;
    }
  }

  std::unordered_map<std::string, std::size_t> values_;
  std::unordered_map<std::string, std::vector<std::size_t>> elements_;
};

// nlohmann's what() is "[json.exception.parse_error.101] parse error at line 2, column 6:
// syntax error ..."; the line is reported separately, so keep the part after the position.
std::string json_reason(const char* what) {
  const std::string_view text(what);
  const std::size_t column = text.find("column ");
  const std::size_t colon = text.find(": ", column == std::string_view::npos ? 0 : column);
  if (colon != std::string_view::npos) return std::string(text.substr(colon + 2));
  const std::size_t bracket = text.find("] ");
  return std::string(bracket == std::string_view::npos ? text : text.substr(bracket + 2));
}

std::string_view type_name(const Json& value) {
  if (value.is_number()) return "a number";
  if (value.is_string()) return "a string";
  if (value.is_boolean()) return "a boolean";
  if (value.is_array()) return "an array";
  if (value.is_object()) return "an object";
  return "null";
}

// Reads the schema out of nlohmann's DOM, naming the line of whatever is wrong.
class JsonTrackReader {
 public:
  JsonTrackReader(std::string_view text, const std::string& file, const LoadOptions& options)
      : file_(file), options_(options), lines_(text) {}

  Track read(const Json& root) {
    if (!root.is_object()) {
      fail("", std::string("expected a JSON object {\"format\": \"") + std::string(kTrackFormat) +
                   "\", ...} at the top, got " + std::string(type_name(root)));
    }
    check_keys(root, "", "at the top level", {"format", "version", "name", "up", "curves"});

    const Json* format = find(root, "format");
    if (format == nullptr) {
      fail("", "missing \"format\": \"" + std::string(kTrackFormat) + "\"");
    }
    if (!format->is_string() || format->get<std::string>() != kTrackFormat) {
      fail("/format",
           "\"format\" must be \"" + std::string(kTrackFormat) + "\", got " + describe(*format));
    }
    const Json* version = find(root, "version");
    const std::string reads = "this loader reads version " + std::to_string(kTrackFormatVersion);
    if (version == nullptr) fail("", "missing \"version\" (" + reads + ")");
    if (!version->is_number_integer()) {
      fail("/version",
           "\"version\" must be a whole number (" + reads + "), got " + describe(*version));
    }
    // Parsed non-negative integers are unsigned in nlohmann; compare without narrowing.
    const bool below_one = version->is_number_unsigned() ? version->get<std::uint64_t>() < 1
                                                         : version->get<std::int64_t>() < 1;
    if (below_one) {
      fail("/version", "version " + describe(*version) + " does not exist (" + reads + ")");
    }
    if (version->get<std::uint64_t>() > static_cast<std::uint64_t>(kTrackFormatVersion)) {
      fail("/version",
           "version " + describe(*version) + " is newer than this loader (" + reads + ")");
    }

    Track track;
    track.name = fs::path(file_).stem().string();
    if (const Json* name = find(root, "name")) track.name = string_at(*name, "/name", "\"name\"");
    UpAxis up = UpAxis::Z;
    if (const Json* axis = find(root, "up")) {
      const std::string value = lower(string_at(*axis, "/up", "\"up\""));
      if (value == "y") {
        up = UpAxis::Y;
      } else if (value != "z") {
        fail("/up", "\"up\" must be \"z\" or \"y\", got " + describe(*axis));
      }
    }

    const Json* curves = find(root, "curves");
    if (curves == nullptr) fail("", "missing \"curves\": [{\"points\": [[x, y, z], ...]}, ...]");
    if (!curves->is_array()) {
      fail("/curves", "\"curves\" must be an array of curve objects, got " + describe(*curves));
    }
    if (curves->empty()) fail("/curves", "\"curves\" is empty: a track needs at least one curve");
    track.curves.reserve(curves->size());
    for (std::size_t i = 0; i < curves->size(); ++i) {
      track.curves.push_back(read_curve((*curves)[i], i, up, track.warnings));
    }
    return track;
  }

 private:
  [[noreturn]] void fail(const std::string& pointer, const std::string& message) const {
    throw TrackError(file_, lines_.line(pointer), message);
  }

  static const Json* find(const Json& object, const char* key) {
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
  }

  // A short description of a value for messages: strings and numbers by value, else the type.
  static std::string describe(const Json& value) {
    if (value.is_string()) return quote(value.get<std::string>());
    if (value.is_number() || value.is_boolean()) return value.dump();
    return std::string(type_name(value));
  }

  void check_keys(const Json& object, const std::string& pointer, const std::string& where,
                  std::initializer_list<std::string_view> known) const {
    for (const auto& item : object.items()) {
      if (std::find(known.begin(), known.end(), item.key()) != known.end()) continue;
      std::string list;
      for (std::string_view key : known) list += (list.empty() ? "" : ", ") + std::string(key);
      fail(pointer + "/" + escape_pointer_token(item.key()),
           "unknown key " + quote(item.key()) + " " + where + " (known: " + list + ")");
    }
  }

  std::string string_at(const Json& value, const std::string& pointer,
                        const std::string& what) const {
    if (!value.is_string()) fail(pointer, what + " must be a string, got " + describe(value));
    return value.get<std::string>();
  }

  double number_at(const Json& value, const std::string& pointer, const std::string& what) const {
    if (!value.is_number()) fail(pointer, what + " must be a number, got " + describe(value));
    const double number = value.get<double>();
    // JSON has no NaN or Inf, and nlohmann rejects overflowing literals; checked anyway so
    // that no non-finite value can come out of this reader.
    if (!std::isfinite(number)) fail(pointer, what + " must be a finite number");
    return number;
  }

  const Json& array_at(const Json& curve, const char* key, const std::string& pointer,
                       const std::string& prefix, const char* form) const {
    const Json& value = curve.at(key);
    if (!value.is_array()) {
      fail(pointer,
           prefix + "\"" + key + "\" must be an array " + form + ", got " + describe(value));
    }
    return value;
  }

  Curve read_curve(const Json& object, std::size_t index, UpAxis up,
                   std::vector<TrackWarning>& warnings) const {
    const std::string pointer = "/curves/" + std::to_string(index);
    std::string prefix = "curve " + std::to_string(index + 1) + ": ";
    if (!object.is_object()) {
      fail(pointer, prefix + "expected a curve object {\"points\": [[x, y, z], ...], ...}, got " +
                        describe(object));
    }
    Curve curve;
    curve.file = file_;
    curve.line = lines_.line(pointer);
    curve.name = "curve " + std::to_string(index + 1);
    if (const Json* name = find(object, "name")) {
      curve.name = string_at(*name, pointer + "/name", prefix + "\"name\"");
      prefix = "curve " + std::to_string(index + 1) + " (" + quote(curve.name) + "): ";
    }
    check_keys(
        object, pointer, "in " + prefix.substr(0, prefix.size() - 2),
        {"name", "basis", "tension", "closed", "alpha", "points", "degree", "knots", "weights"});

    if (const Json* basis = find(object, "basis")) {
      const std::string name = string_at(*basis, pointer + "/basis", prefix + "\"basis\"");
      if (lower(name) == kNurbsBasisName) {
        curve.nurbs = NurbsParams{};
      } else {
        const std::optional<BasisType> parsed = parse_basis(name);
        if (!parsed) {
          fail(pointer + "/basis", prefix + "unknown basis " + quote(name) +
                                       " (valid: " + basis_name_list() + ", " +
                                       std::string(kNurbsBasisName) + ")");
        }
        curve.spec.basis = *parsed;
      }
      curve.spec_from_file = true;
    }
    if (const Json* tension = find(object, "tension")) {
      if (curve.nurbs) {
        fail(pointer + "/tension",
             prefix + "\"tension\" has no meaning for a NURBS curve (it is Catmull-Rom's)");
      }
      curve.spec.tension = number_at(*tension, pointer + "/tension", prefix + "\"tension\"");
    }
    if (const Json* closed = find(object, "closed")) {
      if (!closed->is_boolean()) {
        fail(pointer + "/closed",
             prefix + "\"closed\" must be true or false, got " + describe(*closed));
      }
      curve.spec.closed = closed->get<bool>();
    }
    if (const Json* degree = find(object, "degree")) {
      const bool integer = degree->is_number_integer();
      // A huge unsigned value reads back negative here, which the range check refuses.
      const std::int64_t value = integer ? degree->get<std::int64_t>() : 0;
      if (curve.nurbs) {
        if (!integer || value < 1 || value > kMaxNurbsDegree) {
          fail(pointer + "/degree", prefix + "\"degree\" must be a whole number from 1 to " +
                                        std::to_string(kMaxNurbsDegree) + ", got " +
                                        describe(*degree));
        }
        curve.nurbs->degree = static_cast<int>(value);
      } else if (!integer || value != 3) {
        fail(pointer + "/degree",
             prefix + "\"degree\" must be 3 (every uniform basis is cubic; \"basis\": \"" +
                 std::string(kNurbsBasisName) + "\" takes 1 to " + std::to_string(kMaxNurbsDegree) +
                 "), got " + describe(*degree));
      }
    }
    if (const Json* alpha = find(object, "alpha")) {
      const std::string at = pointer + "/alpha";
      if (curve.nurbs || curve.spec.basis != BasisType::CatmullRom) {
        fail(at, prefix + "\"alpha\" is for catmull-rom curves only");
      }
      curve.alpha = number_at(*alpha, at, prefix + "\"alpha\"");
      if (!(curve.alpha >= 0.0 && curve.alpha <= 1.0)) {
        fail(at,
             prefix + "\"alpha\" must be from 0 (uniform) to 1 (chordal), got " + describe(*alpha));
      }
      if (curve.alpha > 0.0 && curve.spec.tension != kDefaultTension) {
        fail(at, prefix + "\"alpha\" " + describe(*alpha) +
                     " has no tension: \"tension\" must be absent or 0.5, got " +
                     json_value(curve.spec.tension));
      }
    }

    if (find(object, "points") == nullptr) {
      fail(pointer, prefix + "missing \"points\": [[x, y, z], ...]");
    }
    const std::string points_pointer = pointer + "/points";
    const Json& points = array_at(object, "points", points_pointer, prefix, "of [x, y, z]");
    if (points.empty()) fail(points_pointer, prefix + "\"points\" is empty");
    if (points.size() > options_.max_points) {
      fail(points_pointer, prefix + "has " + std::to_string(points.size()) +
                               " points, more than the limit of " +
                               std::to_string(options_.max_points) + " (LoadOptions::max_points)");
    }
    curve.points.reserve(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) {
      const Json& point = points[k];
      const std::string at = points_pointer + "/" + std::to_string(k);
      const std::string where = prefix + "point " + std::to_string(k + 1);
      if (!point.is_array() || point.size() != 3) {
        fail(at, where + ": expected [x, y, z] (3 numbers), got " +
                     (point.is_array() ? "an array of " + plural(point.size(), "value")
                                       : describe(point)));
      }
      static constexpr std::array<const char*, 3> kAxes = {"x", "y", "z"};
      Vec3 p{};
      for (std::size_t axis = 0; axis < 3; ++axis) {
        p[static_cast<int>(axis)] = number_at(point[axis], at, where + " " + kAxes[axis]);
      }
      curve.points.push_back(to_z_up(p, up));
    }

    if (const Json* form = find(object, "knots");
        form != nullptr && curve.nurbs && form->is_string()) {
      const std::string at = pointer + "/knots";
      const std::string name = lower(form->get<std::string>());
      if (name == "clamped") {
        curve.nurbs->knots = KnotForm::Clamped;
      } else if (name == "uniform") {
        curve.nurbs->knots = KnotForm::Uniform;
      } else if (name == "periodic") {
        curve.nurbs->knots = KnotForm::Periodic;
      } else {
        fail(at, prefix + "unknown \"knots\" " + describe(*form) +
                     " (valid: \"clamped\", \"uniform\", \"periodic\" or an array of numbers)");
      }
    } else if (form != nullptr) {
      const std::string at = pointer + "/knots";
      const Json& knots =
          array_at(object, "knots", at, prefix,
                   curve.nurbs ? "of non-decreasing numbers, or \"clamped\", \"uniform\" or "
                                 "\"periodic\""
                               : "of non-decreasing numbers");
      curve.knots.reserve(knots.size());
      for (std::size_t k = 0; k < knots.size(); ++k) {
        const std::string where = prefix + "knot " + std::to_string(k + 1);
        const double knot = number_at(knots[k], at + "/" + std::to_string(k), where);
        if (!curve.knots.empty() && knot < curve.knots.back()) {
          fail(at + "/" + std::to_string(k),
               where + " is smaller than knot " + std::to_string(k) + ": knots must not decrease");
        }
        curve.knots.push_back(knot);
      }
      if (curve.nurbs) {
        curve.nurbs->knots = KnotForm::Explicit;
      } else {
        warnings.push_back(
            {file_, lines_.line(at),
             prefix + "\"knots\" are kept but not used: every basis here is uniform"});
      }
    } else if (curve.nurbs && curve.spec.closed) {
      curve.nurbs->knots = KnotForm::Periodic;
    }
    if (find(object, "weights") != nullptr) {
      const std::string at = pointer + "/weights";
      const Json& weights = array_at(object, "weights", at, prefix, "of positive numbers");
      if (weights.size() != curve.points.size()) {
        fail(at, prefix + "\"weights\" has " + plural(weights.size(), "value") + " for " +
                     plural(curve.points.size(), "point") + "; expected one per point");
      }
      curve.weights.reserve(weights.size());
      for (std::size_t k = 0; k < weights.size(); ++k) {
        const std::string where = prefix + "weight " + std::to_string(k + 1);
        const double weight = number_at(weights[k], at + "/" + std::to_string(k), where);
        if (weight <= 0.0) {
          fail(at + "/" + std::to_string(k), where + " must be positive, got " + weights[k].dump());
        }
        curve.weights.push_back(weight);
      }
      if (!curve.nurbs) {
        warnings.push_back(
            {file_, lines_.line(at),
             prefix + "\"weights\" are kept but not used: every basis here is polynomial"});
      }
    }

    if (curve.nurbs) {
      // Repeated control points are legal in a NURBS (they shape corners): no warning.
      check_nurbs(curve, pointer, prefix);
    } else {
      warn_repeats(
          curve.points, curve.spec, file_, prefix,
          [&](std::size_t i) { return lines_.line(points_pointer + "/" + std::to_string(i)); },
          warnings);
    }
    return curve;
  }

  // The checks that need the whole curve, each at the line of the key to change.
  void check_nurbs(const Curve& curve, const std::string& pointer,
                   const std::string& prefix) const {
    const NurbsParams& nurbs = *curve.nurbs;
    const std::size_t n = curve.points.size();
    const std::string knots_at = pointer + "/knots";
    if (curve.spec.closed) {
      if (n < kMinClosedNurbsPoints) {
        fail(pointer + "/points", prefix + "a closed NURBS needs at least " +
                                      std::to_string(kMinClosedNurbsPoints) +
                                      " control points, got " + std::to_string(n));
      }
      if (nurbs.knots == KnotForm::Clamped || nurbs.knots == KnotForm::Uniform) {
        fail(knots_at, prefix + "a closed NURBS has periodic knots: use \"periodic\" or the " +
                           std::to_string(n + 1) + " knots around the loop");
      }
      if (nurbs.knots == KnotForm::Explicit) {
        if (auto error = periodic_knots_error(nurbs.degree, n, curve.knots)) {
          fail(knots_at, prefix + "\"knots\": " + *error);
        }
      }
    } else {
      if (auto error = nurbs_degree_error(nurbs.degree, n)) {
        fail(pointer + "/degree", prefix + *error);
      }
      if (nurbs.knots == KnotForm::Periodic) {
        fail(knots_at, prefix + "\"knots\": \"periodic\" needs \"closed\": true");
      }
      if (nurbs.knots == KnotForm::Explicit) {
        if (auto error = knots_error(nurbs.degree, n, curve.knots)) {
          fail(knots_at, prefix + "\"knots\": " + *error);
        }
      }
    }
    // Whatever the checks above do not name (none known) still fails here, not later.
    try {
      (void)build_nurbs(curve);
    } catch (const SplineError& error) {
      fail(pointer, prefix + error.what());
    }
  }

  const std::string& file_;
  const LoadOptions& options_;
  JsonLines lines_;
};

Track parse_json_impl(std::string_view text, const std::string& file, const LoadOptions& options) {
  check_size(text, file, options);
  text = strip_bom(text);
  if (all_space(text)) {
    throw TrackError(file, 1,
                     "the file is empty: expected a JSON object {\"format\": \"" +
                         std::string(kTrackFormat) + "\", ...}");
  }
  Json root;
  try {
    root = Json::parse(text.data(), text.data() + text.size());
  } catch (const Json::parse_error& error) {
    // error.byte is the 1-based offset of the last character read.
    const std::size_t line = line_at(text, error.byte == 0 ? 0 : error.byte - 1);
    throw TrackError(file, line, "invalid JSON: " + json_reason(error.what()));
  } catch (const Json::exception& error) {
    // Number overflow ("1e999") comes as out_of_range, which carries no position: find the
    // literal it quotes.
    const std::string reason = json_reason(error.what());
    std::size_t line = 0;
    const std::size_t open = reason.find('\'');
    const std::size_t close = reason.rfind('\'');
    if (open != std::string::npos && close > open + 1) {
      const std::size_t at = text.find(reason.substr(open + 1, close - open - 1));
      if (at != std::string_view::npos) line = line_at(text, at);
    }
    throw TrackError(file, line, "invalid JSON: " + reason);
  }
  return JsonTrackReader(text, file, options).read(root);
}

// ---- Writing ------------------------------------------------------------------------------

}  // namespace

Curve parse_sp(std::string_view text, const std::string& file, const LoadOptions& options) {
  std::vector<TrackWarning> warnings;
  return parse_sp_impl(text, file, options, warnings);
}

Curve parse_sp(std::string_view text, const std::string& file, const LoadOptions& options,
               std::vector<TrackWarning>& warnings) {
  return parse_sp_impl(text, file, options, warnings);
}

Track parse_json_track(std::string_view text, const std::string& file, const LoadOptions& options) {
  return parse_json_impl(text, file, options);
}

Track parse_track_list(std::string_view text, const std::string& file, const LoadOptions& options) {
  LoadContext context;
  return parse_list_in_context(text, file, options, context);
}

Track load_track(const std::filesystem::path& path, const LoadOptions& options) {
  LoadContext context;
  return load_any(path, options, context);
}

Spline make_spline(const Curve& curve, const CurveSpec& spec) {
  if (curve.nurbs) {
    throw TrackError(curve.file, curve.line,
                     "curve " + quote(curve.name) + " is a NURBS of degree " +
                         std::to_string(curve.nurbs->degree) +
                         ": build it with make_nurbs (a uniform Spline cannot represent it)");
  }
  if (spec.basis == BasisType::CatmullRom && curve.alpha != 0.0) {
    throw TrackError(curve.file, curve.line,
                     "curve " + quote(curve.name) + " is a Catmull-Rom curve with alpha " +
                         json_value(curve.alpha) +
                         ": build it with make_catmull_rom (a uniform Spline would draw another "
                         "curve)");
  }
  try {
    return Spline(curve.points, spec);
  } catch (const SplineError& error) {
    throw TrackError(curve.file, curve.line, "curve " + quote(curve.name) + ": " + error.what());
  }
}

NurbsCurve make_nurbs(const Curve& curve) {
  if (!curve.nurbs) {
    throw TrackError(curve.file, curve.line,
                     "curve " + quote(curve.name) + " is not a NURBS (\"basis\": \"" +
                         std::string(kNurbsBasisName) + "\")");
  }
  try {
    return build_nurbs(curve);
  } catch (const SplineError& error) {
    throw TrackError(curve.file, curve.line, "curve " + quote(curve.name) + ": " + error.what());
  }
}

std::vector<Segment> make_catmull_rom(const Curve& curve) {
  if (curve.nurbs || curve.spec.basis != BasisType::CatmullRom) {
    throw TrackError(curve.file, curve.line,
                     "curve " + quote(curve.name) + " is not a catmull-rom curve");
  }
  try {
    return catmull_rom_segments(curve.points, curve.alpha, curve.spec.closed);
  } catch (const SplineError& error) {
    throw TrackError(curve.file, curve.line, "curve " + quote(curve.name) + ": " + error.what());
  }
}

std::string to_json(const Track& track) {
  // Refuse what load_track would refuse, rather than write a file that cannot be read back.
  if (track.curves.empty()) {
    throw TrackError(track.name, 0, "cannot write a track without curves");
  }
  for (const Curve& curve : track.curves) {
    if (curve.points.empty()) {
      throw TrackError(curve.file, curve.line,
                       "cannot write curve " + quote(curve.name) + ": it has no points");
    }
  }
  std::string out;
  out += "{\n";
  out += "  \"format\": " + json_value(std::string(kTrackFormat)) + ",\n";
  out += "  \"version\": " + std::to_string(kTrackFormatVersion) + ",\n";
  out += "  \"name\": " + json_value(track.name) + ",\n";
  out += "  \"up\": \"z\",\n";
  out += "  \"curves\": [";
  for (std::size_t i = 0; i < track.curves.size(); ++i) {
    const Curve& curve = track.curves[i];
    out += i == 0 ? "\n" : ",\n";
    out += "    {\n";
    out += "      \"name\": " + json_value(curve.name) + ",\n";
    const CurveSpec& spec = curve.spec;
    const auto refuse = [&](const std::string& why) {
      throw TrackError(curve.file, curve.line,
                       "cannot write curve " + quote(curve.name) + ": " + why);
    };
    if (curve.nurbs) {
      // Validated whole, since a file load_track refuses is no use.
      try {
        (void)build_nurbs(curve);
      } catch (const SplineError& error) {
        refuse(error.what());
      }
      out += "      \"basis\": " + json_value(std::string(kNurbsBasisName)) + ",\n";
    } else if (curve.spec_from_file) {
      // Only what the file said (or what differs from the defaults) is written, so that loading
      // the output gives back the same spec and the same spec_from_file.
      out += "      \"basis\": " + json_value(std::string(basis_name(spec.basis))) + ",\n";
    }
    if (!curve.nurbs && ((curve.spec_from_file && spec.basis == BasisType::CatmullRom) ||
                         spec.tension != kDefaultTension)) {
      if (!std::isfinite(spec.tension)) {
        throw TrackError(curve.file, curve.line,
                         "curve " + quote(curve.name) + ": the tension is not finite");
      }
      out += "      \"tension\": " + json_value(spec.tension) + ",\n";
    }
    if (curve.alpha != 0.0) {
      if (curve.nurbs || spec.basis != BasisType::CatmullRom) {
        refuse("alpha is for Catmull-Rom only");
      }
      if (!(curve.alpha >= 0.0 && curve.alpha <= 1.0)) refuse("alpha is not in [0, 1]");
      if (spec.tension != kDefaultTension) refuse("a curve with alpha has no tension");
      out += "      \"alpha\": " + json_value(curve.alpha) + ",\n";
    }
    if (curve.nurbs || curve.spec_from_file || spec.closed) {
      out += std::string("      \"closed\": ") + (spec.closed ? "true" : "false") + ",\n";
    }
    if (curve.nurbs) out += "      \"degree\": " + std::to_string(curve.nurbs->degree) + ",\n";
    const auto list = [&](const std::vector<double>& values, const char* what) {
      std::string line = "[";
      for (std::size_t k = 0; k < values.size(); ++k) {
        if (!std::isfinite(values[k])) {
          throw TrackError(curve.file, curve.line,
                           "curve " + quote(curve.name) + ": " + what + " " +
                               std::to_string(k + 1) + " is not finite");
        }
        line += (k == 0 ? "" : ", ") + json_value(values[k]);
      }
      return line + "]";
    };
    if (curve.nurbs && curve.nurbs->knots != KnotForm::Explicit) {
      out +=
          "      \"knots\": " + json_value(std::string(knot_form_name(curve.nurbs->knots))) + ",\n";
    } else if (!curve.knots.empty() || curve.nurbs) {
      out += "      \"knots\": " + list(curve.knots, "knot") + ",\n";
    }
    if (!curve.weights.empty()) {
      out += "      \"weights\": " + list(curve.weights, "weight") + ",\n";
    }
    out += "      \"points\": [";
    for (std::size_t k = 0; k < curve.points.size(); ++k) {
      const Vec3& p = curve.points[k];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        throw TrackError(curve.file, curve.line,
                         "curve " + quote(curve.name) + ": point " + std::to_string(k + 1) +
                             " has a non-finite coordinate");
      }
      out += k == 0 ? "\n" : ",\n";
      out += "        [" + json_value(p.x) + ", " + json_value(p.y) + ", " + json_value(p.z) + "]";
    }
    out += "\n      ]\n";
    out += "    }";
  }
  out += "\n  ]\n";
  out += "}\n";
  return out;
}

}  // namespace vks
