// Writing the native JSON format (to_json): loading what it writes gives back every kind, key
// and double bit for bit, it refuses what loading would refuse, and the bundled tracks are in
// its form.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "track_test_support.hpp"
#include "vkspline/core/track.hpp"

namespace fs = std::filesystem;
using namespace vks::track_test;

namespace {

// Where each kind keeps its knots, weights and alpha.
std::vector<double> knots_of(const vks::Curve& curve) {
  if (const vks::NurbsParams* nurbs = curve.as<vks::NurbsParams>()) return nurbs->knots;
  return curve.file_keys()->knots;
}
std::vector<double> weights_of(const vks::Curve& curve) {
  if (const vks::NurbsParams* nurbs = curve.as<vks::NurbsParams>()) return nurbs->weights;
  return curve.file_keys()->weights;
}
double alpha_of(const vks::Curve& curve) {
  const vks::CatmullRomAlpha* parameterized = curve.as<vks::CatmullRomAlpha>();
  return parameterized != nullptr ? parameterized->alpha : 0.0;
}

}  // namespace

TEST(TrackJsonWrite, json_round_trip_gives_identical_doubles) {
  std::mt19937_64 random(12345);
  vks::Track track;
  track.name = "round \"trip\" \xC3\xA9";
  vks::Curve curve;
  curve.name = "bits";
  curve.kind = vks::UniformCubic{.spec = {vks::BasisType::Natural, 0.3, true},
                                 .file_keys = {.spec_from_file = true}};
  const double specials[] = {0.1,
                             -0.0,
                             1.0 / 3.0,
                             5e-324,
                             2.2250738585072014e-308,
                             std::numeric_limits<double>::max(),
                             -std::numeric_limits<double>::max(),
                             123456789.123456789,
                             1e16,
                             0.404};
  for (std::size_t i = 0; i + 2 < std::size(specials); ++i) {
    curve.points.emplace_back(specials[i], specials[i + 1], specials[i + 2]);
  }
  while (curve.points.size() < 2000) {
    vks::Vec3 p;
    for (int axis = 0; axis < 3; ++axis) {
      double value;
      do {
        value = std::bit_cast<double>(random());
      } while (!std::isfinite(value));
      p[axis] = value;
    }
    curve.points.push_back(p);
  }
  curve.file_keys()->knots = {0.0, 0.1, 0.1, 0.7};
  curve.file_keys()->weights.assign(curve.points.size(), 0.3);
  track.curves.push_back(curve);
  vks::Curve plain;  // a .sp-like curve: no spec in the file
  plain.name = "plain";
  plain.points = {{1, 2, 3}, {4, 5, 6}};
  track.curves.push_back(plain);

  TempDir dir;
  const fs::path path = dir.write("round.json", vks::to_json(track));
  const vks::Track back = vks::load_track(path);
  EXPECT_EQ(back.name, track.name);
  ASSERT_EQ(back.curves.size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    const vks::Curve& a = track.curves[c];
    const vks::Curve& b = back.curves[c];
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(b.uniform_spec().basis, a.uniform_spec().basis);
    EXPECT_TRUE(same_bits(b.uniform_spec().tension, a.uniform_spec().tension));
    EXPECT_EQ(b.uniform_spec().closed, a.uniform_spec().closed);
    EXPECT_EQ(b.spec_from_file(), a.spec_from_file());
    ASSERT_EQ(b.points.size(), a.points.size());
    for (std::size_t k = 0; k < a.points.size(); ++k) {
      ASSERT_TRUE(same_bits(b.points[k], a.points[k])) << "point " << k;
    }
    ASSERT_NE(a.file_keys(), nullptr);
    ASSERT_NE(b.file_keys(), nullptr);
    const std::vector<double>& a_knots = a.file_keys()->knots;
    const std::vector<double>& b_knots = b.file_keys()->knots;
    ASSERT_EQ(b_knots.size(), a_knots.size());
    for (std::size_t k = 0; k < a_knots.size(); ++k) EXPECT_TRUE(same_bits(b_knots[k], a_knots[k]));
    EXPECT_EQ(b.file_keys()->weights, a.file_keys()->weights);
  }
  // Writing again gives the same text: the format is a fixed point.
  EXPECT_EQ(vks::to_json(back), vks::to_json(track));
}

TEST(TrackJsonWrite, to_json_refuses_what_load_track_would_refuse) {
  vks::Track track;
  vks::Curve curve;
  curve.name = "bad";
  curve.file = "src.sp";
  curve.line = 1;
  curve.points = {{0, 0, 0}, {0, std::nan(""), 0}};
  track.curves.push_back(curve);
  EXPECT_TRACK_ERROR(vks::to_json(track), "src.sp", 1, "point 2", "non-finite");
  track.curves[0].points.clear();
  EXPECT_TRACK_ERROR(vks::to_json(track), "src.sp", 1, "no points");
  track.curves.clear();
  EXPECT_TRACK_ERROR(vks::to_json(track), "", 0, "without curves");
}

