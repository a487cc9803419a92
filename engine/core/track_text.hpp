// What the track readers and the writer share about text: tokens quoted in messages, counts in
// words, case, the BOM, the size limit and numbers written as JSON writes them.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "vkspline/core/track.hpp"

namespace vks::track_text {

// 'token', cut to a readable length ("'0123...'").
std::string quote(std::string_view token);
// "1 point", "3 points".
std::string plural(std::size_t n, std::string_view word);
// "st", "nd", "rd" or "th" for n.
std::string ordinal_suffix(std::size_t n);
std::string lower(std::string_view text);
std::string_view strip_bom(std::string_view text);

// Blanks separate tokens on a line; spaces also end lines.
inline bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}
inline bool is_space(char c) {
  return is_blank(c) || c == '\n';
}

// The way around the file size limit, for its messages.
inline constexpr std::string_view kSplitFile = ": split the track into files named by a track list";

// Throws TrackError (line 0) when the text is larger than options.max_file_bytes.
void check_size(std::string_view text, const std::string& file, const LoadOptions& options);

// The double as the JSON writer writes it: the shortest form that parses back to the same bits
// ("0.5", "-0.0", "1e+16").
std::string json_number(double value);

}  // namespace vks::track_text
