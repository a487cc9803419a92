// Properties of the track loaders: the course files load as they are, every malformed input
// is a TrackError naming file, line and what was expected, JSON round-trips bit for bit, and
// the bundled tracks build with their own specs.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "core/reference.hpp"
#include "core/track.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kCourse = VKS_USC_TRACKS;
const fs::path kBundled = fs::path(VKS_SOURCE_DIR) / "tracks";

// A fresh folder under the system temp folder, removed with everything in it at the end.
class TempDir {
 public:
  TempDir() {
    std::random_device seed;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ =
        fs::temp_directory_path() / ("vks_track_io_" + std::string(info ? info->name() : "test") +
                                     "_" + std::to_string(seed()) + std::to_string(seed()));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path file = path_ / name;
    fs::create_directories(file.parent_path());
    std::ofstream(file, std::ios::binary) << text;
    return file;
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void check_track_error(const std::function<void()>& action, const std::string& file,
                       std::size_t line, const std::vector<std::string>& parts) {
  try {
    action();
  } catch (const vks::TrackError& error) {
    EXPECT_EQ(error.file(), file);
    EXPECT_EQ(error.line(), line) << error.what();
    for (const std::string& part : parts) {
      EXPECT_NE(error.message().find(part), std::string::npos)
          << "message: " << error.message() << "\nexpected to contain: " << part;
    }
    // what() is "FILE:LINE: MESSAGE".
    EXPECT_EQ(std::string(error.what()),
              file + ":" + std::to_string(line) + ": " + error.message());
    return;
  } catch (const std::exception& other) {
    ADD_FAILURE() << "expected a TrackError, got: " << other.what();
    return;
  }
  ADD_FAILURE() << "expected a TrackError, nothing was thrown";
}

// Runs `statement`, expecting a TrackError for FILE at LINE whose message holds every PART.
#define EXPECT_TRACK_ERROR(statement, file, line, ...)                        \
  do {                                                                        \
    SCOPED_TRACE(#statement);                                                 \
    check_track_error([&] { (void)(statement); }, file, line, {__VA_ARGS__}); \
  } while (0)

vks::Track json_of(const std::string& text) {
  return vks::parse_json_track(text, "t.json");
}

// A minimal valid track around one curve object's inner text.
std::string track_with_curve(const std::string& curve) {
  return "{\"format\": \"vkspline-track\", \"version\": 1, \"curves\": [\n" + curve + "\n]}";
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

bool same_bits(const vks::Vec3& a, const vks::Vec3& b) {
  return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z);
}

// A macro, since GTEST_SKIP() only returns from the function it is written in.
#define SKIP_WITHOUT_COURSE_TRACKS() \
  if (!fs::is_directory(kCourse)) GTEST_SKIP() << "no course tracks at " << kCourse

struct InventoryRow {
  const char* file;
  std::size_t points;
};

// SOURCE.md's inventory of the course files.
constexpr InventoryRow kInventory[] = {
    {"circle.sp", 31},
    {"cs1.sp", 6},
    {"goodRide.sp", 48},
    {"leftturn.sp", 8},
    {"rollerCoaster.sp", 23},
    {"star.sp", 13},
    {"straightLine.sp", 4},
    {"upsidedown.sp", 9},
    {"xaxis.sp", 5},
    {"yaxis.sp", 5},
    {"zaxis.sp", 5},
    {"xyz.sp", 10},
    {"myRollerCoaster1.sp", 30},
    {"myRollerCoaster2.sp", 23},
};

}  // namespace

// ---- The course files ----------------------------------------------------------------------

TEST(TrackIo, course_sp_files_are_exactly_the_inventory) {
  SKIP_WITHOUT_COURSE_TRACKS();
  std::set<std::string> found;
  for (const auto& entry : fs::directory_iterator(kCourse / "splines")) {
    if (entry.path().extension() == ".sp") found.insert(entry.path().filename().string());
  }
  std::set<std::string> expected;
  for (const InventoryRow& row : kInventory) expected.insert(row.file);
  EXPECT_EQ(found, expected) << "a course file was added or removed: update the inventory";
}

TEST(TrackIo, every_course_sp_file_loads_with_its_inventory_count) {
  SKIP_WITHOUT_COURSE_TRACKS();
  for (const InventoryRow& row : kInventory) {
    SCOPED_TRACE(row.file);
    const fs::path path = kCourse / "splines" / row.file;
    const vks::Track track = vks::load_track(path);
    ASSERT_EQ(track.curves.size(), 1u);
    const vks::Curve& curve = track.curves[0];
    EXPECT_EQ(curve.points.size(), row.points);
    EXPECT_EQ(curve.file, path.string());
    EXPECT_EQ(curve.line, 1u);
    EXPECT_EQ(curve.name, fs::path(row.file).stem().string());
    EXPECT_FALSE(curve.spec_from_file());
    // No course file repeats a point consecutively.
    EXPECT_TRUE(track.warnings.empty()) << track.warnings.front().message;
    // Every one has at least 4 points, so each builds as the default Catmull-Rom spline.
    EXPECT_NO_THROW(vks::make_spline(curve, curve.uniform_spec()));
  }
}

TEST(TrackIo, course_track_list_loads_its_curves_relative_to_its_folder) {
  SKIP_WITHOUT_COURSE_TRACKS();
  // Whatever the working directory: the listed paths resolve against track.txt's folder.
  const vks::Track track = vks::load_track(kCourse / "track.txt");
  EXPECT_EQ(track.name, "track");
  ASSERT_EQ(track.curves.size(), 2u);
  EXPECT_EQ(track.curves[0].points.size(), 30u);
  EXPECT_EQ(track.curves[1].points.size(), 23u);
  EXPECT_EQ(track.curves[0].name, "myRollerCoaster1");
  EXPECT_EQ(track.curves[1].name, "myRollerCoaster2");
  EXPECT_EQ(track.curves[0].file, (kCourse / "splines/myRollerCoaster1.sp").string());
  EXPECT_EQ(track.curves[1].points.back(), vks::Vec3(-20.0, 42.0, -66.0));
}

TEST(TrackIo, star_reads_leading_dot_decimals_bare_integers_and_a_trailing_tab) {
  SKIP_WITHOUT_COURSE_TRACKS();
  const vks::Track track = vks::load_track(kCourse / "splines/star.sp");
  const std::vector<vks::Vec3>& p = track.curves.at(0).points;
  ASSERT_EQ(p.size(), 13u);
  EXPECT_EQ(p[0], vks::Vec3(0.404, -0.294, 0.0));  // ".404 -.294 0<TAB>"
  EXPECT_EQ(p[1], vks::Vec3(1.0, 0.0, 0.0));       // "1 0 0"
  EXPECT_EQ(p[6], vks::Vec3(-0.5, 0.0, 0.0));      // "-.5 0 0"
}

TEST(TrackIo, course_values_parse_exactly_without_the_type_field_shifting_them) {
  SKIP_WITHOUT_COURSE_TRACKS();
  const auto first_points = [](const char* file) {
    return vks::load_track(kCourse / "splines" / file).curves.at(0).points;
  };
  // "-1.5000000": a longer mantissa than the other lines.
  EXPECT_EQ(first_points("xaxis.sp")[1], vks::Vec3(-1.5, 0.0, 0.0));
  // The header "31 0": the 0 is the type, not the first x.
  EXPECT_EQ(first_points("circle.sp")[0], vks::Vec3(1.0, 0.0, 0.0));
  EXPECT_EQ(first_points("circle.sp")[30], vks::Vec3(0.900969, 0.433884, 0.0));
  // No final newline: the last point is still read whole.
  EXPECT_EQ(first_points("straightLine.sp")[3], vks::Vec3(0.9, 0.9, 0.9));
  // A trailing empty line is not a point.
  EXPECT_EQ(first_points("upsidedown.sp")[8], vks::Vec3(1.0, 1.732051, 2.0));
  EXPECT_EQ(first_points("goodRide.sp")[47], vks::Vec3(8.0, 35.0, 1.0));
}

// ---- The classic format ----------------------------------------------------------------------

TEST(TrackIo, sp_header_may_be_n_or_n_and_type) {
  const vks::Curve bare = vks::parse_sp("2\n1 2 3\n4 5 6\n", "a.sp");
  const vks::Curve typed = vks::parse_sp("2 0\n1 2 3\n4 5 6\n", "a.sp");
  ASSERT_EQ(bare.points.size(), 2u);
  EXPECT_EQ(bare.points, typed.points);
  EXPECT_EQ(bare.points[0], vks::Vec3(1, 2, 3));
  EXPECT_EQ(bare.name, "a");
}

TEST(TrackIo, sp_accepts_crlf_bom_tabs_blank_lines_and_plus_signs) {
  const vks::Curve c =
      vks::parse_sp("\xEF\xBB\xBF\r\n\n 3\t7 \r\n\t+1\t.5  -2.\r\n\n4 5 6\n1e1 0 0", "b.sp");
  EXPECT_EQ(c.line, 3u);  // the header's line, after two blank ones
  ASSERT_EQ(c.points.size(), 3u);
  EXPECT_EQ(c.points[0], vks::Vec3(1.0, 0.5, -2.0));
  EXPECT_EQ(c.points[2], vks::Vec3(10.0, 0.0, 0.0));
}

TEST(TrackIo, sp_y_up_points_are_converted_to_z_up) {
  vks::LoadOptions options;
  options.classic_up = vks::UpAxis::Y;
  const vks::Curve c = vks::parse_sp("2\n1 2 3\n0 1 0\n", "y.sp", options);
  EXPECT_EQ(c.points[0], vks::Vec3(1, -3, 2));  // (x, y, z)_zup = (x, -z, y)_yup
  EXPECT_EQ(c.points[1], vks::Vec3(0, 0, 1));   // y-up "up" is z-up "up"
  EXPECT_EQ(vks::to_z_up({1, 2, 3}, vks::UpAxis::Z), vks::Vec3(1, 2, 3));
}

TEST(TrackIo, rejects_missing_file) {
  TempDir dir;
  const fs::path path = dir.path() / "nope.sp";
  EXPECT_TRACK_ERROR(vks::load_track(path), path.string(), 0, "no such file");
}

TEST(TrackIo, rejects_a_directory_as_unreadable) {
  TempDir dir;
  fs::create_directories(dir.path() / "folder.sp");
  const fs::path path = dir.path() / "folder.sp";
  EXPECT_TRACK_ERROR(vks::load_track(path), path.string(), 0, "directory", "expected a track file");
}

TEST(TrackIo, rejects_empty_files_of_every_format) {
  TempDir dir;
  for (const char* name : {"empty.sp", "empty.json", "empty.txt"}) {
    const fs::path path = dir.write(name, "");
    EXPECT_TRACK_ERROR(vks::load_track(path), path.string(), 1, "empty", "expected");
  }
  const fs::path blank = dir.write("blank.sp", " \n\t\n\n");
  EXPECT_TRACK_ERROR(vks::load_track(blank), blank.string(), 1, "empty",
                     "expected a header \"N\" or \"N T\"");
}

TEST(TrackIo, rejects_file_over_max_file_bytes) {
  TempDir dir;
  const std::string text = "2 0\n0 0 0\n1 1 1\n";
  const fs::path path = dir.write("big.sp", text);
  vks::LoadOptions options;
  options.max_file_bytes = 8;
  EXPECT_TRACK_ERROR(vks::load_track(path, options), path.string(), 0,
                     std::to_string(text.size()) + " bytes", "more than the limit of 8");
  EXPECT_TRACK_ERROR(vks::parse_sp(text, "big.sp", options), "big.sp", 0, "limit of 8");
  EXPECT_TRACK_ERROR(vks::parse_json_track(text, "big.json", options), "big.json", 0, "limit of 8");
}

TEST(TrackIo, rejects_non_numeric_header) {
  EXPECT_TRACK_ERROR(vks::parse_sp("abc\n0 0 0\n", "h.sp"), "h.sp", 1,
                     "expected the point count N (a whole number), got 'abc'");
  EXPECT_TRACK_ERROR(vks::parse_sp("\n3.5 0\n", "h.sp"), "h.sp", 2, "got '3.5'");
  EXPECT_TRACK_ERROR(vks::parse_sp("3 x\n", "h.sp"), "h.sp", 1, "expected the type T", "got 'x'");
}

TEST(TrackIo, rejects_negative_header) {
  EXPECT_TRACK_ERROR(vks::parse_sp("-3 0\n0 0 0\n", "h.sp"), "h.sp", 1, "must not be negative",
                     "'-3'");
}

TEST(TrackIo, rejects_missing_header_seen_as_a_line_of_three_values) {
  EXPECT_TRACK_ERROR(vks::parse_sp("0 0 0\n1 1 1\n", "h.sp"), "h.sp", 1,
                     "expected \"N\" or \"N T\"", "got 3 values", "header missing");
}

TEST(TrackIo, rejects_header_over_max_points_and_zero_points) {
  vks::LoadOptions options;
  options.max_points = 2;
  EXPECT_TRACK_ERROR(vks::parse_sp("3 0\n0 0 0\n1 1 1\n2 2 2\n", "h.sp", options), "h.sp", 1,
                     "says 3 points", "limit of 2");
  EXPECT_TRACK_ERROR(vks::parse_sp("0 0\n", "h.sp"), "h.sp", 1, "0 points", "at least one");
  EXPECT_TRACK_ERROR(vks::parse_sp("99999999999999999999999 0\n", "h.sp"), "h.sp", 1, "too large");
}

TEST(TrackIo, rejects_header_claiming_more_points_than_file) {
  std::string text = "10 0\n";
  for (int i = 0; i < 7; ++i) text += std::to_string(i) + " 0 0\n";
  EXPECT_TRACK_ERROR(vks::parse_sp(text, "short.sp"), "short.sp", 1,
                     "header says 10 points, file has 7");
}

TEST(TrackIo, rejects_more_points_than_header_says) {
  // The course starter read until EOF into a buffer of N points: an overflow. Here it is an
  // error at the first line past the N points.
  EXPECT_TRACK_ERROR(vks::parse_sp("2 0\n0 0 0\n1 1 1\n\n2 2 2\n", "long.sp"), "long.sp", 5,
                     "says 2 points", "expected the end of the file after point 2");
}

TEST(TrackIo, rejects_non_numeric_tokens_naming_point_and_axis) {
  EXPECT_TRACK_ERROR(vks::parse_sp("2 0\n0 0 0\n1 abc 1\n", "n.sp"), "n.sp", 3, "point 2",
                     "expected a number for y, got 'abc'");
  EXPECT_TRACK_ERROR(vks::parse_sp("1 0\n0x10 0 0\n", "n.sp"), "n.sp", 2, "for x, got '0x10'");
  EXPECT_TRACK_ERROR(vks::parse_sp("1 0\n1,5 0 0\n", "n.sp"), "n.sp", 2, "got '1,5'");
}

TEST(TrackIo, rejects_lines_with_two_or_four_numbers) {
  EXPECT_TRACK_ERROR(vks::parse_sp("2 0\n0 0 0\n1 1\n", "c.sp"), "c.sp", 3, "point 2",
                     "expected 3 numbers \"x y z\", got 2 values");
  EXPECT_TRACK_ERROR(vks::parse_sp("2 0\n0 0 0 0\n1 1 1\n", "c.sp"), "c.sp", 2, "point 1",
                     "got 4 values");
}

TEST(TrackIo, rejects_nan_and_infinite_values) {
  for (const char* token : {"nan", "NaN", "-nan", "inf", "-inf", "Infinity"}) {
    SCOPED_TRACE(token);
    const std::string text = "2 0\n0 0 0\n1 1 " + std::string(token) + "\n";
    EXPECT_TRACK_ERROR(vks::parse_sp(text, "f.sp"), "f.sp", 3, "point 2",
                       "expected a finite number for z", std::string("'") + token + "'");
  }
  EXPECT_TRACK_ERROR(vks::parse_sp("1 0\n1e999 0 0\n", "f.sp"), "f.sp", 2, "out of range");
}

TEST(TrackIo, hostile_header_fails_quickly_without_allocating) {
  const std::string text = "999999999999 0\n0 0 0\n1 1 1\n";
  const auto start = std::chrono::steady_clock::now();
  EXPECT_TRACK_ERROR(vks::parse_sp(text, "x.sp"), "x.sp", 1, "limit");
  // Even with the count limit lifted, nothing is reserved beyond what the file can hold
  // (a 24 TB reservation would throw bad_alloc, not TrackError).
  vks::LoadOptions unlimited;
  unlimited.max_points = std::numeric_limits<std::size_t>::max();
  EXPECT_TRACK_ERROR(vks::parse_sp(text, "x.sp", unlimited), "x.sp", 1,
                     "header says 999999999999 points, file has 2");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
}

TEST(TrackIo, duplicate_points_warn_with_their_line) {
  std::vector<vks::TrackWarning> warnings;
  const vks::Curve c = vks::parse_sp("4 0\n0 0 0\n1 0 0\n1 0 0\n2 0 0\n", "d.sp", {}, warnings);
  EXPECT_EQ(c.points.size(), 4u);  // legal: the points are kept
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].file, "d.sp");
  EXPECT_EQ(warnings[0].line, 4u);
  EXPECT_EQ(warnings[0].message, "point 3 repeats point 2: zero tangent there");

