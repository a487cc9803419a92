// Building a track's curves (make_spline, make_nurbs, make_catmull_rom): point counts that do
// not suit the basis are TrackErrors naming the curve, each kind has its one builder, and the
// bundled tracks build with their own specs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "track_test_support.hpp"
#include "vkspline/core/reference.hpp"
#include "vkspline/core/track.hpp"

namespace fs = std::filesystem;
using namespace vks::track_test;

namespace {

vks::Curve curve_of(std::size_t n) {
  vks::Curve c;
  c.name = "short";
  c.file = "tracks/x.json";
  c.line = 12;
  for (std::size_t i = 0; i < n; ++i) c.points.emplace_back(double(i), double(i * i), 0.0);
  return c;
}

}  // namespace

TEST(TrackBuild, make_spline_reports_the_minimum_for_too_few_points) {
  EXPECT_TRACK_ERROR(vks::make_spline(curve_of(3), {}), "tracks/x.json", 12,
                     "curve 'short': ", "needs at least 4 control points, got 3");
  EXPECT_EQ(vks::make_spline(curve_of(4), {}).segment_count(), 1u);
}

TEST(TrackBuild, make_spline_requires_3m_plus_1_points_for_open_bezier) {
  const vks::CurveSpec open{vks::BasisType::Bezier, vks::kDefaultTension, false};
  EXPECT_TRACK_ERROR(vks::make_spline(curve_of(6), open), "tracks/x.json", 12, "curve 'short'",
                     "3m+1", "got 6");
  EXPECT_EQ(vks::make_spline(curve_of(7), open).segment_count(), 2u);
  const vks::CurveSpec closed{vks::BasisType::Bezier, vks::kDefaultTension, true};
  EXPECT_TRACK_ERROR(vks::make_spline(curve_of(7), closed), "tracks/x.json", 12, "3m control",
                     "got 7");
}

TEST(TrackBuild, make_spline_requires_an_even_count_for_hermite) {
  const vks::CurveSpec hermite{vks::BasisType::Hermite, vks::kDefaultTension, false};
  EXPECT_TRACK_ERROR(vks::make_spline(curve_of(5), hermite), "tracks/x.json", 12, "curve 'short'",
                     "even number", "got 5");
  EXPECT_EQ(vks::make_spline(curve_of(6), hermite).segment_count(), 2u);
}

TEST(TrackBuild, make_spline_rejects_non_finite_tension) {
  const vks::CurveSpec spec{vks::BasisType::CatmullRom, std::nan(""), false};
  EXPECT_TRACK_ERROR(vks::make_spline(curve_of(4), spec), "tracks/x.json", 12, "curve 'short'",
                     "tension");
}

TEST(TrackBuild, make_spline_refuses_nurbs_and_parameterized_catmull_rom) {
  vks::Curve c = curve_of(5);
  c.kind = vks::NurbsParams{.degree = 2, .knot_form = vks::KnotForm::Clamped};
  EXPECT_TRACK_ERROR(vks::make_spline(c, c.uniform_spec()), "tracks/x.json", 12,
                     "curve 'short' is a NURBS of degree 2", "make_nurbs");
  EXPECT_EQ(vks::make_nurbs(c).span_count(), 3u);
  vks::Curve d = curve_of(5);
  d.kind = vks::CatmullRomAlpha{.alpha = 0.5};
  EXPECT_TRACK_ERROR(vks::make_spline(d, d.uniform_spec()), "tracks/x.json", 12, "alpha 0.5",
                     "make_catmull_rom");
  EXPECT_EQ(vks::make_catmull_rom(d).size(), 2u);
  // Read as another basis, the alpha does not matter.
  EXPECT_NO_THROW(vks::make_spline(d, {vks::BasisType::BSpline, 0.5, false}));
  EXPECT_TRACK_ERROR(vks::make_nurbs(d), "tracks/x.json", 12, "is not a NURBS");
  vks::Curve e = curve_of(3);
  EXPECT_TRACK_ERROR(vks::make_catmull_rom(e), "tracks/x.json", 12, "at least 4 control points");
  vks::Curve f = curve_of(3);
  f.kind = vks::NurbsParams{.degree = 3, .knot_form = vks::KnotForm::Clamped};
  EXPECT_TRACK_ERROR(vks::make_nurbs(f), "tracks/x.json", 12,
                     "degree 3 needs at least 4 control points");
}

