// Helpers shared by the track tests (track_*_test.cpp, one file per operation): where the
// tracks are, a temporary folder, and EXPECT_TRACK_ERROR, which checks a TrackError's file, line
// and message.
#pragma once

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "vkspline/core/track.hpp"

namespace vks::track_test {

namespace fs = std::filesystem;

inline const fs::path kCourse = VKS_USC_TRACKS;
inline const fs::path kBundled = fs::path(VKS_SOURCE_DIR) / "tracks";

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

inline void check_track_error(const std::function<void()>& action, const std::string& file,
                              std::size_t line, const std::vector<std::string>& parts) {
  try {
    action();
  } catch (const TrackError& error) {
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
#define EXPECT_TRACK_ERROR(statement, file, line, ...)                                           \
  do {                                                                                           \
    SCOPED_TRACE(#statement);                                                                    \
    ::vks::track_test::check_track_error([&] { (void)(statement); }, file, line, {__VA_ARGS__}); \
  } while (0)

inline Track json_of(const std::string& text) {
  return parse_json_track(text, "t.json");
}

// A minimal valid track around one curve object's inner text.
inline std::string track_with_curve(const std::string& curve) {
  return "{\"format\": \"vkspline-track\", \"version\": 1, \"curves\": [\n" + curve + "\n]}";
}

inline bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

inline bool same_bits(const Vec3& a, const Vec3& b) {
  return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z);
}

// A macro, since GTEST_SKIP() only returns from the function it is written in.
#define SKIP_WITHOUT_COURSE_TRACKS()                 \
  if (!fs::is_directory(::vks::track_test::kCourse)) \
  GTEST_SKIP() << "no course tracks at " << ::vks::track_test::kCourse

}  // namespace vks::track_test