  TempDir dir;
  const vks::Track track = vks::load_track(dir.write("d.sp", "4 0\n0 0 0\n1 0 0\n1 0 0\n2 0 0\n"));
  ASSERT_EQ(track.warnings.size(), 1u);
  EXPECT_EQ(track.warnings[0].file, (dir.path() / "d.sp").string());
}

TEST(TrackIo, duplicate_warnings_are_capped_per_curve) {
  std::string text = "100 0\n";
  for (int i = 0; i < 100; ++i) text += "1 2 3\n";
  std::vector<vks::TrackWarning> warnings;
  vks::parse_sp(text, "many.sp", {}, warnings);
  ASSERT_EQ(warnings.size(), 11u);
  EXPECT_EQ(warnings.back().message, "89 more repeated points not listed");
  EXPECT_EQ(warnings.back().line, 13u);
}

// ---- Track lists -----------------------------------------------------------------------------

TEST(TrackIo, track_list_resolves_paths_relative_to_its_own_folder) {
  TempDir dir;
  dir.write("rides/splines/a.sp", "4\n0 0 0\n1 0 0\n2 0 0\n3 0 0");
  dir.write("rides/b.json", track_with_curve("{\"name\": \"b\", \"points\": [[0,0,0],[1,1,1]]}"));
  const fs::path list = dir.write("rides/list.txt", "2\nsplines/a.sp\n  b.json\n\n\n");
  const vks::Track track = vks::load_track(list);
  EXPECT_EQ(track.name, "list");
  ASSERT_EQ(track.curves.size(), 2u);
  EXPECT_EQ(track.curves[0].points.size(), 4u);
  EXPECT_EQ(track.curves[0].file, (dir.path() / "rides/splines/a.sp").string());
  EXPECT_EQ(track.curves[1].name, "b");
}

