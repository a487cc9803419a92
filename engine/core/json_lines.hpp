// Where the values of a valid JSON text start, so that the track reader's schema errors can
// name a line (nlohmann's DOM keeps no positions).
#pragma once

#include <cstddef>
#include <istream>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace vks {

// A JSON pointer's reference token for an object key: "~" as "~0", "/" as "~1" (RFC 6901).
std::string escape_pointer_token(std::string_view key);

// Keeps the values down to depth 3 by JSON pointer (the top keys, the curves, their keys) and
// the elements of arrays at depth 3 by index (points, knots, weights: one number each); deeper
// values report their parent's line.
class JsonLines {
 public:
  // The text must be valid JSON (nlohmann accepted it); on anything else the walk stops,
  // leaving the values after that point at their parents' lines.
  explicit JsonLines(std::string_view text);
  // The same walk over a stream, read once from where it stands to its end (a file: the text
  // need not be in memory).
  explicit JsonLines(std::istream& in);

  // The 1-based line where the value at `pointer` ("" the root, "/curves/0/points/3") starts.
  std::size_t line(std::string pointer) const;

 private:
  class Scanner;

  std::unordered_map<std::string, std::size_t> values_;
  std::unordered_map<std::string, std::vector<std::size_t>> elements_;
};

}  // namespace vks
