// The DOM of a JSON track file as nlohmann's parser builds it, except each curve's "points"
// ("/curves/K/points", an array), which is kept as its numbers: 24 bytes a point instead of
// the 100 or more that nlohmann's nodes take, so that a file of ten million points loads in
// a small multiple of the points' own size (docs/BENCHMARKS.md, "Scale").
#pragma once

#include <cstddef>
#include <istream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vkspline/core/track.hpp"
#include "vkspline/core/vec.hpp"

namespace vks {

// One curve's "points" array, as read.
struct PointArray {
  std::size_t size = 0;     // its elements, all of them
  std::vector<Vec3> front;  // the elements before the first that is not 3 numbers, as read
                            // (the file's axes); empty once `size` passes the limit
  // That first element as nlohmann would hold it (index front.size()), if there is one.
  std::optional<nlohmann::json> first_other;
};

struct TrackDom {
  // A curve's "points" array stands here as a binary value (which JSON text cannot make)
  // whose subtype is its index in point_arrays: see points_of.
  nlohmann::json root;
  std::vector<PointArray> point_arrays;

  // The PointArray that `value` stands for, or nullptr when it is a value of the text.
  PointArray* points_of(const nlohmann::json& value);
};

// Parses valid JSON text as nlohmann::json::parse would, keeping the points as above; throws
// nlohmann's exceptions, with their messages and positions, on anything else. Elements past
// `max_points` in one array are counted, not kept (the reader refuses the curve).
TrackDom parse_track_dom(std::string_view text, std::size_t max_points);
// The same from a stream read to its end (a file: the text need not be in memory).
TrackDom parse_track_dom(std::istream& in, std::size_t max_points);

// parse_json_track on a stream at the start of the text (a file), which is read twice (the DOM,
// then the lines) and never held in memory whole. nullopt when the text is not valid JSON:
// parse_json_track on the text then says why and where. Otherwise as parse_json_track: the
// track, or TrackError for what does not follow the schema. Implemented in
// track_json_reader.cpp.
std::optional<Track> read_json_track(std::istream& in, const std::string& file,
                                     const LoadOptions& options);

}  // namespace vks
