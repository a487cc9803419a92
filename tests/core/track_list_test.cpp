// Reading classic track lists: entries resolve against the list's own folder, counts must
// match, and lists that include themselves or nest too deep fail at the line to change.
#include <gtest/gtest.h>

#include <string>

#include "track_test_support.hpp"
#include "vkspline/core/track.hpp"

namespace fs = std::filesystem;
using namespace vks::track_test;

TEST(TrackList, course_track_list_loads_its_curves_relative_to_its_folder) {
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

TEST(TrackList, track_list_resolves_paths_relative_to_its_own_folder) {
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

TEST(TrackList, track_list_rejects_a_missing_entry_at_its_line) {
  TempDir dir;
  const fs::path list = dir.write("list.txt", "1\n\nsplines/gone.sp\n");
  EXPECT_TRACK_ERROR(vks::load_track(list), list.string(), 3, "'splines/gone.sp' not found",
                     "relative to the list's folder");
}

TEST(TrackList, track_list_rejects_counts_that_do_not_match_its_paths) {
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

TEST(TrackList, track_list_including_itself_fails_cleanly) {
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

TEST(TrackList, track_list_nesting_is_limited) {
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
