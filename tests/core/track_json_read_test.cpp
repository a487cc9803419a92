// Reading the native JSON format: every key of the schema, the kinds of curve it makes, and
// every malformed value a TrackError at the line of the value to change.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "track_test_support.hpp"
#include "vkspline/core/track.hpp"

namespace fs = std::filesystem;
using namespace vks::track_test;

TEST(TrackJsonRead, json_reads_every_field_of_the_schema) {
  const vks::Track track = json_of(R"({
    "format": "vkspline-track",
    "version": 1,
    "name": "demo",
    "up": "z",
    "curves": [
      {"name": "first", "basis": "bspline", "tension": 0.25, "closed": true, "degree": 3,
       "knots": [0, 1, 2, 3, 4, 5, 6, 7], "weights": [1, 2, 0.5, 1],
       "points": [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 1e-3]]},
      {"points": [[1, 2, 3]]}
    ]
  })");
  EXPECT_EQ(track.name, "demo");
  ASSERT_EQ(track.curves.size(), 2u);
  const vks::Curve& a = track.curves[0];
  EXPECT_EQ(a.name, "first");
  EXPECT_EQ(a.uniform_spec().basis, vks::BasisType::BSpline);
  EXPECT_EQ(a.uniform_spec().tension, 0.25);
  EXPECT_TRUE(a.uniform_spec().closed);
  EXPECT_TRUE(a.spec_from_file());
  EXPECT_EQ(a.file, "t.json");
  EXPECT_EQ(a.line, 7u);
  EXPECT_EQ(a.points[3], vks::Vec3(0, 1, 0.001));
  ASSERT_NE(a.file_keys(), nullptr);
  EXPECT_EQ(a.file_keys()->knots.size(), 8u);
  EXPECT_EQ(a.file_keys()->weights, (std::vector<double>{1, 2, 0.5, 1}));
  const vks::Curve& b = track.curves[1];
  EXPECT_EQ(b.name, "curve 2");
  EXPECT_FALSE(b.spec_from_file());
  EXPECT_EQ(b.uniform_spec().basis, vks::CurveSpec{}.basis);
  EXPECT_EQ(b.line, 10u);
  // Knots and weights are kept but unused: each says so once.
  ASSERT_EQ(track.warnings.size(), 2u);
  EXPECT_EQ(track.warnings[0].line, 8u);
  EXPECT_NE(track.warnings[0].message.find("\"knots\" are kept but not used"), std::string::npos);
}

TEST(TrackJsonRead, json_name_defaults_to_the_file_stem) {
  const vks::Track track =
      vks::parse_json_track(track_with_curve("{\"points\": [[0,0,0]]}"), "dir/ride.json");
  EXPECT_EQ(track.name, "ride");
}

TEST(TrackJsonRead, json_y_up_points_are_converted_to_z_up) {
  const vks::Track track = json_of(
      R"({"format": "vkspline-track", "version": 1, "up": "y", "curves": [{"points": [[1, 2, 3]]}]})");
  EXPECT_EQ(track.curves.at(0).points.at(0), vks::Vec3(1, -3, 2));
}

TEST(TrackJsonRead, json_rejects_invalid_syntax_at_its_line) {
  EXPECT_TRACK_ERROR(json_of("{\n  \"format\": \"vkspline-track\",\n  \"version\": 1,,\n}"),
                     "t.json", 3, "invalid JSON", "syntax error");
  EXPECT_TRACK_ERROR(json_of("{\"format\":\n\n"), "t.json", 3, "invalid JSON",
                     "unexpected end of input");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"points\": [[0, 0,\n NaN]]}")), "t.json", 3,
                     "invalid JSON");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"points\": [[0, 0, 0]], \n\"tension\": 1e999}")),
                     "t.json", 3, "invalid JSON", "number overflow", "1e999");
}

TEST(TrackJsonRead, json_rejects_wrong_format_and_version) {
  EXPECT_TRACK_ERROR(json_of("[1, 2]"), "t.json", 1, "expected a JSON object");
  EXPECT_TRACK_ERROR(json_of(R"({"version": 1, "curves": []})"), "t.json", 1,
                     "missing \"format\": \"vkspline-track\"");
  EXPECT_TRACK_ERROR(json_of("{\n\"format\": \"geojson\", \"version\": 1}"), "t.json", 2,
                     "\"format\" must be \"vkspline-track\", got 'geojson'");
  EXPECT_TRACK_ERROR(json_of(R"({"format": "vkspline-track", "curves": []})"), "t.json", 1,
                     "missing \"version\"");
  EXPECT_TRACK_ERROR(json_of("{\"format\": \"vkspline-track\",\n \"version\": 2}"), "t.json", 2,
                     "version 2 is newer than this loader", "reads version 1");
  EXPECT_TRACK_ERROR(json_of(R"({"format": "vkspline-track", "version": "1"})"), "t.json", 1,
                     "\"version\" must be a whole number", "got '1'");
  EXPECT_TRACK_ERROR(json_of(R"({"format": "vkspline-track", "version": 0})"), "t.json", 1,
                     "version 0 does not exist");
}

