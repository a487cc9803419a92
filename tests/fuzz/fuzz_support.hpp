// What the fuzz targets share: the small load limits, the refusals they expect, and checks that
// abort (a finding) when a property breaks.
//
// Each target is one LLVMFuzzerTestOneInput, built twice: by clang with libFuzzer
// (VKSPLINE_BUILD_FUZZERS, scripts/fuzz.sh) and by the ordinary compiler with replay_main.cpp,
// which ctest runs over the committed corpus and every reproducer (fuzz_replay_<target>).
// A vks::Error is the engine's documented refusal of bad input; anything else that escapes
// (another exception type: std::terminate), a crash, a sanitizer report or a hang is a finding.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "vkspline/core/track.hpp"

namespace vks::fuzz {

// Small limits, so that a hostile header is refused before it can allocate much: a lying
// point count must fail at the limit, never reserve what it claims.
inline LoadOptions small_limits() {
  LoadOptions options;
  options.max_file_bytes = std::size_t{1} << 16;
  options.max_points = 4096;
  return options;
}

// A broken property: report it and abort, which both libFuzzer and ctest see as a failure.
[[noreturn]] inline void finding(const char* what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what);
  std::abort();
}

inline void check(bool holds, const char* what) {
  if (!holds) finding(what);
}

// A line a message gives for `text`: one of its lines, or 0 (not tied to a line).
inline void check_line(std::size_t line, std::string_view text) {
  std::size_t lines = 1;
  for (const char c : text) lines += c == '\n' ? 1 : 0;
  check(line <= lines, "a message names a line past the end of the text");
}

// A refusal of `text` read as `file`: when the error names that file, its line is the text's.
inline void check_refusal(const Error& error, std::string_view text, const std::string& file) {
  const auto* track_error = dynamic_cast<const TrackError*>(&error);
  if (track_error != nullptr && track_error->file() == file) check_line(track_error->line(), text);
}

// The same for the warnings of an accepted text.
inline void check_warnings(const std::vector<TrackWarning>& warnings, std::string_view text,
                           const std::string& file) {
  for (const TrackWarning& warning : warnings) {
    if (warning.file == file) check_line(warning.line, text);
  }
}

inline std::string_view as_text(const unsigned char* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace vks::fuzz