TEST(TrackIo, track_list_rejects_a_missing_entry_at_its_line) {
  TempDir dir;
  const fs::path list = dir.write("list.txt", "1\n\nsplines/gone.sp\n");
  EXPECT_TRACK_ERROR(vks::load_track(list), list.string(), 3, "'splines/gone.sp' not found",
                     "relative to the list's folder");
}

TEST(TrackIo, track_list_rejects_counts_that_do_not_match_its_paths) {
  TempDir dir;
  dir.write("a.sp", "1\n0 0 0\n");
  const fs::path fewer = dir.write("fewer.txt", "3\na.sp\na.sp\n");
  EXPECT_TRACK_ERROR(vks::load_track(fewer), fewer.string(), 1, "says 3 files, it names 2");
  const fs::path more = dir.write("more.txt", "1\na.sp\na.sp\n");
  EXPECT_TRACK_ERROR(vks::load_track(more), more.string(), 3, "says 1 file",
                     "expected the end of the file after the 1st path");
  const fs::path bad = dir.write("bad.txt", "two\na.sp\n");
  EXPECT_TRACK_ERROR(vks::load_track(bad), bad.string(), 1, "expected the number of files",
                     "got 'two'");
  const fs::path zero = dir.write("zero.txt", "0\n");
  EXPECT_TRACK_ERROR(vks::load_track(zero), zero.string(), 1, "0 files");
}

TEST(TrackIo, track_list_including_itself_fails_cleanly) {
  TempDir dir;
  const fs::path self = dir.write("self.txt", "1\n\nself.txt\n");
  EXPECT_TRACK_ERROR(vks::load_track(self), self.string(), 3,
                     "listed file 'self.txt' is a track list already being read",
                     "(self.txt -> self.txt)");
  // Through another list, and spelled differently: reported where the cycle closes.
  fs::create_directories(dir.path() / "sub");
  const fs::path a = dir.write("a.txt", "1\n./b.txt\n");
  const fs::path b = dir.write("b.txt", "1\nsub/../a.txt\n");
  EXPECT_TRACK_ERROR(vks::load_track(a), b.string(), 2, "'sub/../a.txt'",
                     "(a.txt -> b.txt -> a.txt)");
}

TEST(TrackIo, track_list_nesting_is_limited) {
  TempDir dir;
  dir.write("l20.txt", "1\nend.sp\n");
  dir.write("end.sp", "1\n0 0 0\n");
  for (int i = 0; i < 20; ++i) {
    dir.write("l" + std::to_string(i) + ".txt", "1\nl" + std::to_string(i + 1) + ".txt\n");
  }
  EXPECT_TRACK_ERROR(vks::load_track(dir.path() / "l0.txt"), (dir.path() / "l7.txt").string(), 2,
                     "track lists nest more than 8 deep here (listing 'l8.txt')");
  // Shallow nesting is fine.
  EXPECT_EQ(vks::load_track(dir.path() / "l17.txt").curves.size(), 1u);
}

// ---- The native JSON format ------------------------------------------------------------------

TEST(TrackIo, json_reads_every_field_of_the_schema) {
  const vks::Track track = json_of(R"({
    "format": "vkspline-track",
    "version": 1,
    "name": "demo",
    "up": "z",
    "curves": [
      {"name": "first", "basis": "bspline", "tension": 0.25, "closed": true, "degree": 3,
       "knots": [0, 1, 2, 3, 4, 5, 6, 7], "weights": [1, 2, 0.5, 1],
       "points": [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 1e-3]]},
      {"points": [[1, 2, 3]]}
    ]
  })");
  EXPECT_EQ(track.name, "demo");
  ASSERT_EQ(track.curves.size(), 2u);
  const vks::Curve& a = track.curves[0];
  EXPECT_EQ(a.name, "first");
  EXPECT_EQ(a.uniform_spec().basis, vks::BasisType::BSpline);
  EXPECT_EQ(a.uniform_spec().tension, 0.25);
  EXPECT_TRUE(a.uniform_spec().closed);
  EXPECT_TRUE(a.spec_from_file());
  EXPECT_EQ(a.file, "t.json");
  EXPECT_EQ(a.line, 7u);
  EXPECT_EQ(a.points[3], vks::Vec3(0, 1, 0.001));
  ASSERT_NE(a.file_keys(), nullptr);
  EXPECT_EQ(a.file_keys()->knots.size(), 8u);
  EXPECT_EQ(a.file_keys()->weights, (std::vector<double>{1, 2, 0.5, 1}));
  const vks::Curve& b = track.curves[1];
  EXPECT_EQ(b.name, "curve 2");
  EXPECT_FALSE(b.spec_from_file());
  EXPECT_EQ(b.uniform_spec().basis, vks::CurveSpec{}.basis);
  EXPECT_EQ(b.line, 10u);
  // Knots and weights are kept but unused: each says so once.
  ASSERT_EQ(track.warnings.size(), 2u);
  EXPECT_EQ(track.warnings[0].line, 8u);
  EXPECT_NE(track.warnings[0].message.find("\"knots\" are kept but not used"), std::string::npos);
}