TEST(TrackJsonRead, json_rejects_unknown_keys_naming_them) {
  EXPECT_TRACK_ERROR(
      json_of("{\"format\": \"vkspline-track\", \"version\": 1,\n\"colour\": 1, \"curves\": []}"),
      "t.json", 2, "unknown key 'colour' at the top level", "known: format, version");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"name\": \"lift\",\n \"tensoin\": 0.5,\n "
                                              "\"points\": [[0,0,0]]}")),
                     "t.json", 3, "unknown key 'tensoin' in curve 1 ('lift')",
                     "known: name, basis, tension");
}

TEST(TrackJsonRead, json_rejects_missing_or_empty_curves_and_points) {
  EXPECT_TRACK_ERROR(json_of(R"({"format": "vkspline-track", "version": 1})"), "t.json", 1,
                     "missing \"curves\"");
  EXPECT_TRACK_ERROR(json_of("{\"format\": \"vkspline-track\", \"version\": 1,\n\"curves\": []}"),
                     "t.json", 2, "\"curves\" is empty");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"name\": \"x\"}")), "t.json", 2,
                     "curve 1 ('x'): missing \"points\"");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"points\": []}")), "t.json", 2,
                     "\"points\" is empty");
}

TEST(TrackJsonRead, json_rejects_wrong_types_at_their_lines) {
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"points\": [[0,0,0]],\n\"tension\": \"0.5\"}")),
                     "t.json", 3, "\"tension\" must be a number, got '0.5'");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"points\": [[0,0,0]],\n\"closed\": 1}")), "t.json",
                     3, "\"closed\" must be true or false, got 1");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"points\": {\"x\": 1}}")), "t.json", 2,
                     "\"points\" must be an array");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"points\": [\n[0,0,0],\n[1,1]]}")), "t.json", 4,
                     "curve 1: point 2: expected [x, y, z] (3 numbers), got an array of 2 values");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"points\": [\n[0,0,0],\n[1,\"1\",1]]}")), "t.json",
                     4, "point 2 y must be a number, got '1'");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"points\": [[0,0,0]], \"name\": 7}")), "t.json", 2,
                     "\"name\" must be a string, got 7");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("[0, 0, 0]")), "t.json", 2,
                     "curve 1: expected a curve object");
  EXPECT_TRACK_ERROR(
      json_of(R"({"format": "vkspline-track", "version": 1, "up": "x", "curves": []})"), "t.json",
      1, "\"up\" must be \"z\" or \"y\", got 'x'");
}

TEST(TrackJsonRead, json_rejects_unknown_basis_listing_the_valid_names) {
  EXPECT_TRACK_ERROR(
      json_of(
          track_with_curve("{\"name\": \"c\", \"points\": [[0,0,0]],\n\"basis\": \"t-spline\"}")),
      "t.json", 3, "unknown basis 't-spline'", "(valid: " + vks::basis_name_list() + ", nurbs)");
  // Basis names are case-insensitive.
  const vks::Track track =
      json_of(track_with_curve("{\"basis\": \"Catmull-Rom\", \"points\": [[0,0,0]]}"));
  EXPECT_EQ(track.curves[0].uniform_spec().basis, vks::BasisType::CatmullRom);
}

TEST(TrackJsonRead, json_rejects_bad_degree_knots_and_weights) {
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"points\": [[0,0,0]],\n\"degree\": 2}")), "t.json",
                     3, "\"degree\" must be 3", "got 2");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"points\": [[0,0,0]], \"knots\": [0,\n 2,\n 1]}")),
                     "t.json", 4, "knot 3 is smaller than knot 2");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"points\": [[0,0,0]],\n\"weights\": [1, 2]}")),
                     "t.json", 3, "\"weights\" has 2 values for 1 point");
  EXPECT_TRACK_ERROR(json_of(track_with_curve("{\"points\": [[0,0,0]], \"weights\": [\n-1]}")),
                     "t.json", 3, "weight 1 must be positive, got -1");
}

