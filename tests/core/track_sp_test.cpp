// Reading classic course spline files (.sp): the course files load as they are, and every
// malformed file is a TrackError naming the file, the line and what was expected.
#include <gtest/gtest.h>

#include <chrono>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "track_test_support.hpp"
#include "vkspline/core/track.hpp"

namespace fs = std::filesystem;
using namespace vks::track_test;

namespace {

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

TEST(TrackSp, course_sp_files_are_exactly_the_inventory) {
  SKIP_WITHOUT_COURSE_TRACKS();
  std::set<std::string> found;
  for (const auto& entry : fs::directory_iterator(kCourse / "splines")) {
    if (entry.path().extension() == ".sp") found.insert(entry.path().filename().string());
  }
  std::set<std::string> expected;
  for (const InventoryRow& row : kInventory) expected.insert(row.file);
  EXPECT_EQ(found, expected) << "a course file was added or removed: update the inventory";
}

TEST(TrackSp, every_course_sp_file_loads_with_its_inventory_count) {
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

TEST(TrackSp, star_reads_leading_dot_decimals_bare_integers_and_a_trailing_tab) {
  SKIP_WITHOUT_COURSE_TRACKS();
  const vks::Track track = vks::load_track(kCourse / "splines/star.sp");
  const std::vector<vks::Vec3>& p = track.curves.at(0).points;
  ASSERT_EQ(p.size(), 13u);
  EXPECT_EQ(p[0], vks::Vec3(0.404, -0.294, 0.0));  // ".404 -.294 0<TAB>"
  EXPECT_EQ(p[1], vks::Vec3(1.0, 0.0, 0.0));       // "1 0 0"
  EXPECT_EQ(p[6], vks::Vec3(-0.5, 0.0, 0.0));      // "-.5 0 0"
}

TEST(TrackSp, course_values_parse_exactly_without_the_type_field_shifting_them) {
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

TEST(TrackSp, sp_header_may_be_n_or_n_and_type) {
  const vks::Curve bare = vks::parse_sp("2\n1 2 3\n4 5 6\n", "a.sp");
  const vks::Curve typed = vks::parse_sp("2 0\n1 2 3\n4 5 6\n", "a.sp");
  ASSERT_EQ(bare.points.size(), 2u);
  EXPECT_EQ(bare.points, typed.points);
  EXPECT_EQ(bare.points[0], vks::Vec3(1, 2, 3));
  EXPECT_EQ(bare.name, "a");
}

TEST(TrackSp, sp_accepts_crlf_bom_tabs_blank_lines_and_plus_signs) {
  const vks::Curve c =
      vks::parse_sp("\xEF\xBB\xBF\r\n\n 3\t7 \r\n\t+1\t.5  -2.\r\n\n4 5 6\n1e1 0 0", "b.sp");
  EXPECT_EQ(c.line, 3u);  // the header's line, after two blank ones
  ASSERT_EQ(c.points.size(), 3u);
  EXPECT_EQ(c.points[0], vks::Vec3(1.0, 0.5, -2.0));
  EXPECT_EQ(c.points[2], vks::Vec3(10.0, 0.0, 0.0));
}

TEST(TrackSp, sp_y_up_points_are_converted_to_z_up) {
  vks::LoadOptions options;
  options.classic_up = vks::UpAxis::Y;
  const vks::Curve c = vks::parse_sp("2\n1 2 3\n0 1 0\n", "y.sp", options);
  EXPECT_EQ(c.points[0], vks::Vec3(1, -3, 2));  // (x, y, z)_zup = (x, -z, y)_yup
  EXPECT_EQ(c.points[1], vks::Vec3(0, 0, 1));   // y-up "up" is z-up "up"
  EXPECT_EQ(vks::to_z_up({1, 2, 3}, vks::UpAxis::Z), vks::Vec3(1, 2, 3));
}

TEST(TrackSp, rejects_non_numeric_header) {
  EXPECT_TRACK_ERROR(vks::parse_sp("abc\n0 0 0\n", "h.sp"), "h.sp", 1,
                     "expected the point count N (a whole number), got 'abc'");
  EXPECT_TRACK_ERROR(vks::parse_sp("\n3.5 0\n", "h.sp"), "h.sp", 2, "got '3.5'");
  EXPECT_TRACK_ERROR(vks::parse_sp("3 x\n", "h.sp"), "h.sp", 1, "expected the type T", "got 'x'");
}

TEST(TrackSp, rejects_negative_header) {
  EXPECT_TRACK_ERROR(vks::parse_sp("-3 0\n0 0 0\n", "h.sp"), "h.sp", 1, "must not be negative",
                     "'-3'");
}

TEST(TrackSp, rejects_missing_header_seen_as_a_line_of_three_values) {
  EXPECT_TRACK_ERROR(vks::parse_sp("0 0 0\n1 1 1\n", "h.sp"), "h.sp", 1,
                     "expected \"N\" or \"N T\"", "got 3 values", "header missing");
}

TEST(TrackSp, rejects_header_over_max_points_and_zero_points) {
  vks::LoadOptions options;
  options.max_points = 2;
  EXPECT_TRACK_ERROR(vks::parse_sp("3 0\n0 0 0\n1 1 1\n2 2 2\n", "h.sp", options), "h.sp", 1,
                     "says 3 points", "limit of 2");
  EXPECT_TRACK_ERROR(vks::parse_sp("0 0\n", "h.sp"), "h.sp", 1, "0 points", "at least one");
  EXPECT_TRACK_ERROR(vks::parse_sp("99999999999999999999999 0\n", "h.sp"), "h.sp", 1, "too large");
}

TEST(TrackSp, rejects_header_claiming_more_points_than_file) {
  std::string text = "10 0\n";
  for (int i = 0; i < 7; ++i) text += std::to_string(i) + " 0 0\n";
  EXPECT_TRACK_ERROR(vks::parse_sp(text, "short.sp"), "short.sp", 1,
                     "header says 10 points, file has 7");
}

TEST(TrackSp, rejects_more_points_than_header_says) {
  // The course starter read until EOF into a buffer of N points: an overflow. Here it is an
  // error at the first line past the N points.
  EXPECT_TRACK_ERROR(vks::parse_sp("2 0\n0 0 0\n1 1 1\n\n2 2 2\n", "long.sp"), "long.sp", 5,
                     "says 2 points", "expected the end of the file after point 2");
}

TEST(TrackSp, rejects_non_numeric_tokens_naming_point_and_axis) {
  EXPECT_TRACK_ERROR(vks::parse_sp("2 0\n0 0 0\n1 abc 1\n", "n.sp"), "n.sp", 3, "point 2",
                     "expected a number for y, got 'abc'");
  EXPECT_TRACK_ERROR(vks::parse_sp("1 0\n0x10 0 0\n", "n.sp"), "n.sp", 2, "for x, got '0x10'");
  EXPECT_TRACK_ERROR(vks::parse_sp("1 0\n1,5 0 0\n", "n.sp"), "n.sp", 2, "got '1,5'");
}

TEST(TrackSp, rejects_lines_with_two_or_four_numbers) {
  EXPECT_TRACK_ERROR(vks::parse_sp("2 0\n0 0 0\n1 1\n", "c.sp"), "c.sp", 3, "point 2",
                     "expected 3 numbers \"x y z\", got 2 values");
  EXPECT_TRACK_ERROR(vks::parse_sp("2 0\n0 0 0 0\n1 1 1\n", "c.sp"), "c.sp", 2, "point 1",
                     "got 4 values");
}

TEST(TrackSp, rejects_nan_and_infinite_values) {
  for (const char* token : {"nan", "NaN", "-nan", "inf", "-inf", "Infinity"}) {
    SCOPED_TRACE(token);
    const std::string text = "2 0\n0 0 0\n1 1 " + std::string(token) + "\n";
    EXPECT_TRACK_ERROR(vks::parse_sp(text, "f.sp"), "f.sp", 3, "point 2",
                       "expected a finite number for z", std::string("'") + token + "'");
  }
  EXPECT_TRACK_ERROR(vks::parse_sp("1 0\n1e999 0 0\n", "f.sp"), "f.sp", 2, "out of range");
}

TEST(TrackSp, hostile_header_fails_quickly_without_allocating) {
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

TEST(TrackSp, duplicate_points_warn_with_their_line) {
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

TEST(TrackSp, duplicate_warnings_are_capped_per_curve) {
  std::string text = "100 0\n";
  for (int i = 0; i < 100; ++i) text += "1 2 3\n";
  std::vector<vks::TrackWarning> warnings;
  vks::parse_sp(text, "many.sp", {}, warnings);
  ASSERT_EQ(warnings.size(), 11u);
  EXPECT_EQ(warnings.back().message, "89 more repeated points not listed");
  EXPECT_EQ(warnings.back().line, 13u);
}