TEST(TrackIo, json_name_defaults_to_the_file_stem) {
  const vks::Track track =
      vks::parse_json_track(track_with_curve("{\"points\": [[0,0,0]]}"), "dir/ride.json");
  EXPECT_EQ(track.name, "ride");
}

TEST(TrackIo, json_y_up_points_are_converted_to_z_up) {
  const vks::Track track = json_of(
      R"({"format": "vkspline-track", "version": 1, "up": "y", "curves": [{"points": [[1, 2, 3]]}]})");
  EXPECT_EQ(track.curves.at(0).points.at(0), vks::Vec3(1, -3, 2));
}

TEST(TrackIo, json_round_trip_gives_identical_doubles) {
  std::mt19937_64 random(12345);
  vks::Track track;
  track.name = "round \"trip\" \xC3\xA9";
  vks::Curve curve;
  curve.name = "bits";
  curve.kind = vks::UniformCubic{.spec = {vks::BasisType::Natural, 0.3, true},
                                 .file_keys = {.spec_from_file = true}};
  const double specials[] = {0.1,
                             -0.0,
                             1.0 / 3.0,
                             5e-324,
                             2.2250738585072014e-308,
                             std::numeric_limits<double>::max(),
                             -std::numeric_limits<double>::max(),
                             123456789.123456789,
                             1e16,
                             0.404};
  for (std::size_t i = 0; i + 2 < std::size(specials); ++i) {
    curve.points.emplace_back(specials[i], specials[i + 1], specials[i + 2]);
  }
  while (curve.points.size() < 2000) {
    vks::Vec3 p;
    for (int axis = 0; axis < 3; ++axis) {
      double value;
      do {
        value = std::bit_cast<double>(random());
      } while (!std::isfinite(value));
      p[axis] = value;
    }
    curve.points.push_back(p);
  }
  curve.file_keys()->knots = {0.0, 0.1, 0.1, 0.7};
  curve.file_keys()->weights.assign(curve.points.size(), 0.3);
  track.curves.push_back(curve);
  vks::Curve plain;  // a .sp-like curve: no spec in the file
  plain.name = "plain";
  plain.points = {{1, 2, 3}, {4, 5, 6}};
  track.curves.push_back(plain);

  TempDir dir;
  const fs::path path = dir.write("round.json", vks::to_json(track));
  const vks::Track back = vks::load_track(path);
  EXPECT_EQ(back.name, track.name);
  ASSERT_EQ(back.curves.size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    const vks::Curve& a = track.curves[c];
    const vks::Curve& b = back.curves[c];
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(b.uniform_spec().basis, a.uniform_spec().basis);
    EXPECT_TRUE(same_bits(b.uniform_spec().tension, a.uniform_spec().tension));
    EXPECT_EQ(b.uniform_spec().closed, a.uniform_spec().closed);
    EXPECT_EQ(b.spec_from_file(), a.spec_from_file());
    ASSERT_EQ(b.points.size(), a.points.size());
    for (std::size_t k = 0; k < a.points.size(); ++k) {
      ASSERT_TRUE(same_bits(b.points[k], a.points[k])) << "point " << k;
    }
    ASSERT_NE(a.file_keys(), nullptr);
    ASSERT_NE(b.file_keys(), nullptr);
    const std::vector<double>& a_knots = a.file_keys()->knots;
    const std::vector<double>& b_knots = b.file_keys()->knots;
    ASSERT_EQ(b_knots.size(), a_knots.size());
    for (std::size_t k = 0; k < a_knots.size(); ++k) EXPECT_TRUE(same_bits(b_knots[k], a_knots[k]));
    EXPECT_EQ(b.file_keys()->weights, a.file_keys()->weights);
  }
  // Writing again gives the same text: the format is a fixed point.
  EXPECT_EQ(vks::to_json(back), vks::to_json(track));
}

TEST(TrackIo, to_json_refuses_what_load_track_would_refuse) {
  vks::Track track;
  vks::Curve curve;
  curve.name = "bad";
  curve.file = "src.sp";
  curve.line = 1;
  curve.points = {{0, 0, 0}, {0, std::nan(""), 0}};
  track.curves.push_back(curve);
  EXPECT_TRACK_ERROR(vks::to_json(track), "src.sp", 1, "point 2", "non-finite");
  track.curves[0].points.clear();
  EXPECT_TRACK_ERROR(vks::to_json(track), "src.sp", 1, "no points");
  track.curves.clear();
  EXPECT_TRACK_ERROR(vks::to_json(track), "", 0, "without curves");
}

TEST(TrackIo, json_rejects_invalid_syntax_at_its_line) {
  EXPECT_TRACK_ERROR(json_of("{\n  \"format\": \"vkspline-track\",\n  \"version\": 1,,\n}"),
                     "t.json", 3, "invalid JSON", "syntax error");
  EXPECT_TRACK_ERROR(json_of("{\"format\":\n\n"), "t.json", 3, "invalid JSON",
                     "unexpected end of input");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"points\": [[0, 0,\n NaN]]}")), "t.json", 3,
                     "invalid JSON");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"points\": [[0, 0, 0]], \n\"tension\": 1e999}")),
                     "t.json", 3, "invalid JSON", "number overflow", "1e999");
}

TEST(TrackIo, json_rejects_wrong_format_and_version) {
  EXPECT_TRACK_ERROR(json_of("[1, 2]"), "t.json", 1, "expected a JSON object");
  EXPECT_TRACK_ERROR(json_of(R"({"version": 1, "curves": []})"), "t.json", 1,
                     "missing \"format\": \"vkspline-track\"");
  EXPECT_TRACK_ERROR(json_of("{\n\"format\": \"geojson\", \"version\": 1}"), "t.json", 2,
                     "\"format\" must be \"vkspline-track\", got 'geojson'");
  EXPECT_TRACK_ERROR(json_of(R"({"format": "vkspline-track", "curves": []})"), "t.json", 1,
                     "missing \"version\"");
  EXPECT_TRACK_ERROR(json_of("{\"format\": \"vkspline-track\",\n \"version\": 2}"), "t.json", 2,
                     "version 2 is newer than this loader", "reads version 1");
  EXPECT_TRACK_ERROR(json_of(R"({"format": "vkspline-track", "version": "1"})"), "t.json", 1,
                     "\"version\" must be a whole number", "got '1'");
  EXPECT_TRACK_ERROR(json_of(R"({"format": "vkspline-track", "version": 0})"), "t.json", 1,
                     "version 0 does not exist");
}

TEST(TrackIo, json_rejects_unknown_keys_naming_them) {
  EXPECT_TRACK_ERROR(
      json_of("{\"format\": \"vkspline-track\", \"version\": 1,\n\"colour\": 1, \"curves\": []}"),
      "t.json", 2, "unknown key 'colour' at the top level", "known: format, version");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"name\": \"lift\",\n \"tensoin\": 0.5,\n "
                                              "\"points\": [[0,0,0]]}")),
                     "t.json", 3, "unknown key 'tensoin' in curve 1 ('lift')",
                     "known: name, basis, tension");
}

