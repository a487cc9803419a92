// The JSON reader's compact points (core/track_json_dom.hpp) and the streamed load of .json
// files: the DOM is nlohmann's but for the points, a file loads as its text parses (the same
// track, or the same message at the same line), and a points array past the limit is counted,
// not kept.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/json_lines.hpp"
#include "core/track_json_dom.hpp"
#include "track_test_support.hpp"
#include "vkspline/core/track.hpp"

namespace fs = std::filesystem;
using namespace vks::track_test;
using Json = nlohmann::json;

namespace {

// Several curves over several lines: repeated points (warnings), a NURBS, ints and floats.
const std::string kTrack = R"({
  "format": "vkspline-track",
  "version": 1,
  "name": "streamed",
  "up": "y",
  "curves": [
    {"name": "a", "basis": "bspline",
     "points": [[0, 0, 0],
                [1, 2.5, -3],
                [1, 2.5, -3],
                [4e2, 5, 18446744073709551615],
                [-9223372036854775808, 0.1, 7]]},
    {"basis": "nurbs", "degree": 2, "weights": [1, 2, 1],
     "points": [[0, 0, 0], [1, 1, 0], [2, 0, 0]]}
  ]
})";

// Everything a load gives back, or its error's what(), as text to compare.
std::string outcome(const std::function<vks::Track()>& load) {
  try {
    const vks::Track track = load();
    std::ostringstream out;
    out.precision(17);
    out << track.name << " " << track.curves.size();
    for (const vks::TrackWarning& warning : track.warnings) {
      out << "\n" << warning.file << ":" << warning.line << ": " << warning.message;
    }
    for (const vks::Curve& curve : track.curves) {
      out << "\n" << curve.name << " line " << curve.line << " kind " << curve.kind.index();
      for (const vks::Vec3& p : curve.points) out << " " << p.x << "," << p.y << "," << p.z;
    }
    return out.str();
  } catch (const std::exception& error) {
    return std::string("error: ") + error.what();
  }
}

// The outcome of loading `text` as a file, and of parsing it in memory under the same name.
void expect_file_loads_as_text_parses(const TempDir& dir, const std::string& text) {
  const fs::path path = dir.write("t.json", text);
  const std::string from_file = outcome([&] { return vks::load_track(path); });
  const std::string from_text = outcome([&] { return vks::parse_json_track(text, path.string()); });
  EXPECT_EQ(from_file, from_text) << "text:\n" << text;
}

// nlohmann's DOM of the same text, rebuilt from a TrackDom: each points array from its kept
// points and its first other element. Elements after that one are not kept, so the DOM's
// arrays are cut there too.
Json rebuilt(const vks::TrackDom& dom) {
  Json root = dom.root;
  if (!root.is_object() || !root.contains("curves") || !root["curves"].is_array()) return root;
  for (Json& curve : root["curves"]) {
    if (!curve.is_object() || !curve.contains("points")) continue;
    const vks::PointArray* points = const_cast<vks::TrackDom&>(dom).points_of(curve["points"]);
    if (points == nullptr) continue;
    Json array = Json::array();
    for (const vks::Vec3& p : points->front) array.push_back({p.x, p.y, p.z});
    if (points->first_other) array.push_back(*points->first_other);
    curve["points"] = array;
  }
  return root;
}

Json cut_points_after_first_other(Json root) {
  if (!root.is_object() || !root.contains("curves") || !root["curves"].is_array()) return root;
  for (Json& curve : root["curves"]) {
    if (!curve.is_object() || !curve.contains("points") || !curve["points"].is_array()) continue;
    Json& points = curve["points"];
    for (std::size_t k = 0; k < points.size(); ++k) {
      const Json& p = points[k];
      const bool three_numbers =
          p.is_array() && p.size() == 3 && p[0].is_number() && p[1].is_number() && p[2].is_number();
      if (!three_numbers) {
        points.erase(points.begin() + static_cast<std::ptrdiff_t>(k) + 1, points.end());
        break;
      }
    }
  }
  return root;
}

