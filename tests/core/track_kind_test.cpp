// The kinds of curve (Curve::kind): each carries only its own parameters, the file's keys make
// the kind they name, the accessors read every kind alike, and to_json writes each kind with
// its keys only.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "track_test_support.hpp"
#include "vkspline/core/track.hpp"

using namespace vks::track_test;

namespace {

template <typename Kind>
concept HasTension = requires(Kind kind) {
  kind.tension;
};
template <typename Kind>
concept HasSpec = requires(Kind kind) {
  kind.spec;
};
template <typename Kind>
concept HasAlpha = requires(Kind kind) {
  kind.alpha;
};
template <typename Kind>
concept HasDegree = requires(Kind kind) {
  kind.degree;
};

// A NURBS has no tension and no uniform basis; a CatmullRomAlpha no tension, basis or degree;
// a uniform cubic no alpha or degree: none can be given what it would ignore.
static_assert(!HasTension<vks::NurbsParams> && !HasSpec<vks::NurbsParams> &&
              !HasAlpha<vks::NurbsParams>);
static_assert(!HasTension<vks::CatmullRomAlpha> && !HasSpec<vks::CatmullRomAlpha> &&
              !HasDegree<vks::CatmullRomAlpha>);
static_assert(!HasAlpha<vks::UniformCubic> && !HasDegree<vks::UniformCubic>);

const std::string kFour = "\"points\": [[0,0,0], [1,1,0], [1.1,1,0], [2,0,0]]";

vks::Curve four_point_curve(std::string name, vks::CurveKind kind) {
  vks::Curve curve;
  curve.name = std::move(name);
  curve.points = {{0, 0, 0}, {1, 1, 0}, {1.1, 1, 0}, {2, 0, 0}};
  curve.kind = std::move(kind);
  return curve;
}

// The text to_json writes for the curve named `name` (its object, up to the next one).
std::string object_of(const std::string& text, const std::string& name) {
  const std::size_t start = text.find("\"name\": \"" + name + "\"");
  const std::size_t end = text.find("\"points\"", start);
  return start == std::string::npos ? "" : text.substr(start, end - start);
}

}  // namespace

TEST(TrackKind, each_basis_and_alpha_in_a_file_makes_its_kind) {
  const vks::Track track = json_of(track_with_curve(
      "{\"basis\": \"bspline\", " + kFour + "},\n{\"basis\": \"nurbs\", " + kFour +
      "},\n{\"alpha\": 0.5, " + kFour + "},\n{\"alpha\": 0, " + kFour + "},\n{" + kFour + "}"));
  ASSERT_EQ(track.curves.size(), 5u);
  EXPECT_EQ(track.curves[0].tag(), vks::CurveTag::Uniform);
  EXPECT_EQ(track.curves[1].tag(), vks::CurveTag::Nurbs);
  EXPECT_EQ(track.curves[2].tag(), vks::CurveTag::CatmullRomAlpha);
  // Alpha 0 is the uniform Catmull-Rom curve, and so is a curve that says nothing.
  EXPECT_EQ(track.curves[3].tag(), vks::CurveTag::Uniform);
  EXPECT_EQ(track.curves[4].tag(), vks::CurveTag::Uniform);
  ASSERT_NE(track.curves[2].as<vks::CatmullRomAlpha>(), nullptr);
  EXPECT_EQ(track.curves[2].as<vks::CatmullRomAlpha>()->alpha, 0.5);
  EXPECT_EQ(track.curves[0].as<vks::NurbsParams>(), nullptr);
  // A classic file holds a uniform cubic whose basis the file did not name.
  const vks::Curve sp = vks::parse_sp("4\n0 0 0\n1 0 0\n2 0 0\n3 0 0\n", "a.sp");
  EXPECT_EQ(sp.tag(), vks::CurveTag::Uniform);
  EXPECT_FALSE(sp.spec_from_file());
}