TEST(TrackBuild, bundled_tracks_load_and_build_with_their_own_spec) {
  std::set<std::string> found;
  for (const auto& entry : fs::directory_iterator(kBundled)) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    found.insert(entry.path().filename().string());
    const vks::Track track = vks::load_track(entry.path());
    EXPECT_TRUE(track.warnings.empty());
    ASSERT_FALSE(track.curves.empty());
    for (const vks::Curve& curve : track.curves) {
      EXPECT_TRUE(curve.spec_from_file());
      if (curve.as<vks::NurbsParams>()) {
        EXPECT_GT(vks::make_nurbs(curve).span_count(), 0u);
      } else if (curve.as<vks::CatmullRomAlpha>()) {
        EXPECT_GT(vks::make_catmull_rom(curve).size(), 0u);
      } else {
        EXPECT_GT(vks::make_spline(curve, curve.uniform_spec()).segment_count(), 0u);
      }
    }
  }
  for (const char* name :
       {"showcase.json", "bezier_s.json", "hermite_wave.json", "natural_closed.json",
        "nurbs_circle.json", "nurbs_circle_7.json", "centripetal_zigzag.json"}) {
    EXPECT_TRUE(found.count(name)) << name;
  }
}

TEST(TrackBuild, showcase_is_a_closed_catmull_rom_circuit_of_coaster_size) {
  const vks::Track track = vks::load_track(kBundled / "showcase.json");
  ASSERT_EQ(track.curves.size(), 1u);
  const vks::Curve& ride = track.curves[0];
  EXPECT_EQ(ride.uniform_spec().basis, vks::BasisType::CatmullRom);
  EXPECT_TRUE(ride.uniform_spec().closed);
  EXPECT_GE(ride.points.size(), 60u);
  EXPECT_LE(ride.points.size(), 150u);
  vks::Vec3 lo(1e300), hi(-1e300);
  for (std::size_t i = 0; i < ride.points.size(); ++i) {
    const vks::Vec3& p = ride.points[i];
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
    // Points a few metres apart: even spacing keeps a uniform Catmull-Rom ride smooth.
    const double gap = glm::distance(p, ride.points[(i + 1) % ride.points.size()]);
    EXPECT_GT(gap, 2.0) << "after point " << i + 1;
    EXPECT_LT(gap, 8.0) << "after point " << i + 1;
  }
  const double extent = std::max(hi.x - lo.x, hi.y - lo.y);
  EXPECT_GE(extent, 100.0);
  EXPECT_LE(extent, 200.0);
  EXPECT_GE(lo.z, 0.0);          // never below the ground
  EXPECT_GE(hi.z - lo.z, 30.0);  // a real lift hill
}

TEST(TrackBuild, showcase_never_comes_within_3m_of_itself_and_goes_vertical_in_its_loop) {
  const vks::Curve ride = vks::load_track(kBundled / "showcase.json").curves.at(0);
  const vks::ReferenceEvaluator ref(vks::make_spline(ride, ride.uniform_spec()));
  constexpr int kPerSegment = 8;
  std::vector<vks::Vec3> samples;
  std::vector<double> along;  // arc length at each sample
  double steepest = 0.0;
  for (std::size_t k = 0; k < ref.segment_count(); ++k) {
    for (int j = 0; j < kPerSegment; ++j) {
      const vks::CurvePoint p = ref.at(k, double(j) / kPerSegment);
      along.push_back(samples.empty() ? 0.0
                                      : along.back() + glm::distance(samples.back(), p.position));
      samples.push_back(p.position);
      steepest = std::max(steepest, std::abs(p.d1.z) / glm::length(p.d1));
    }
  }
  const double length = along.back() + glm::distance(samples.back(), samples.front());
  double closest = 1e300;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    for (std::size_t j = i + 1; j < samples.size(); ++j) {
      const double apart = std::min(along[j] - along[i], length - (along[j] - along[i]));
      if (apart > 15.0) closest = std::min(closest, glm::distance(samples[i], samples[j]));
    }
  }
  EXPECT_GT(closest, 3.0);
  EXPECT_GT(steepest, 0.99);  // only the loop's sides are vertical (the drop is ~63 degrees)
}
