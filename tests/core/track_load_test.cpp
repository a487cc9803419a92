// Loading any track file from disk (load_track): missing, unreadable, empty and oversized
// files of every format are TrackErrors, and no mutation of a valid file is anything else.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "track_test_support.hpp"
#include "vkspline/core/track.hpp"

namespace fs = std::filesystem;
using namespace vks::track_test;

TEST(TrackLoad, rejects_missing_file) {
  TempDir dir;
  const fs::path path = dir.path() / "nope.sp";
  EXPECT_TRACK_ERROR(vks::load_track(path), path.string(), 0, "no such file");
}

TEST(TrackLoad, rejects_a_directory_as_unreadable) {
  TempDir dir;
  fs::create_directories(dir.path() / "folder.sp");
  const fs::path path = dir.path() / "folder.sp";
  EXPECT_TRACK_ERROR(vks::load_track(path), path.string(), 0, "directory", "expected a track file");
}

TEST(TrackLoad, rejects_empty_files_of_every_format) {
  TempDir dir;
  for (const char* name : {"empty.sp", "empty.json", "empty.txt"}) {
    const fs::path path = dir.write(name, "");
    EXPECT_TRACK_ERROR(vks::load_track(path), path.string(), 1, "empty", "expected");
  }
  const fs::path blank = dir.write("blank.sp", " \n\t\n\n");
  EXPECT_TRACK_ERROR(vks::load_track(blank), blank.string(), 1, "empty",
                     "expected a header \"N\" or \"N T\"");
}

TEST(TrackLoad, rejects_file_over_max_file_bytes) {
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

TEST(TrackLoad, mutated_inputs_only_ever_throw_track_error) {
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