TEST(TrackJsonRead, json_reads_nurbs_degree_knots_weights_and_their_defaults) {
  const vks::Track track = json_of(track_with_curve(
      "{\"name\": \"arc\", \"basis\": \"NURBS\", \"degree\": 2, \"knots\": [0, 0, 0, 1, 2, 2, 2],\n"
      " \"weights\": [1, 0.5, 2, 1], \"points\": [[0,0,0], [1,0,0], [1,1,0], [2,1,0]]},\n"
      "{\"basis\": \"nurbs\", \"points\": [[0,0,0], [1,0,0], [1,1,0], [0,1,0], [0,2,0]]},\n"
      "{\"basis\": \"nurbs\", \"degree\": 4, \"knots\": \"uniform\",\n"
      " \"points\": [[0,0,0], [1,0,0], [1,1,0], [0,1,0], [0,2,0]]},\n"
      "{\"basis\": \"nurbs\", \"closed\": true, \"points\": [[0,0,0], [1,0,0], [1,1,0]]},\n"
      "{\"basis\": \"nurbs\", \"closed\": true, \"degree\": 1, \"knots\": [0, 1, 3, 4],\n"
      " \"points\": [[0,0,0], [1,0,0], [1,1,0]]}"));
  EXPECT_TRUE(track.warnings.empty()) << track.warnings.front().message;  // knots, weights used
  ASSERT_EQ(track.curves.size(), 5u);
  const vks::Curve& arc = track.curves[0];
  const vks::NurbsParams* arc_nurbs = arc.as<vks::NurbsParams>();
  ASSERT_NE(arc_nurbs, nullptr);
  EXPECT_TRUE(arc.spec_from_file());
  EXPECT_EQ(arc_nurbs->degree, 2);
  EXPECT_EQ(arc_nurbs->knot_form, vks::KnotForm::Explicit);
  EXPECT_EQ(arc_nurbs->knots, (std::vector<double>{0, 0, 0, 1, 2, 2, 2}));
  EXPECT_EQ(arc_nurbs->weights, (std::vector<double>{1, 0.5, 2, 1}));
  const vks::NurbsCurve a = vks::make_nurbs(arc);
  EXPECT_TRUE(a.rational());
  EXPECT_EQ(a.span_count(), 2u);
  // Defaults: degree 3, clamped knots, unit weights.
  const vks::Curve& plain = track.curves[1];
  ASSERT_NE(plain.as<vks::NurbsParams>(), nullptr);
  EXPECT_EQ(plain.as<vks::NurbsParams>()->degree, 3);
  EXPECT_EQ(plain.as<vks::NurbsParams>()->knot_form, vks::KnotForm::Clamped);
  const vks::NurbsCurve b = vks::make_nurbs(plain);
  EXPECT_EQ(std::vector<double>(b.knots().begin(), b.knots().end()), vks::clamped_knots(3, 5));
  EXPECT_FALSE(b.rational());
  EXPECT_EQ(vks::make_nurbs(track.curves[2]).t_min(), 0.0);
  EXPECT_EQ(vks::make_nurbs(track.curves[2]).knots().front(), -4.0);  // u_i = i - p
  // Closed: periodic knots by default, or the n + 1 given around the loop.
  ASSERT_NE(track.curves[3].as<vks::NurbsParams>(), nullptr);
  EXPECT_EQ(track.curves[3].as<vks::NurbsParams>()->knot_form, vks::KnotForm::Periodic);
  const vks::NurbsCurve ring = vks::make_nurbs(track.curves[3]);
  EXPECT_EQ(ring.point_count(), 6u);  // 3 points, 3 wrapped
  EXPECT_EQ(ring.t_max(), 3.0);
  const vks::NurbsCurve triangle = vks::make_nurbs(track.curves[4]);
  EXPECT_EQ(triangle.t_max(), 4.0);
  EXPECT_EQ(triangle.position(3.0), vks::Vec3(1, 1, 0));  // degree 1 passes through its points
  EXPECT_EQ(triangle.position(3.5), vks::Vec3(0.5, 0.5, 0));
}