TEST(TrackIo, json_rejects_missing_or_empty_curves_and_points) {
  EXPECT_TRACK_ERROR(json_of(R"({"format": "vkspline-track", "version": 1})"), "t.json", 1,
                     "missing \"curves\"");
  EXPECT_TRACK_ERROR(json_of("{\"format\": \"vkspline-track\", \"version\": 1,\n\"curves\": []}"),
                     "t.json", 2, "\"curves\" is empty");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"name\": \"x\"}")), "t.json", 2,
                     "curve 1 ('x'): missing \"points\"");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"points\": []}")), "t.json", 2,
                     "\"points\" is empty");
}

TEST(TrackIo, json_rejects_wrong_types_at_their_lines) {
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"points\": [[0,0,0]],\n\"tension\": \"0.5\"}")),
                     "t.json", 3, "\"tension\" must be a number, got '0.5'");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"points\": [[0,0,0]],\n\"closed\": 1}")), "t.json",
                     3, "\"closed\" must be true or false, got 1");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"points\": {\"x\": 1}}")), "t.json", 2,
                     "\"points\" must be an array");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"points\": [\n[0,0,0],\n[1,1]]}")), "t.json", 4,
                     "curve 1: point 2: expected [x, y, z] (3 numbers), got an array of 2 values");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"points\": [\n[0,0,0],\n[1,\"1\",1]]}")), "t.json",
                     4, "point 2 y must be a number, got '1'");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"points\": [[0,0,0]], \"name\": 7}")), "t.json", 2,
                     "\"name\" must be a string, got 7");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("[0, 0, 0]")), "t.json", 2,
                     "curve 1: expected a curve object");
  EXPECT_TRACK_ERROR(
      json_of(R"({"format": "vkspline-track", "version": 1, "up": "x", "curves": []})"), "t.json",
      1, "\"up\" must be \"z\" or \"y\", got 'x'");
}

TEST(TrackIo, json_rejects_unknown_basis_listing_the_valid_names) {
  EXPECT_TRACK_ERROR(
      json_of(
          track_with_curve("{\"name\": \"c\", \"points\": [[0,0,0]],\n\"basis\": \"t-spline\"}")),
      "t.json", 3, "unknown basis 't-spline'", "(valid: " + vks::basis_name_list() + ", nurbs)");
  // Basis names are case-insensitive.
  const vks::Track track =
      json_of(track_with_curve("{\"basis\": \"Catmull-Rom\", \"points\": [[0,0,0]]}"));
  EXPECT_EQ(track.curves[0].uniform_spec().basis, vks::BasisType::CatmullRom);
}

TEST(TrackIo, json_rejects_bad_degree_knots_and_weights) {
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"points\": [[0,0,0]],\n\"degree\": 2}")), "t.json",
                     3, "\"degree\" must be 3", "got 2");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"points\": [[0,0,0]], \"knots\": [0,\n 2,\n 1]}")),
                     "t.json", 4, "knot 3 is smaller than knot 2");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"points\": [[0,0,0]],\n\"weights\": [1, 2]}")),
                     "t.json", 3, "\"weights\" has 2 values for 1 point");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"points\": [[0,0,0]], \"weights\": [\n-1]}")),
                     "t.json", 3, "weight 1 must be positive, got -1");
}

// ---- NURBS and parameterized Catmull-Rom in JSON -----------------------------------------------

TEST(TrackIo, json_reads_nurbs_degree_knots_weights_and_their_defaults) {
  const vks::Track track = json_of(track_with_curve(
      "{\"name\": \"arc\", \"basis\": \"NURBS\", \"degree\": 2, \"knots\": [0, 0, 0, 1, 2, 2, 2],\n"
      " \"weights\": [1, 0.5, 2, 1], \"points\": [[0,0,0], [1,0,0], [1,1,0], [2,1,0]]},\n"
      "{\"basis\": \"nurbs\", \"points\": [[0,0,0], [1,0,0], [1,1,0], [0,1,0], [0,2,0]]},\n"
      "{\"basis\": \"nurbs\", \"degree\": 4, \"knots\": \"uniform\",\n"
      " \"points\": [[0,0,0], [1,0,0], [1,1,0], [0,1,0], [0,2,0]]},\n"
      "{\"basis\": \"nurbs\", \"closed\": true, \"points\": [[0,0,0], [1,0,0], [1,1,0]]},\n"
      "{\"basis\": \"nurbs\", \"closed\": true, \"degree\": 1, \"knots\": [0, 1, 3, 4],\n"
      " \"points\": [[0,0,0], [1,0,0], [1,1,0]]}"));
  EXPECT_TRUE(track.warnings.empty()) << track.warnings.front().message;  // knots, weights used
  ASSERT_EQ(track.curves.size(), 5u);
  const vks::Curve& arc = track.curves[0];
  const vks::NurbsParams* arc_nurbs = arc.as<vks::NurbsParams>();
  ASSERT_NE(arc_nurbs, nullptr);
  EXPECT_TRUE(arc.spec_from_file());
  EXPECT_EQ(arc_nurbs->degree, 2);
  EXPECT_EQ(arc_nurbs->knot_form, vks::KnotForm::Explicit);
  EXPECT_EQ(arc_nurbs->knots, (std::vector<double>{0, 0, 0, 1, 2, 2, 2}));
  EXPECT_EQ(arc_nurbs->weights, (std::vector<double>{1, 0.5, 2, 1}));
  const vks::NurbsCurve a = vks::make_nurbs(arc);
  EXPECT_TRUE(a.rational());
  EXPECT_EQ(a.span_count(), 2u);
  // Defaults: degree 3, clamped knots, unit weights.
  const vks::Curve& plain = track.curves[1];
  ASSERT_NE(plain.as<vks::NurbsParams>(), nullptr);
  EXPECT_EQ(plain.as<vks::NurbsParams>()->degree, 3);
  EXPECT_EQ(plain.as<vks::NurbsParams>()->knot_form, vks::KnotForm::Clamped);
  const vks::NurbsCurve b = vks::make_nurbs(plain);
  EXPECT_EQ(std::vector<double>(b.knots().begin(), b.knots().end()), vks::clamped_knots(3, 5));
  EXPECT_FALSE(b.rational());
  EXPECT_EQ(vks::make_nurbs(track.curves[2]).t_min(), 0.0);
  EXPECT_EQ(vks::make_nurbs(track.curves[2]).knots().front(), -4.0);  // u_i = i - p
  // Closed: periodic knots by default, or the n + 1 given around the loop.
  ASSERT_NE(track.curves[3].as<vks::NurbsParams>(), nullptr);
  EXPECT_EQ(track.curves[3].as<vks::NurbsParams>()->knot_form, vks::KnotForm::Periodic);
  const vks::NurbsCurve ring = vks::make_nurbs(track.curves[3]);
  EXPECT_EQ(ring.point_count(), 6u);  // 3 points, 3 wrapped
  EXPECT_EQ(ring.t_max(), 3.0);
  const vks::NurbsCurve triangle = vks::make_nurbs(track.curves[4]);
  EXPECT_EQ(triangle.t_max(), 4.0);
  EXPECT_EQ(triangle.position(3.0), vks::Vec3(1, 1, 0));  // degree 1 passes through its points
  EXPECT_EQ(triangle.position(3.5), vks::Vec3(0.5, 0.5, 0));
}

namespace {
// Where each kind keeps its knots, weights and alpha.
std::vector<double> knots_of(const vks::Curve& curve) {
  if (const vks::NurbsParams* nurbs = curve.as<vks::NurbsParams>()) return nurbs->knots;
  return curve.file_keys()->knots;
}
std::vector<double> weights_of(const vks::Curve& curve) {
  if (const vks::NurbsParams* nurbs = curve.as<vks::NurbsParams>()) return nurbs->weights;
  return curve.file_keys()->weights;
}
double alpha_of(const vks::Curve& curve) {
  const vks::CatmullRomAlpha* parameterized = curve.as<vks::CatmullRomAlpha>();
  return parameterized != nullptr ? parameterized->alpha : 0.0;
}
}  // namespace