TEST(TrackKind, closed_is_read_and_set_alike_for_every_kind) {
  const vks::Track track =
      json_of(track_with_curve("{\"basis\": \"natural\", \"closed\": true, " + kFour +
                               "},\n{\"basis\": \"nurbs\", \"closed\": true, " + kFour +
                               "},\n{\"alpha\": 1, " + kFour + ", \"closed\": true}"));
  ASSERT_EQ(track.curves.size(), 3u);
  for (vks::Curve curve : track.curves) {
    SCOPED_TRACE(curve.name);
    EXPECT_TRUE(curve.closed());
    curve.set_closed(false);
    EXPECT_FALSE(curve.closed());
    EXPECT_FALSE(curve.uniform_spec().closed);
  }
  EXPECT_TRUE(track.curves[0].as<vks::UniformCubic>()->spec.closed);
  EXPECT_TRUE(track.curves[1].as<vks::NurbsParams>()->closed);
  EXPECT_TRUE(track.curves[2].as<vks::CatmullRomAlpha>()->closed);
  // A closed NURBS defaults to periodic knots.
  EXPECT_EQ(track.curves[1].as<vks::NurbsParams>()->knot_form, vks::KnotForm::Periodic);
}

TEST(TrackKind, the_other_kinds_read_as_a_uniform_cubic_get_the_default_spec) {
  // README.md: without --basis "catmull-rom with tension 1/2"; the closed flag is the curve's.
  const vks::Curve nurbs = four_point_curve("n", vks::NurbsParams{.closed = true});
  const vks::Curve alpha = four_point_curve("a", vks::CatmullRomAlpha{.alpha = 1.0});
  for (const vks::Curve* curve : {&nurbs, &alpha}) {
    const vks::CurveSpec spec = curve->uniform_spec();
    EXPECT_EQ(spec.basis, vks::BasisType::CatmullRom);
    EXPECT_EQ(spec.tension, 0.5);
    EXPECT_EQ(spec.closed, curve->closed());
  }
  EXPECT_TRUE(nurbs.uniform_spec().closed);
  EXPECT_FALSE(alpha.uniform_spec().closed);
  const vks::CurveSpec bspline{vks::BasisType::BSpline, 0.2, true};
  EXPECT_EQ(four_point_curve("u", vks::UniformCubic{.spec = bspline}).uniform_spec().tension, 0.2);
}

TEST(TrackKind, names_are_the_basis_a_file_gives_each_kind) {
  EXPECT_EQ(vks::basis_name(vks::CurveKind(vks::UniformCubic{})), "catmull-rom");
  EXPECT_EQ(vks::basis_name(
                vks::CurveKind(vks::UniformCubic{.spec = {vks::BasisType::Hermite, 0.5, false}})),
            "hermite");
  EXPECT_EQ(vks::basis_name(vks::CurveKind(vks::NurbsParams{})), "nurbs");
  EXPECT_EQ(vks::basis_name(vks::CurveKind(vks::CatmullRomAlpha{})), "catmull-rom");
}

TEST(TrackKind, unused_knots_and_weights_are_kept_by_the_polynomial_kinds_only) {
  const vks::Track track = json_of(
      track_with_curve("{\"alpha\": 0.5, \"knots\": [0, 1], \"weights\": [1, 2, 3, 4], " + kFour +
                       "},\n{\"basis\": \"nurbs\", \"degree\": 1, \"knots\": [0, 0, 1, 2, 3, 3], "
                       "\"weights\": [1, 2, 3, 4], " +
                       kFour + "}"));
  ASSERT_EQ(track.curves.size(), 2u);
  const vks::Curve& alpha = track.curves[0];
  ASSERT_NE(alpha.file_keys(), nullptr);
  EXPECT_EQ(alpha.file_keys()->knots, (std::vector<double>{0, 1}));
  EXPECT_EQ(alpha.file_keys()->weights, (std::vector<double>{1, 2, 3, 4}));
  const vks::Curve& nurbs = track.curves[1];
  EXPECT_EQ(nurbs.file_keys(), nullptr);  // a NURBS uses its knots and weights
  EXPECT_EQ(nurbs.as<vks::NurbsParams>()->knots, (std::vector<double>{0, 0, 1, 2, 3, 3}));
  EXPECT_EQ(nurbs.as<vks::NurbsParams>()->weights, (std::vector<double>{1, 2, 3, 4}));
  ASSERT_EQ(track.warnings.size(), 2u);  // the Catmull-Rom curve's knots and weights
  EXPECT_NE(track.warnings[0].message.find("curve 1: \"knots\" are kept but not used"),
            std::string::npos);
  EXPECT_NE(track.warnings[1].message.find("curve 1: \"weights\" are kept but not used"),
            std::string::npos);
}