TEST(TrackJsonRead, json_nurbs_rejects_bad_degree_knots_and_weights_at_their_lines) {
  const std::string four = "\"points\": [[0,0,0], [1,0,0], [1,1,0], [0,1,0]]";
  const auto nurbs = [&](const std::string& rest) {
    return json_of(track_with_curve("{\"basis\": \"nurbs\", " + four + ",\n" + rest + "}"));
  };
  EXPECT_TRACK_ERROR(nurbs("\"degree\": 0"), "t.json", 3,
                     "\"degree\" must be a whole number from 1 to 7, got 0");
  EXPECT_TRACK_ERROR(nurbs("\"degree\": 8"), "t.json", 3, "from 1 to 7, got 8");
  EXPECT_TRACK_ERROR(nurbs("\"degree\": 2.5"), "t.json", 3, "got 2.5");
  EXPECT_TRACK_ERROR(nurbs("\"degree\": \"3\""), "t.json", 3, "got '3'");
  EXPECT_TRACK_ERROR(nurbs("\"degree\": 18446744073709551615"), "t.json", 3, "from 1 to 7");
  EXPECT_TRACK_ERROR(nurbs("\"degree\": 4"), "t.json", 3,
                     "degree 4 needs at least 5 control points, got 4");
  EXPECT_TRACK_ERROR(
      nurbs("\"knots\": [0, 0, 0, 0, 1, 1, 1]"), "t.json", 3,
      "\"knots\": a degree-3 curve with 4 control points needs 8 knots (n + p + 1), got 7");
  EXPECT_TRACK_ERROR(nurbs("\"knots\": [0, 0, 0,\n 0.5, 0.2, 1, 1, 1]"), "t.json", 4,
                     "knot 5 is smaller than knot 4");
  EXPECT_TRACK_ERROR(nurbs("\"degree\": 1, \"knots\": [0, 0, 0, 1, 1, 1]"), "t.json", 3,
                     "knot 0 appears 3 times", "at most 2 (p + 1)");
  EXPECT_TRACK_ERROR(nurbs("\"degree\": 1, \"knots\": [0, 0, 0.5, 0.5, 1, 1]"), "t.json", 3,
                     "knot 0.5 appears 2 times", "inside the range", "breaks the curve apart");
  EXPECT_TRACK_ERROR(nurbs("\"knots\": [0, 0, 0, 0, 0, 0, 0, 0]"), "t.json", 3, "range",
                     "is empty");
  EXPECT_TRACK_ERROR(nurbs("\"knots\": \"periodic\""), "t.json", 3,
                     "\"knots\": \"periodic\" needs \"closed\": true");
  EXPECT_TRACK_ERROR(nurbs("\"knots\": \"bumpy\""), "t.json", 3, "unknown \"knots\" 'bumpy'",
                     "clamped", "uniform", "periodic");
  EXPECT_TRACK_ERROR(nurbs("\"knots\": 3"), "t.json", 3, "\"knots\" must be an array");
  EXPECT_TRACK_ERROR(nurbs("\"closed\": true, \"knots\": \"clamped\""), "t.json", 3,
                     "a closed NURBS has periodic knots", "the 5 knots around the loop");
  EXPECT_TRACK_ERROR(nurbs("\"closed\": true, \"knots\": [0, 1, 2]"), "t.json", 3,
                     "closed curve with 4 control points needs 5 knots");
  EXPECT_TRACK_ERROR(nurbs("\"closed\": true, \"degree\": 1, \"knots\": [0, 0, 1, 2, 2]"), "t.json",
                     3, "at the seam", "at most 1");
  // Finite knots whose differences overflow (found by the nurbs fuzz target).
  EXPECT_TRACK_ERROR(nurbs("\"degree\": 1, \"knots\": [-1e308, -1e308, 0, 0,\n 1e308, 1e308]"),
                     "t.json", 3, "differ by more than the largest double");
  EXPECT_TRACK_ERROR(nurbs("\"closed\": true, \"knots\": [0, 5e307, 1e308, 1.5e308, 1.7e308]"),
                     "t.json", 3, "the period", "is too large");
  EXPECT_TRACK_ERROR(
      json_of(track_with_curve(
          "{\"basis\": \"nurbs\", \"closed\": true,\n\"points\": [[0,0,0], [1,0,0]]}")),
      "t.json", 3, "a closed NURBS needs at least 3 control points, got 2");
  EXPECT_TRACK_ERROR(nurbs("\"weights\": [1, 1, 0, 1]"), "t.json", 3,
                     "weight 3 must be positive, got 0");
  EXPECT_TRACK_ERROR(nurbs("\"weights\": [1, 1,\n -2, 1]"), "t.json", 4,
                     "weight 3 must be positive, got -2");
  EXPECT_TRACK_ERROR(nurbs("\"weights\": [1, 1]"), "t.json", 3,
                     "\"weights\" has 2 values for 4 points");
  EXPECT_TRACK_ERROR(nurbs("\"tension\": 0.5"), "t.json", 3,
                     "\"tension\" has no meaning for a NURBS");
  // The uniform bases stay cubic, and say where other degrees go.
  EXPECT_TRACK_ERROR(
      json_of(track_with_curve("{\"basis\": \"bspline\", " + four + ",\n\"degree\": 2}")), "t.json",
      3, "\"degree\" must be 3", "\"basis\": \"nurbs\" takes 1 to 7", "got 2");
}