TEST(TrackIo, json_nurbs_and_alpha_round_trip_through_to_json) {
  vks::Track track;
  track.name = "non-uniform";
  vks::Curve open;
  open.name = "quartic";
  open.kind = vks::NurbsParams{.degree = 4,
                               .knot_form = vks::KnotForm::Explicit,
                               .knots = {0, 0, 0, 0, 0, 0.1, 0.7, 0.7, 0.7, 0.7, 0.7},
                               .weights = {1, 1e-3, 2.5, 1e3, 0.1, 1}};
  open.points = {{0, 0, 0}, {1, 0, 0.1}, {1, 1, 0.2}, {0, 1, 0.3}, {0, 2, 1.0 / 3.0}, {1, 3, 0}};
  track.curves.push_back(open);
  vks::Curve closed;
  closed.name = "loop";
  closed.kind = vks::NurbsParams{.degree = 2, .knot_form = vks::KnotForm::Periodic, .closed = true};
  closed.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  track.curves.push_back(closed);
  vks::Curve uniform = closed;
  uniform.name = "uniform";
  uniform.kind = vks::NurbsParams{.degree = 3, .knot_form = vks::KnotForm::Uniform};
  track.curves.push_back(uniform);
  vks::Curve centripetal;
  centripetal.name = "centripetal";
  centripetal.kind = vks::CatmullRomAlpha{.alpha = 0.5, .file_keys = {.spec_from_file = true}};
  centripetal.points = {{0, 0, 0}, {1, 1, 0}, {1.1, 1, 0}, {2, 0, 0}};
  track.curves.push_back(centripetal);

  const std::string text = vks::to_json(track);
  const vks::Track back = json_of(text);
  EXPECT_TRUE(back.warnings.empty());
  ASSERT_EQ(back.curves.size(), track.curves.size());
  for (std::size_t c = 0; c < track.curves.size(); ++c) {
    const vks::Curve& a = track.curves[c];
    const vks::Curve& b = back.curves[c];
    SCOPED_TRACE(a.name);
    EXPECT_EQ(b.points, a.points);
    EXPECT_EQ(knots_of(b), knots_of(a));
    EXPECT_EQ(weights_of(b), weights_of(a));
    EXPECT_EQ(b.closed(), a.closed());
    EXPECT_EQ(alpha_of(b), alpha_of(a));
    ASSERT_EQ(b.tag(), a.tag());
    if (const vks::NurbsParams* a_nurbs = a.as<vks::NurbsParams>()) {
      EXPECT_EQ(b.as<vks::NurbsParams>()->degree, a_nurbs->degree);
      EXPECT_EQ(b.as<vks::NurbsParams>()->knot_form, a_nurbs->knot_form);
      const vks::NurbsCurve x = vks::make_nurbs(a);
      const vks::NurbsCurve y = vks::make_nurbs(b);
      for (int i = 0; i <= 20; ++i) {
        const double t = x.t_min() + (x.t_max() - x.t_min()) * i / 20.0;
        EXPECT_EQ(x.position(t), y.position(t));
      }
    }
  }
  EXPECT_NE(text.find("\"knots\": \"periodic\""), std::string::npos);
  EXPECT_NE(text.find("\"alpha\": 0.5"), std::string::npos);
  EXPECT_EQ(vks::to_json(back), text);  // a fixed point
  // to_json refuses a NURBS that load_track would refuse.
  track.curves[0].as<vks::NurbsParams>()->knots.pop_back();
  EXPECT_TRACK_ERROR(vks::to_json(track), "", 0, "cannot write curve 'quartic'", "needs 11 knots");
}

TEST(TrackIo, json_nurbs_rejects_bad_degree_knots_and_weights_at_their_lines) {
  const std::string four = "\"points\": [[0,0,0], [1,0,0], [1,1,0], [0,1,0]]";
  const auto nurbs = [&](const std::string& rest) {
    return json_of(track_with_curve("{\"basis\": \"nurbs\", " + four + ",\n" + rest + "}"));
  };
  EXPECT_TRACK_ERROR(nurbs("\"degree\": 0"), "t.json", 3,
                     "\"degree\" must be a whole number from 1 to 7, got 0");
  EXPECT_TRACK_ERROR(nurbs("\"degree\": 8"), "t.json", 3, "from 1 to 7, got 8");
  EXPECT_TRACK_ERROR(nurbs("\"degree\": 2.5"), "t.json", 3, "got 2.5");
  EXPECT_TRACK_ERROR(nurbs("\"degree\": \"3\""), "t.json", 3, "got '3'");
  EXPECT_TRACK_ERROR(nurbs("\"degree\": 18446744073709551615"), "t.json", 3, "from 1 to 7");
  EXPECT_TRACK_ERROR(nurbs("\"degree\": 4"), "t.json", 3,
                     "degree 4 needs at least 5 control points, got 4");
  EXPECT_TRACK_ERROR(
      nurbs("\"knots\": [0, 0, 0, 0, 1, 1, 1]"), "t.json", 3,
      "\"knots\": a degree-3 curve with 4 control points needs 8 knots (n + p + 1), got 7");
  EXPECT_TRACK_ERROR(nurbs("\"knots\": [0, 0, 0,\n 0.5, 0.2, 1, 1, 1]"), "t.json", 4,
                     "knot 5 is smaller than knot 4");
  EXPECT_TRACK_ERROR(nurbs("\"degree\": 1, \"knots\": [0, 0, 0, 1, 1, 1]"), "t.json", 3,
                     "knot 0 appears 3 times", "at most 2 (p + 1)");
  EXPECT_TRACK_ERROR(nurbs("\"degree\": 1, \"knots\": [0, 0, 0.5, 0.5, 1, 1]"), "t.json", 3,
                     "knot 0.5 appears 2 times", "inside the range", "breaks the curve apart");
  EXPECT_TRACK_ERROR(nurbs("\"knots\": [0, 0, 0, 0, 0, 0, 0, 0]"), "t.json", 3, "range",
                     "is empty");
  EXPECT_TRACK_ERROR(nurbs("\"knots\": \"periodic\""), "t.json", 3,
                     "\"knots\": \"periodic\" needs \"closed\": true");
  EXPECT_TRACK_ERROR(nurbs("\"knots\": \"bumpy\""), "t.json", 3, "unknown \"knots\" 'bumpy'",
                     "clamped", "uniform", "periodic");
  EXPECT_TRACK_ERROR(nurbs("\"knots\": 3"), "t.json", 3, "\"knots\" must be an array");
  EXPECT_TRACK_ERROR(nurbs("\"closed\": true, \"knots\": \"clamped\""), "t.json", 3,
                     "a closed NURBS has periodic knots", "the 5 knots around the loop");
  EXPECT_TRACK_ERROR(nurbs("\"closed\": true, \"knots\": [0, 1, 2]"), "t.json", 3,
                     "closed curve with 4 control points needs 5 knots");
  EXPECT_TRACK_ERROR(nurbs("\"closed\": true, \"degree\": 1, \"knots\": [0, 0, 1, 2, 2]"), "t.json",
                     3, "at the seam", "at most 1");
  EXPECT_TRACK_ERROR(
      json_of(track_with_curve(
          "{\"basis\": \"nurbs\", \"closed\": true,\n\"points\": [[0,0,0], [1,0,0]]}")),
      "t.json", 3, "a closed NURBS needs at least 3 control points, got 2");
  EXPECT_TRACK_ERROR(nurbs("\"weights\": [1, 1, 0, 1]"), "t.json", 3,
                     "weight 3 must be positive, got 0");
  EXPECT_TRACK_ERROR(nurbs("\"weights\": [1, 1,\n -2, 1]"), "t.json", 4,
                     "weight 3 must be positive, got -2");
  EXPECT_TRACK_ERROR(nurbs("\"weights\": [1, 1]"), "t.json", 3,
                     "\"weights\" has 2 values for 4 points");
  EXPECT_TRACK_ERROR(nurbs("\"tension\": 0.5"), "t.json", 3,
                     "\"tension\" has no meaning for a NURBS");
  // The uniform bases stay cubic, and say where other degrees go.
  EXPECT_TRACK_ERROR(
      json_of(track_with_curve("{\"basis\": \"bspline\", " + four + ",\n\"degree\": 2}")), "t.json",
      3, "\"degree\" must be 3", "\"basis\": \"nurbs\" takes 1 to 7", "got 2");
}

