// The process's resident memory as Linux reports it in /proc/self, for the benchmarks and the
// tests that measure memory (bench/, tests/core/track_scale_test.cpp). Internal.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>

namespace vks {

// A "VmHWM:" (peak) or "VmRSS:" (now) line of /proc/self/status, in bytes; nullopt where
// there is no such line (no /proc).
inline std::optional<double> proc_status_bytes(const char* key) {
  std::ifstream status("/proc/self/status");
  std::string line;
  const std::size_t key_length = std::strlen(key);
  while (std::getline(status, line)) {
    if (line.compare(0, key_length, key) == 0) {
      return std::strtod(line.c_str() + key_length, nullptr) * 1024.0;  // "  1234 kB"
    }
  }
  return std::nullopt;
}

// Resets the peak RSS (VmHWM) to the RSS now (Linux 4.0+: "5" to /proc/self/clear_refs), so
// that what follows is measured alone. False where the write fails.
inline bool reset_peak_rss() {
  std::ofstream clear_refs("/proc/self/clear_refs");
  clear_refs << "5";
  return static_cast<bool>(clear_refs.flush());
}

}  // namespace vks