TEST(TrackJsonRead, json_catmull_rom_alpha_is_read_and_checked) {
  const std::string four = "\"points\": [[0,0,0], [1,1,0], [1.1,1,0], [2,0,0]]";
  const vks::Track track = json_of(track_with_curve(
      "{\"basis\": \"catmull-rom\", \"alpha\": 0.5, " + four + "},\n{\"alpha\": 1, " + four + "}"));
  ASSERT_NE(track.curves[0].as<vks::CatmullRomAlpha>(), nullptr);
  ASSERT_NE(track.curves[1].as<vks::CatmullRomAlpha>(), nullptr);
  EXPECT_EQ(track.curves[0].as<vks::CatmullRomAlpha>()->alpha, 0.5);
  // The default basis is Catmull-Rom.
  EXPECT_EQ(track.curves[1].as<vks::CatmullRomAlpha>()->alpha, 1.0);
  const std::vector<vks::Segment> segments = vks::make_catmull_rom(track.curves[0]);
  ASSERT_EQ(segments.size(), 1u);
  EXPECT_EQ(segments[0][0], vks::Vec3(1, 1, 0));
  const auto curve = [&](const std::string& rest) {
    return json_of(track_with_curve("{" + four + ",\n" + rest + "}"));
  };
  EXPECT_TRACK_ERROR(curve("\"alpha\": 1.5"), "t.json", 3,
                     "\"alpha\" must be from 0 (uniform) to 1 (chordal), got 1.5");
  EXPECT_TRACK_ERROR(curve("\"alpha\": -0.5"), "t.json", 3, "got -0.5");
  EXPECT_TRACK_ERROR(curve("\"alpha\": \"half\""), "t.json", 3, "\"alpha\" must be a number");
  EXPECT_TRACK_ERROR(curve("\"basis\": \"bspline\", \"alpha\": 0.5"), "t.json", 3,
                     "\"alpha\" is for catmull-rom curves only");
  EXPECT_TRACK_ERROR(curve("\"basis\": \"nurbs\", \"alpha\": 0.5"), "t.json", 3,
                     "catmull-rom curves only");
  EXPECT_TRACK_ERROR(curve("\"tension\": 0.3, \"alpha\": 0.5"), "t.json", 3, "has no tension",
                     "must be absent or 0.5, got 0.3");
  EXPECT_NO_THROW(curve("\"tension\": 0.3, \"alpha\": 0"));  // alpha 0 is the uniform curve
}

TEST(TrackJsonRead, json_deep_nesting_is_rejected_without_crashing) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_TRACK_ERROR(json_of(deep), "t.json", 1, "expected a JSON object");
  const std::string deep_curve =
      track_with_curve("{\"points\": [[0,0,0]], \"name\": " + deep + "}");
  EXPECT_TRACK_ERROR(json_of(deep_curve), "t.json", 2, "\"name\" must be a string");
}

TEST(TrackJsonRead, json_duplicate_points_warn_including_the_closing_pair) {
  const vks::Track track = json_of(track_with_curve(
      "{\"name\": \"ring\", \"basis\": \"catmull-rom\", \"closed\": true, \"points\": [\n"
      "[0,0,0],\n[1,0,0],\n[1,0,0],\n[1,1,0],\n[0,0,0]]}"));
  ASSERT_EQ(track.warnings.size(), 2u);
  EXPECT_EQ(track.warnings[0].line, 5u);
  EXPECT_EQ(track.warnings[0].message,
            "curve 1 ('ring'): point 3 repeats point 2: zero tangent there");
  EXPECT_EQ(track.warnings[1].line, 7u);
  EXPECT_NE(track.warnings[1].message.find("point 5 repeats point 1 (the curve is closed"),
            std::string::npos);
}

TEST(TrackJsonRead, hermite_duplicate_check_compares_positions_not_tangents) {
  // Position (1,1,1) with tangent (1,1,1) is fine; two equal positions are not.
  const vks::Track track = json_of(track_with_curve(
      "{\"basis\": \"hermite\", \"points\": [[1,1,1], [1,1,1], [2,0,0], [1,0,0], [2,0,0], "
      "[0,1,0]]}"));
  ASSERT_EQ(track.warnings.size(), 1u);
  EXPECT_NE(track.warnings[0].message.find("position 3 (point 5) repeats position 2 (point 3)"),
            std::string::npos);
}