TEST(TrackIo, json_catmull_rom_alpha_is_read_and_checked) {
  const std::string four = "\"points\": [[0,0,0], [1,1,0], [1.1,1,0], [2,0,0]]";
  const vks::Track track = json_of(track_with_curve(
      "{\"basis\": \"catmull-rom\", \"alpha\": 0.5, " + four + "},\n{\"alpha\": 1, " + four + "}"));
  ASSERT_NE(track.curves[0].as<vks::CatmullRomAlpha>(), nullptr);
  ASSERT_NE(track.curves[1].as<vks::CatmullRomAlpha>(), nullptr);
  EXPECT_EQ(track.curves[0].as<vks::CatmullRomAlpha>()->alpha, 0.5);
  // The default basis is Catmull-Rom.
  EXPECT_EQ(track.curves[1].as<vks::CatmullRomAlpha>()->alpha, 1.0);
  const std::vector<vks::Segment> segments = vks::make_catmull_rom(track.curves[0]);
  ASSERT_EQ(segments.size(), 1u);
  EXPECT_EQ(segments[0][0], vks::Vec3(1, 1, 0));
  const auto curve = [&](const std::string& rest) {
    return json_of(track_with_curve("{" + four + ",\n" + rest + "}"));
  };
  EXPECT_TRACK_ERROR(curve("\"alpha\": 1.5"), "t.json", 3,
                     "\"alpha\" must be from 0 (uniform) to 1 (chordal), got 1.5");
  EXPECT_TRACK_ERROR(curve("\"alpha\": -0.5"), "t.json", 3, "got -0.5");
  EXPECT_TRACK_ERROR(curve("\"alpha\": \"half\""), "t.json", 3, "\"alpha\" must be a number");
  EXPECT_TRACK_ERROR(curve("\"basis\": \"bspline\", \"alpha\": 0.5"), "t.json", 3,
                     "\"alpha\" is for catmull-rom curves only");
  EXPECT_TRACK_ERROR(curve("\"basis\": \"nurbs\", \"alpha\": 0.5"), "t.json", 3,
                     "catmull-rom curves only");
  EXPECT_TRACK_ERROR(curve("\"tension\": 0.3, \"alpha\": 0.5"), "t.json", 3, "has no tension",
                     "must be absent or 0.5, got 0.3");
  EXPECT_NO_THROW(curve("\"tension\": 0.3, \"alpha\": 0"));  // alpha 0 is the uniform curve
}

TEST(TrackIo, json_deep_nesting_is_rejected_without_crashing) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_TRACK_ERROR(json_of(deep), "t.json", 1, "expected a JSON object");
  const std::string deep_curve =
      track_with_curve("{\"points\": [[0,0,0]], \"name\": " + deep + "}");
  EXPECT_TRACK_ERROR(json_of(deep_curve), "t.json", 2, "\"name\" must be a string");
}

TEST(TrackIo, json_duplicate_points_warn_including_the_closing_pair) {
  const vks::Track track = json_of(track_with_curve(
      "{\"name\": \"ring\", \"basis\": \"catmull-rom\", \"closed\": true, \"points\": [\n"
      "[0,0,0],\n[1,0,0],\n[1,0,0],\n[1,1,0],\n[0,0,0]]}"));
  ASSERT_EQ(track.warnings.size(), 2u);
  EXPECT_EQ(track.warnings[0].line, 5u);
  EXPECT_EQ(track.warnings[0].message,
            "curve 1 ('ring'): point 3 repeats point 2: zero tangent there");
  EXPECT_EQ(track.warnings[1].line, 7u);
  EXPECT_NE(track.warnings[1].message.find("point 5 repeats point 1 (the curve is closed"),
            std::string::npos);
}

TEST(TrackIo, hermite_duplicate_check_compares_positions_not_tangents) {
  // Position (1,1,1) with tangent (1,1,1) is fine; two equal positions are not.
  const vks::Track track = json_of(track_with_curve(
      "{\"basis\": \"hermite\", \"points\": [[1,1,1], [1,1,1], [2,0,0], [1,0,0], [2,0,0], "
      "[0,1,0]]}"));
  ASSERT_EQ(track.warnings.size(), 1u);
  EXPECT_NE(track.warnings[0].message.find("position 3 (point 5) repeats position 2 (point 3)"),
            std::string::npos);
}

// ---- make_spline ----------------------------------------------------------------------------

namespace {
vks::Curve curve_of(std::size_t n) {
  vks::Curve c;
  c.name = "short";
  c.file = "tracks/x.json";
  c.line = 12;
  for (std::size_t i = 0; i < n; ++i) c.points.emplace_back(double(i), double(i * i), 0.0);
  return c;
}
}  // namespace

TEST(TrackIo, make_spline_reports_the_minimum_for_too_few_points) {
  EXPECT_TRACK_ERROR(vks::make_spline(curve_of(3), {}), "tracks/x.json", 12,
                     "curve 'short': ", "needs at least 4 control points, got 3");
  EXPECT_EQ(vks::make_spline(curve_of(4), {}).segment_count(), 1u);
}

TEST(TrackIo, make_spline_requires_3m_plus_1_points_for_open_bezier) {
  const vks::CurveSpec open{vks::BasisType::Bezier, vks::kDefaultTension, false};
  EXPECT_TRACK_ERROR(vks::make_spline(curve_of(6), open), "tracks/x.json", 12, "curve 'short'",
                     "3m+1", "got 6");
  EXPECT_EQ(vks::make_spline(curve_of(7), open).segment_count(), 2u);
  const vks::CurveSpec closed{vks::BasisType::Bezier, vks::kDefaultTension, true};
  EXPECT_TRACK_ERROR(vks::make_spline(curve_of(7), closed), "tracks/x.json", 12, "3m control",
                     "got 7");
}

TEST(TrackIo, make_spline_requires_an_even_count_for_hermite) {
  const vks::CurveSpec hermite{vks::BasisType::Hermite, vks::kDefaultTension, false};
  EXPECT_TRACK_ERROR(vks::make_spline(curve_of(5), hermite), "tracks/x.json", 12, "curve 'short'",
                     "even number", "got 5");
  EXPECT_EQ(vks::make_spline(curve_of(6), hermite).segment_count(), 2u);
}

TEST(TrackIo, make_spline_rejects_non_finite_tension) {
  const vks::CurveSpec spec{vks::BasisType::CatmullRom, std::nan(""), false};
  EXPECT_TRACK_ERROR(vks::make_spline(curve_of(4), spec), "tracks/x.json", 12, "curve 'short'",
                     "tension");
}

TEST(TrackIo, make_spline_refuses_nurbs_and_parameterized_catmull_rom) {
  vks::Curve c = curve_of(5);
  c.kind = vks::NurbsParams{.degree = 2, .knot_form = vks::KnotForm::Clamped};
  EXPECT_TRACK_ERROR(vks::make_spline(c, c.uniform_spec()), "tracks/x.json", 12,
                     "curve 'short' is a NURBS of degree 2", "make_nurbs");
  EXPECT_EQ(vks::make_nurbs(c).span_count(), 3u);
  vks::Curve d = curve_of(5);
  d.kind = vks::CatmullRomAlpha{.alpha = 0.5};
  EXPECT_TRACK_ERROR(vks::make_spline(d, d.uniform_spec()), "tracks/x.json", 12, "alpha 0.5",
                     "make_catmull_rom");
  EXPECT_EQ(vks::make_catmull_rom(d).size(), 2u);
  // Read as another basis, the alpha does not matter.
  EXPECT_NO_THROW(vks::make_spline(d, {vks::BasisType::BSpline, 0.5, false}));
  EXPECT_TRACK_ERROR(vks::make_nurbs(d), "tracks/x.json", 12, "is not a NURBS");
  vks::Curve e = curve_of(3);
  EXPECT_TRACK_ERROR(vks::make_catmull_rom(e), "tracks/x.json", 12, "at least 4 control points");
  vks::Curve f = curve_of(3);
  f.kind = vks::NurbsParams{.degree = 3, .knot_form = vks::KnotForm::Clamped};
  EXPECT_TRACK_ERROR(vks::make_nurbs(f), "tracks/x.json", 12,
                     "degree 3 needs at least 4 control points");
}