// Random edits of `text` (a byte replaced, inserted or removed), reproducible.
std::vector<std::string> mutations(const std::string& text, std::size_t count) {
  const std::string alphabet = "0123456789.-e \n[]{},:\"x\\";
  std::mt19937 random(14);
  const auto pick = [&](std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(random);
  };
  std::vector<std::string> out;
  for (std::size_t i = 0; i < count; ++i) {
    std::string t = text;
    for (std::size_t e = 0, edits = 1 + pick(3); e < edits && !t.empty(); ++e) {
      const std::size_t at = pick(t.size());
      const char c = alphabet[pick(alphabet.size())];
      switch (pick(3)) {
        case 0:
          t[at] = c;
          break;
        case 1:
          t.insert(t.begin() + static_cast<std::ptrdiff_t>(at), c);
          break;
        default:
          t.erase(at, 1);
      }
    }
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace

TEST(TrackJsonStream, a_file_loads_as_its_text_parses) {
  TempDir dir;
  const std::vector<std::string> texts = {
      kTrack,
      "\xEF\xBB\xBF" + kTrack,  // a BOM: the lines still count from the file's first
      "\xEF\xBB\xBF",
      "",
      " \n\t\n",
      "{",
      "{\"format\": \"vkspline-track\",\n\"version\": 1, \"curves\": [{\"points\": [[1e999, 0, "
      "0]]}]}",
      track_with_curve("{\"points\": [[0, 0, 0],\n[1, 1],\n[2, 2, 2]]}"),
      track_with_curve("{\"points\": [[0, 0, 0],\n[1, 1, {}],\n[2, 2, 2]]}"),
      track_with_curve("{\"points\": [[0, 0, 0],\n\"p\",\n[2, 2, 2]]}"),
      track_with_curve("{\"points\": []}"),
      track_with_curve("{\"points\": 3}"),
      track_with_curve("{\"points\": [[0, 0, 0]], \"points\": [[1, 1, 1],\n[1, 1, 1]]}"),
      "\xEF\xBB\xBF{\n\"format\": \"vkspline-track\",\n\"version\": 1,\n\"curves\": [{\"tensoin\": "
      "1}]}",
  };
  for (const std::string& text : texts) expect_file_loads_as_text_parses(dir, text);
  for (const std::string& text : mutations(kTrack, 300)) {
    expect_file_loads_as_text_parses(dir, text);
  }
}

TEST(TrackJsonStream, a_bom_keeps_the_lines_of_a_streamed_file) {
  TempDir dir;
  const fs::path path = dir.write("bom.json",
                                  "\xEF\xBB\xBF{\n\"format\": \"vkspline-track\",\n\"version\": "
                                  "1,\n\"curves\": [\n{\"points\": "
                                  "[[0, 0, 0],\n[1, 1]]}]}");
  EXPECT_TRACK_ERROR(vks::load_track(path), path.string(), 6,
                     "curve 1: point 2: expected [x, y, z]");
}

TEST(TrackJsonStream, the_dom_is_nlohmanns_but_for_the_points) {
  std::vector<std::string> texts = mutations(kTrack, 600);
  texts.push_back(kTrack);
  texts.push_back(track_with_curve("{\"points\": [[0, 0, 0], [1, [2], 3], [4, 5, 6]]}"));
  texts.push_back(track_with_curve("{\"points\": [[0, 0, 0], [1, 2, 3, 4], 5]}"));
  texts.push_back(track_with_curve("{\"points\": [{\"a\": [1, 2]}, null]}"));
  // A repeated key: the later value stands, as in nlohmann's DOM.
  texts.push_back(track_with_curve(
      "{\"points\": [[0, 0, 0]], \"name\": \"a\", \"points\": [[1, 1, 1]], \"name\": \"b\"}"));
  std::size_t compared = 0;
  for (const std::string& text : texts) {
    Json expected;
    try {
      expected = Json::parse(text);
    } catch (const Json::exception& error) {
      // Invalid text: the same exception, word for word.
      try {
        (void)vks::parse_track_dom(text, 1000);
        ADD_FAILURE() << "accepted what nlohmann refuses (" << error.what() << "):\n" << text;
      } catch (const Json::exception& ours) {
        EXPECT_EQ(std::string(ours.what()), std::string(error.what())) << text;
        EXPECT_EQ(ours.id, error.id);
      }
      continue;
    }
    const vks::TrackDom dom = vks::parse_track_dom(text, 1000);
    EXPECT_EQ(rebuilt(dom), cut_points_after_first_other(expected)) << text;
    std::istringstream in(text);
    EXPECT_EQ(rebuilt(vks::parse_track_dom(in, 1000)), rebuilt(dom)) << text;
    ++compared;
  }
  EXPECT_GT(compared, 50u);  // enough mutations stay valid JSON
}

TEST(TrackJsonStream, points_past_the_limit_are_counted_not_kept) {
  const std::string text = track_with_curve(
      "{\"points\": [[0, 0, 0], [1, 1, 1], [2, 2, 2], "
      "[3, 3, 3], [4, 4, \"x\"]]}");
  vks::TrackDom dom = vks::parse_track_dom(text, 3);
  ASSERT_EQ(dom.point_arrays.size(), 1u);
  EXPECT_EQ(dom.point_arrays[0].size, 5u);
  EXPECT_TRUE(dom.point_arrays[0].front.empty());
  EXPECT_EQ(dom.point_arrays[0].front.capacity(), 0u);
  EXPECT_FALSE(dom.point_arrays[0].first_other);
  vks::LoadOptions options;
  options.max_points = 3;
  // The count is refused before any element is looked at (the fifth is not a point).
  EXPECT_TRACK_ERROR(vks::parse_json_track(text, "t.json", options), "t.json", 2,
                     "curve 1: has 5 points, more than the limit of 3 (LoadOptions::max_points)");
  options.max_points = 5;
  EXPECT_TRACK_ERROR(vks::parse_json_track(text, "t.json", options), "t.json", 2,
                     "curve 1: point 5 z must be a number, got 'x'");
}

TEST(TrackJsonStream, lines_of_a_stream_are_the_lines_of_its_text) {
  std::vector<std::string> texts = mutations(kTrack, 200);
  texts.push_back(kTrack);
  const std::vector<std::string> pointers = {"",
                                             "/format",
                                             "/curves",
                                             "/curves/0",
                                             "/curves/0/points",
                                             "/curves/0/points/3",
                                             "/curves/1",
                                             "/curves/1/weights",
                                             "/curves/1/weights/2",
                                             "/curves/1/degree"};
  for (const std::string& text : texts) {
    const vks::JsonLines from_text(text);
    std::istringstream in(text);
    const vks::JsonLines from_stream(in);
    for (const std::string& pointer : pointers) {
      EXPECT_EQ(from_stream.line(pointer), from_text.line(pointer)) << pointer << " in\n" << text;
    }
  }
  const vks::JsonLines lines(kTrack);
  EXPECT_EQ(lines.line("/curves/0/points/3"), 11u);
  EXPECT_EQ(lines.line("/curves/1/weights/2"), 13u);
}