TEST(TrackKind, to_json_writes_each_kind_with_its_own_keys) {
  vks::Track track;
  track.name = "kinds";
  track.curves.push_back(four_point_curve(
      "nurbs", vks::NurbsParams{.degree = 2, .knot_form = vks::KnotForm::Uniform}));
  track.curves.push_back(four_point_curve(
      "named", vks::CatmullRomAlpha{.alpha = 0.5, .file_keys = {.spec_from_file = true}}));
  track.curves.push_back(four_point_curve("bare", vks::CatmullRomAlpha{.alpha = 1.0}));
  track.curves.push_back(four_point_curve(
      "uniform", vks::UniformCubic{.spec = {vks::BasisType::BSpline, 0.3, false}}));
  const std::string text = vks::to_json(track);
  const std::string nurbs = object_of(text, "nurbs");
  EXPECT_NE(nurbs.find("\"basis\": \"nurbs\""), std::string::npos) << nurbs;
  EXPECT_NE(nurbs.find("\"degree\": 2"), std::string::npos) << nurbs;
  EXPECT_NE(nurbs.find("\"knots\": \"uniform\""), std::string::npos) << nurbs;
  EXPECT_EQ(nurbs.find("\"tension\""), std::string::npos) << nurbs;
  EXPECT_EQ(nurbs.find("\"alpha\""), std::string::npos) << nurbs;
  // A named Catmull-Rom basis says the default tension; one the file did not name, nothing.
  const std::string named = object_of(text, "named");
  EXPECT_NE(named.find("\"basis\": \"catmull-rom\""), std::string::npos) << named;
  EXPECT_NE(named.find("\"tension\": 0.5"), std::string::npos) << named;
  EXPECT_NE(named.find("\"alpha\": 0.5"), std::string::npos) << named;
  EXPECT_EQ(named.find("\"degree\""), std::string::npos) << named;
  const std::string bare = object_of(text, "bare");
  EXPECT_EQ(bare.find("\"basis\""), std::string::npos) << bare;
  EXPECT_EQ(bare.find("\"tension\""), std::string::npos) << bare;
  EXPECT_NE(bare.find("\"alpha\": 1.0"), std::string::npos) << bare;
  const std::string uniform = object_of(text, "uniform");
  EXPECT_NE(uniform.find("\"tension\": 0.3"), std::string::npos) << uniform;
  EXPECT_EQ(uniform.find("\"alpha\""), std::string::npos) << uniform;
  EXPECT_EQ(uniform.find("\"degree\""), std::string::npos) << uniform;
  // Read back, each curve is of the kind it was.
  const vks::Track back = json_of(text);
  ASSERT_EQ(back.curves.size(), track.curves.size());
  for (std::size_t c = 0; c < track.curves.size(); ++c) {
    EXPECT_EQ(back.curves[c].tag(), track.curves[c].tag()) << track.curves[c].name;
  }
  EXPECT_TRUE(back.curves[1].spec_from_file());
  EXPECT_FALSE(back.curves[2].spec_from_file());
}

TEST(TrackKind, a_catmull_rom_alpha_of_0_is_written_as_the_uniform_curve) {
  vks::Track track;
  track.name = "zero";
  track.curves.push_back(four_point_curve(
      "zero", vks::CatmullRomAlpha{.alpha = 0.0, .file_keys = {.spec_from_file = true}}));
  const vks::Track back = json_of(vks::to_json(track));
  ASSERT_EQ(back.curves.size(), 1u);
  const vks::UniformCubic* uniform = back.curves[0].as<vks::UniformCubic>();
  ASSERT_NE(uniform, nullptr);
  EXPECT_EQ(uniform->spec.basis, vks::BasisType::CatmullRom);
  EXPECT_EQ(uniform->spec.tension, 0.5);
  // The same segments either way: alpha 0 is the uniform curve with tension 1/2.
  const std::vector<vks::Segment> a = vks::make_catmull_rom(track.curves[0]);
  const std::vector<vks::Segment> b = vks::make_catmull_rom(back.curves[0]);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k], b[k]);
}

TEST(TrackKind, to_json_refuses_an_alpha_out_of_range) {
  for (double alpha : {1.5, -0.25, std::nan("")}) {
    SCOPED_TRACE(alpha);
    vks::Track track;
    vks::Curve curve = four_point_curve("wild", vks::CatmullRomAlpha{.alpha = alpha});
    curve.file = "src.json";
    curve.line = 4;
    track.curves.push_back(curve);
    EXPECT_TRACK_ERROR(vks::to_json(track), "src.json", 4, "cannot write curve 'wild'",
                       "alpha is not in [0, 1]");
  }
}
