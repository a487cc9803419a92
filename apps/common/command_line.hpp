// What the tools share about their command lines: option checks whose refusals read like the
// engine's (one line, the option, what it must be, what it got), and the one exit status of
// every command-line mistake, 2, as for a bad file.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

namespace vks::tools {

// A number > 0 ("must be a positive number, got 0").
inline CLI::Validator positive_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double value = 0.0;
        if (!CLI::detail::lexical_cast(text, value) || !(value > 0.0)) {
          return "must be a positive number, got " + text;
        }
        return {};
      },
      "POSITIVE");
}

// A number >= 0.
inline CLI::Validator non_negative_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double value = 0.0;
        if (!CLI::detail::lexical_cast(text, value) || !(value >= 0.0)) {
          return "must be a number at least 0, got " + text;
        }
        return {};
      },
      "NONNEGATIVE");
}

// A whole number in [lo, hi].
inline CLI::Validator whole_range(long long lo, long long hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        long long value = 0;
        if (!CLI::detail::lexical_cast(text, value) || value < lo || value > hi) {
          return "must be a whole number in " + std::to_string(lo) + ".." + std::to_string(hi) +
                 ", got " + text;
        }
        return {};
      },
      "[" + std::to_string(lo) + ".." + std::to_string(hi) + "]");
}

// The exit status for what CLI11's parse threw: help and version print and exit 0; a mistake
// prints one line ("error: --per-segment: must be a positive number, got 0 (see --help)") and
// exits 2, the status of every bad input.
inline int parse_error_status(const CLI::App& app, const CLI::ParseError& error) {
  if (error.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(error);
  std::string message = error.what();
  for (char& c : message) {
    if (c == '\n') c = ' ';
  }
  std::fprintf(stderr, "error: %s (see --help)\n", message.c_str());
  return 2;
}

}  // namespace vks::tools
