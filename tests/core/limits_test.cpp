// Every limit of the core says which limit it is and the way around it (README, "Limits"):
// the file size, the points of a curve, the nesting and the count of track lists, the
// vertices of a subdivision, the lines of a segment and the recursion depth.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "track_test_support.hpp"
#include "vkspline/core/error.hpp"
#include "vkspline/core/nurbs.hpp"
#include "vkspline/core/rational_subdivision.hpp"
#include "vkspline/core/reference.hpp"
#include "vkspline/core/spline.hpp"
#include "vkspline/core/subdivision.hpp"
#include "vkspline/core/track.hpp"

namespace fs = std::filesystem;
using namespace vks::track_test;

namespace {

// The message of the vks::Error that `action` throws, with its code; "" when none.
template <typename Action>
std::string error_of(Action action, vks::ErrorCode expected) {
  try {
    action();
  } catch (const vks::Error& error) {
    EXPECT_EQ(error.code(), expected) << error.what();
    return error.what();
  }
  ADD_FAILURE() << "nothing was thrown";
  return {};
}

const std::vector<vks::Vec3> kPoints = {{0, 0, 0}, {1, 0, 0}, {2, 1, 0}, {3, 1, 1}, {4, 0, 1}};

}  // namespace

TEST(Limits, the_file_size_names_its_option_and_a_track_list) {
  TempDir dir;
  const std::string text = "2 0\n0 0 0\n1 1 1\n";
  vks::LoadOptions options;
  options.max_file_bytes = 8;
  for (const char* name : {"big.sp", "big.json", "big.txt"}) {
    const fs::path path = dir.write(name, text);
    EXPECT_TRACK_ERROR(vks::load_track(path, options), path.string(), 0,
                       "the file is 16 bytes, more than the limit of 8 "
                       "(LoadOptions::max_file_bytes): split the track into files named by a "
                       "track list");
  }
  EXPECT_TRACK_ERROR(vks::parse_json_track(text, "t.json", options), "t.json", 0,
                     "(LoadOptions::max_file_bytes): split the track into files named by a "
                     "track list");
}

TEST(Limits, the_points_of_a_curve_name_their_option_and_a_split) {
  vks::LoadOptions options;
  options.max_points = 2;
  EXPECT_TRACK_ERROR(vks::parse_sp("3\n0 0 0\n1 1 1\n2 2 2\n", "t.sp", options), "t.sp", 1,
                     "header: says 3 points, more than the limit of 2 (LoadOptions::max_points): "
                     "split the curve into files named by a track list");
  EXPECT_TRACK_ERROR(
      vks::parse_json_track(track_with_curve("{\"points\": [[0, 0, 0], [1, 1, 1], [2, 2, 2]]}"),
                            "t.json", options),
      "t.json", 2,
      "curve 1: has 3 points, more than the limit of 2 (LoadOptions::max_points): split the "
      "curve into several curves");
}

TEST(Limits, nested_track_lists_say_to_flatten_them) {
  TempDir dir;
  dir.write("end.sp", "1\n0 0 0\n");
  dir.write("l9.txt", "1\nend.sp\n");
  for (int i = 0; i < 9; ++i) {
    dir.write("l" + std::to_string(i) + ".txt", "1\nl" + std::to_string(i + 1) + ".txt\n");
  }
  EXPECT_TRACK_ERROR(vks::load_track(dir.path() / "l0.txt"), (dir.path() / "l7.txt").string(), 2,
                     "track lists nest more than 8 deep here (listing 'l8.txt'): flatten the "
                     "lists (name the files in fewer levels of lists)");
}

TEST(Limits, the_files_of_one_load_say_to_put_curves_in_one_track) {
  TempDir dir;
  dir.write("p.sp", "1\n0 0 0\n");
  std::string list = "4096\n";
  for (int i = 0; i < 4096; ++i) list += "p.sp\n";
  const fs::path path = dir.write("many.txt", list);
  // The list and 4096 files: one more than the limit, refused at the last file.
  EXPECT_TRACK_ERROR(vks::load_track(path), (dir.path() / "p.sp").string(), 0,
                     "the track lists name more than 4096 files in all: put several curves in "
                     "one .json track");
}

TEST(Limits, the_vertices_of_a_subdivision_name_their_option_and_the_way_around) {
  const vks::Spline spline(kPoints, {});
  const vks::ReferenceEvaluator curve(spline);
  vks::SubdivisionOptions options;
  options.length = 0.01;
  options.max_vertices = 100;
  EXPECT_EQ(
      error_of([&] { (void)vks::subdivide(curve, false, options); }, vks::ErrorCode::LimitExceeded),
      "the subdivision would emit more than 100 vertices "
      "(SubdivisionOptions::max_vertices); use a larger length or tolerance");
}

TEST(Limits, the_lines_of_a_segment_say_to_use_a_larger_length) {
  const std::string expected =
      "a segment needs more than 4e9 lines (a 32-bit count); use a larger length or tolerance";
  const vks::Spline spline(kPoints, {});
  const vks::ReferenceEvaluator curve(spline);
  vks::SubdivisionOptions options;
  options.length = 1e-12;
  EXPECT_EQ(
      error_of([&] { (void)vks::subdivide(curve, false, options); }, vks::ErrorCode::LimitExceeded),
      expected);
  const vks::NurbsCurve nurbs(3, kPoints, {}, vks::clamped_knots(3, kPoints.size()));
  EXPECT_EQ(
      error_of([&] { (void)vks::subdivide_pieces(vks::bezier_pieces(nurbs), false, options); },
               vks::ErrorCode::LimitExceeded),
      expected);
}

TEST(Limits, the_recursion_depth_says_what_it_allows_and_what_it_got) {
  vks::SubdivisionOptions options;
  options.mode = vks::SubdivisionMode::Recursive;
  options.max_depth = 41;
  EXPECT_EQ(error_of([&] { vks::validate(options); }, vks::ErrorCode::BadInput),
            "the recursion depth limit must be at most 40 (2^40 lines a segment), got 41");
  options.max_depth = 40;
  EXPECT_NO_THROW(vks::validate(options));
}
