#include "core/track_text.hpp"

#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>

namespace vks::track_text {

namespace {

// Tokens echoed in messages are cut to this many characters.
constexpr std::size_t kMaxEcho = 40;
constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";

}  // namespace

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

void check_size(std::string_view text, const std::string& file, const LoadOptions& options) {
  if (text.size() > options.max_file_bytes) {
    throw TrackError(file, 0,
                     "the file is " + std::to_string(text.size()) +
                         " bytes, more than the limit of " +
                         std::to_string(options.max_file_bytes) + " (LoadOptions::max_file_bytes)" +
                         std::string(kSplitFile));
  }
}

std::string json_number(double value) {
  return nlohmann::json(value).dump();
}

}  // namespace vks::track_text