// ---- The bundled tracks ----------------------------------------------------------------------

TEST(TrackIo, bundled_tracks_load_and_build_with_their_own_spec) {
  std::set<std::string> found;
  for (const auto& entry : fs::directory_iterator(kBundled)) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    found.insert(entry.path().filename().string());
    const vks::Track track = vks::load_track(entry.path());
    EXPECT_TRUE(track.warnings.empty());
    ASSERT_FALSE(track.curves.empty());
    for (const vks::Curve& curve : track.curves) {
      EXPECT_TRUE(curve.spec_from_file());
      if (curve.as<vks::NurbsParams>()) {
        EXPECT_GT(vks::make_nurbs(curve).span_count(), 0u);
      } else if (curve.as<vks::CatmullRomAlpha>()) {
        EXPECT_GT(vks::make_catmull_rom(curve).size(), 0u);
      } else {
        EXPECT_GT(vks::make_spline(curve, curve.uniform_spec()).segment_count(), 0u);
      }
    }
  }
  for (const char* name :
       {"showcase.json", "bezier_s.json", "hermite_wave.json", "natural_closed.json",
        "nurbs_circle.json", "nurbs_circle_7.json", "centripetal_zigzag.json"}) {
    EXPECT_TRUE(found.count(name)) << name;
  }
}

TEST(TrackIo, bundled_tracks_are_in_the_form_to_json_writes) {
  // tracks/generate.py writes the writer's layout, so regenerating a track with the engine
  // (load, to_json) changes nothing.
  for (const char* name :
       {"showcase.json", "bezier_s.json", "hermite_wave.json", "natural_closed.json",
        "nurbs_circle.json", "nurbs_circle_7.json", "centripetal_zigzag.json"}) {
    SCOPED_TRACE(name);
    std::ifstream in(kBundled / name, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(vks::to_json(vks::load_track(kBundled / name)), text)
        << "rerun python3 tracks/generate.py, or keep its layout in sync with to_json";
  }
}

TEST(TrackIo, showcase_is_a_closed_catmull_rom_circuit_of_coaster_size) {
  const vks::Track track = vks::load_track(kBundled / "showcase.json");
  ASSERT_EQ(track.curves.size(), 1u);
  const vks::Curve& ride = track.curves[0];
  EXPECT_EQ(ride.uniform_spec().basis, vks::BasisType::CatmullRom);
  EXPECT_TRUE(ride.uniform_spec().closed);
  EXPECT_GE(ride.points.size(), 60u);
  EXPECT_LE(ride.points.size(), 150u);
  vks::Vec3 lo(1e300), hi(-1e300);
  for (std::size_t i = 0; i < ride.points.size(); ++i) {
    const vks::Vec3& p = ride.points[i];
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
    // Points a few metres apart: even spacing keeps a uniform Catmull-Rom ride smooth.
    const double gap = glm::distance(p, ride.points[(i + 1) % ride.points.size()]);
    EXPECT_GT(gap, 2.0) << "after point " << i + 1;
    EXPECT_LT(gap, 8.0) << "after point " << i + 1;
  }
  const double extent = std::max(hi.x - lo.x, hi.y - lo.y);
  EXPECT_GE(extent, 100.0);
  EXPECT_LE(extent, 200.0);
  EXPECT_GE(lo.z, 0.0);          // never below the ground
  EXPECT_GE(hi.z - lo.z, 30.0);  // a real lift hill
}

TEST(TrackIo, showcase_never_comes_within_3m_of_itself_and_goes_vertical_in_its_loop) {
  const vks::Curve ride = vks::load_track(kBundled / "showcase.json").curves.at(0);
  const vks::ReferenceEvaluator ref(vks::make_spline(ride, ride.uniform_spec()));
  constexpr int kPerSegment = 8;
  std::vector<vks::Vec3> samples;
  std::vector<double> along;  // arc length at each sample
  double steepest = 0.0;
  for (std::size_t k = 0; k < ref.segment_count(); ++k) {
    for (int j = 0; j < kPerSegment; ++j) {
      const vks::CurvePoint p = ref.at(k, double(j) / kPerSegment);
      along.push_back(samples.empty() ? 0.0
                                      : along.back() + glm::distance(samples.back(), p.position));
      samples.push_back(p.position);
      steepest = std::max(steepest, std::abs(p.d1.z) / glm::length(p.d1));
    }
  }
  const double length = along.back() + glm::distance(samples.back(), samples.front());
  double closest = 1e300;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    for (std::size_t j = i + 1; j < samples.size(); ++j) {
      const double apart = std::min(along[j] - along[i], length - (along[j] - along[i]));
      if (apart > 15.0) closest = std::min(closest, glm::distance(samples[i], samples[j]));
    }
  }
  EXPECT_GT(closest, 3.0);
  EXPECT_GT(steepest, 0.99);  // only the loop's sides are vertical (the drop is ~63 degrees)
}

// ---- Robustness --------------------------------------------------------------------------------

TEST(TrackIo, mutated_inputs_only_ever_throw_track_error) {
  const std::string sp = "5 0\n.404 -.294 0\t\n1 0 0\n-1.5000000 2e3 -0\n+4 5 6\n7 8 9";
  const std::string json = R"({"format": "vkspline-track", "version": 1, "name": "f", "up": "y",
    "curves": [{"name": "c", "basis": "hermite", "tension": 0.5, "closed": false, "degree": 3,
      "knots": [0, 1, 2], "weights": [1, 1, 1, 1],
      "points": [[0, 0, 0], [1, 0, 0], [2, 1.5e2, -3], [1, 1, 1]]}]})";
  const std::string alphabet = "0123456789.-+eE \t\n\r[]{},:\"nanifxy\\";
  std::mt19937 random(2024);
  const auto pick = [&](std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(random);
  };
  std::size_t parsed = 0;
  for (int round = 0; round < 4000; ++round) {
    const bool is_json = round % 2 == 1;
    std::string text = is_json ? json : sp;
    const std::size_t edits = 1 + pick(4);
    for (std::size_t e = 0; e < edits && !text.empty(); ++e) {
      const std::size_t at = pick(text.size());
      const char c = pick(8) == 0 ? static_cast<char>(pick(256)) : alphabet[pick(alphabet.size())];
      switch (pick(3)) {
        case 0:
          text[at] = c;
          break;
        case 1:
          text.insert(text.begin() + static_cast<std::ptrdiff_t>(at), c);
          break;
        default:
          text.erase(at, 1);
      }
    }
    SCOPED_TRACE(text);
    try {
      const vks::Track track = is_json ? vks::parse_json_track(text, "m.json")
                                       : vks::Track{"m", {vks::parse_sp(text, "m.sp")}, {}};
      for (const vks::Curve& curve : track.curves) {
        for (const vks::Vec3& p : curve.points) {
          ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
        }
      }
      ++parsed;
    } catch (const vks::TrackError& error) {
      ASSERT_GT(std::string(error.what()).size(), 0u);
    } catch (const std::exception& other) {
      FAIL() << "not a TrackError: " << other.what();
    }
  }
  EXPECT_GT(parsed, 0u);  // some mutations stay valid (a digit for a digit)
}