TEST(TrackJsonWrite, json_nurbs_and_alpha_round_trip_through_to_json) {
  vks::Track track;
  track.name = "non-uniform";
  vks::Curve open;
  open.name = "quartic";
  open.kind = vks::NurbsParams{.degree = 4,
                               .knot_form = vks::KnotForm::Explicit,
                               .knots = {0, 0, 0, 0, 0, 0.1, 0.7, 0.7, 0.7, 0.7, 0.7},
                               .weights = {1, 1e-3, 2.5, 1e3, 0.1, 1}};
  open.points = {{0, 0, 0}, {1, 0, 0.1}, {1, 1, 0.2}, {0, 1, 0.3}, {0, 2, 1.0 / 3.0}, {1, 3, 0}};
  track.curves.push_back(open);
  vks::Curve closed;
  closed.name = "loop";
  closed.kind = vks::NurbsParams{.degree = 2, .knot_form = vks::KnotForm::Periodic, .closed = true};
  closed.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  track.curves.push_back(closed);
  vks::Curve uniform = closed;
  uniform.name = "uniform";
  uniform.kind = vks::NurbsParams{.degree = 3, .knot_form = vks::KnotForm::Uniform};
  track.curves.push_back(uniform);
  vks::Curve centripetal;
  centripetal.name = "centripetal";
  centripetal.kind = vks::CatmullRomAlpha{.alpha = 0.5, .file_keys = {.spec_from_file = true}};
  centripetal.points = {{0, 0, 0}, {1, 1, 0}, {1.1, 1, 0}, {2, 0, 0}};
  track.curves.push_back(centripetal);

  const std::string text = vks::to_json(track);
  const vks::Track back = json_of(text);
  EXPECT_TRUE(back.warnings.empty());
  ASSERT_EQ(back.curves.size(), track.curves.size());
  for (std::size_t c = 0; c < track.curves.size(); ++c) {
    const vks::Curve& a = track.curves[c];
    const vks::Curve& b = back.curves[c];
    SCOPED_TRACE(a.name);
    EXPECT_EQ(b.points, a.points);
    EXPECT_EQ(knots_of(b), knots_of(a));
    EXPECT_EQ(weights_of(b), weights_of(a));
    EXPECT_EQ(b.closed(), a.closed());
    EXPECT_EQ(alpha_of(b), alpha_of(a));
    ASSERT_EQ(b.tag(), a.tag());
    if (const vks::NurbsParams* a_nurbs = a.as<vks::NurbsParams>()) {
      EXPECT_EQ(b.as<vks::NurbsParams>()->degree, a_nurbs->degree);
      EXPECT_EQ(b.as<vks::NurbsParams>()->knot_form, a_nurbs->knot_form);
      const vks::NurbsCurve x = vks::make_nurbs(a);
      const vks::NurbsCurve y = vks::make_nurbs(b);
      for (int i = 0; i <= 20; ++i) {
        const double t = x.t_min() + (x.t_max() - x.t_min()) * i / 20.0;
        EXPECT_EQ(x.position(t), y.position(t));
      }
    }
  }
  EXPECT_NE(text.find("\"knots\": \"periodic\""), std::string::npos);
  EXPECT_NE(text.find("\"alpha\": 0.5"), std::string::npos);
  EXPECT_EQ(vks::to_json(back), text);  // a fixed point
  // to_json refuses a NURBS that load_track would refuse.
  track.curves[0].as<vks::NurbsParams>()->knots.pop_back();
  EXPECT_TRACK_ERROR(vks::to_json(track), "", 0, "cannot write curve 'quartic'", "needs 11 knots");
}

TEST(TrackJsonWrite, bundled_tracks_are_in_the_form_to_json_writes) {
  // tracks/generate.py writes the writer's layout, so regenerating a track with the engine
  // (load, to_json) changes nothing.
  for (const char* name :
       {"showcase.json", "bezier_s.json", "hermite_wave.json", "natural_closed.json",
        "nurbs_circle.json", "nurbs_circle_7.json", "centripetal_zigzag.json"}) {
    SCOPED_TRACE(name);
    std::ifstream in(kBundled / name, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(vks::to_json(vks::load_track(kBundled / name)), text)
        << "rerun python3 tracks/generate.py, or keep its layout in sync with to_json";
  }
}
