// The ride's mathematics: arc length and its inverse, the rotation-minimizing frame (double
// reflection and Sloan's method) on every course track and the showcase, and the speed from
// energy conservation.
#include "vkspline/core/ride.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <glm/geometric.hpp>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include "expect_error.hpp"
#include "vkspline/core/error.hpp"
#include "vkspline/core/reference.hpp"
#include "vkspline/core/spline.hpp"
#include "vkspline/core/track.hpp"

namespace fs = std::filesystem;
using vks::ArcLengthTable;
using vks::Frame;
using vks::FrameMethod;
using vks::FrameOptions;
using vks::FrameTable;
using vks::Ride;
using vks::RideOptions;
using vks::Segment;
using vks::SpeedModel;
using vks::Vec3;

namespace {

const fs::path kCourse = VKS_USC_TRACKS;
const fs::path kShowcase = fs::path(VKS_SOURCE_DIR) / "tracks" / "showcase.json";

bool running_in_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && (std::strcmp(ci, "true") == 0 || std::strcmp(ci, "1") == 0);
}

std::vector<Segment> bezier_of(const vks::Spline& spline) {
  std::vector<Segment> out;
  for (std::size_t k = 0; k < spline.segment_count(); ++k) out.push_back(spline.bezier(k));
  return out;
}

// One curve to ride: a name for messages, its Bezier segments and whether it is a loop.
struct RideCase {
  std::string name;
  std::vector<Segment> bezier;
  bool closed = false;
};

// The first curve of a track file with the file's spec (course files: Catmull-Rom, open),
// and, when `also_closed`, the same points as a closed Catmull-Rom loop.
std::vector<RideCase> cases_of(const fs::path& file, bool also_closed) {
  std::vector<RideCase> out;
  const vks::Track track = vks::load_track(file);
  const vks::Curve& curve = track.curves.front();
  const vks::CurveSpec spec = curve.uniform_spec();
  out.push_back({file.filename().string(), bezier_of(vks::make_spline(curve, spec)), spec.closed});
  if (also_closed && !spec.closed) {
    vks::CurveSpec loop = spec;
    loop.closed = true;
    try {
      out.push_back(
          {file.filename().string() + " (closed)", bezier_of(vks::make_spline(curve, loop)), true});
    } catch (const vks::TrackError&) {
      // Too few points for a loop of this basis: nothing to test.
    }
  }
  return out;
}

// Every course track (open as the file says, and closed) and the showcase. Skips (fails
// under CI) when the course folder is absent.
std::vector<RideCase> all_cases() {
  std::vector<RideCase> out = cases_of(kShowcase, false);
  const fs::path splines = kCourse / "splines";
  if (!fs::is_directory(splines)) {
    if (running_in_ci()) ADD_FAILURE() << "CI=true and the course tracks are missing: " << splines;
    return out;
  }
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(splines)) {
    if (entry.path().extension() == ".sp") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& file : files) {
    for (RideCase& c : cases_of(file, true)) out.push_back(std::move(c));
  }
  return out;
}

double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// The frame options the tests use: about 2000 samples whatever the track's scale.
FrameOptions options_for(const ArcLengthTable& path, FrameMethod method) {
  FrameOptions options;
  options.method = method;
  options.spacing = path.length() / 2000.0;
  return options;
}

// Asserts the properties every frame table must have; returns the largest angle between
// consecutive normals.
double check_frames(const RideCase& c, const FrameTable& frames, const char* method,
                    double level_allowance = 0.0) {
  const auto samples = frames.samples();
  const std::size_t n = samples.size() - 1;
  double worst_step = 0.0;
  for (std::size_t i = 0; i <= n; ++i) {
    const Frame& f = samples[i];
    SCOPED_TRACE(c.name + " / " + method + ", sample " + std::to_string(i));
    EXPECT_TRUE(finite(f.position) && finite(f.tangent) && finite(f.normal) && finite(f.binormal));
    EXPECT_NEAR(glm::length(f.tangent), 1.0, 1e-9);
    EXPECT_NEAR(glm::length(f.normal), 1.0, 1e-9);
    EXPECT_NEAR(glm::length(f.binormal), 1.0, 1e-9);
    EXPECT_LT(std::abs(glm::dot(f.tangent, f.normal)), 1e-9);
    EXPECT_LT(std::abs(glm::dot(f.tangent, f.binormal)), 1e-9);
    EXPECT_LT(std::abs(glm::dot(f.normal, f.binormal)), 1e-9);
    if (i == n) break;
    const Frame& g = samples[i + 1];
    // A rotation-minimizing frame turns its normal only as far as the tangent turns (plus the
    // distributed holonomy): a flip (an angle near pi) or a spin cannot hide under this.
    const double step = angle_between(f.normal, g.normal);
    const double turn = angle_between(f.tangent, g.tangent);
    const double twist = std::abs(frames.holonomy()) / static_cast<double>(n) + level_allowance;
    EXPECT_LE(step, 1.01 * turn + twist + 1e-7) << "tangent turn " << turn;
    // Where the curve itself is smooth at this spacing the normal barely moves (a cusp, e.g.
    // where a course track forced closed doubles back, turns the tangent and the frame with it).
    if (turn < 0.1) {
      EXPECT_LT(step, 0.15);
    }
    worst_step = std::max(worst_step, step);
    if (testing::Test::HasFailure()) return worst_step;  // one report per table, not 2000
  }
  return worst_step;
}

}  // namespace

TEST(ArcLength, matches_a_dense_polyline_on_every_track) {
  for (const RideCase& c : all_cases()) {
    SCOPED_TRACE(c.name);
    const ArcLengthTable path(c.bezier);
    double polyline = 0.0;
    constexpr int kPerSegment = 4000;
    for (std::size_t k = 0; k < c.bezier.size(); ++k) {
      Vec3 previous = vks::de_casteljau(c.bezier[k], 0.0).position;
      for (int j = 1; j <= kPerSegment; ++j) {
        const Vec3 p =
            vks::de_casteljau(c.bezier[k], static_cast<double>(j) / kPerSegment).position;
        polyline += glm::length(p - previous);
        previous = p;
      }
    }
    // The polyline is shorter by O(h^2); at 4000 chords a segment that is below 1e-7.
    EXPECT_NEAR(path.length(), polyline, 1e-7 * polyline);
    EXPECT_GE(path.length(), polyline * (1.0 - 1e-12));
  }
}

TEST(ArcLength, of_a_straight_segment_is_its_chord) {
  // Bezier points evenly spaced on a line: |p'| is constant, and the length is the chord.
  const Segment line{Vec3(1, 2, 3), Vec3(2, 3, 5), Vec3(3, 4, 7), Vec3(4, 5, 9)};
  const ArcLengthTable path({line});
  EXPECT_NEAR(path.length(), glm::length(line[3] - line[0]), 1e-13);
  EXPECT_NEAR(path.parameter(0.5 * path.length()), 0.5, 1e-13);
}

TEST(ArcLength, parameter_inverts_arc_length) {
  for (const RideCase& c : all_cases()) {
    SCOPED_TRACE(c.name);
    const ArcLengthTable path(c.bezier);
    const double length = path.length();
    for (int i = 0; i <= 997; ++i) {
      const double s = length * i / 997.0;
      const double t = path.parameter(s);
      ASSERT_TRUE(std::isfinite(t));
      EXPECT_NEAR(path.arc_length(t), s, 1e-10 * length) << "s = " << s;
    }
    for (int i = 0; i <= 499; ++i) {
      const double t = static_cast<double>(c.bezier.size()) * i / 499.0;
      // Where |p'| > 0 the inverse is unique.
      if (glm::length(path.at(t).d1) < 1e-6) continue;
      EXPECT_NEAR(path.parameter(path.arc_length(t)), t, 1e-8) << "t = " << t;
    }
    EXPECT_EQ(path.parameter(0.0), 0.0);
    EXPECT_NEAR(path.parameter(length), static_cast<double>(c.bezier.size()), 1e-12);
  }
}

TEST(HeightRange, is_exact_on_every_track) {
  for (const RideCase& c : all_cases()) {
    SCOPED_TRACE(c.name);
    const vks::HeightRange range = vks::height_range(c.bezier);
    double lo = INFINITY, hi = -INFINITY;
    for (const Segment& b : c.bezier) {
      for (int j = 0; j <= 2000; ++j) {
        const double z = vks::de_casteljau(b, j / 2000.0).position.z;
        lo = std::min(lo, z);
        hi = std::max(hi, z);
      }
    }
    // Sampling can only miss an extremum (by O(h^2)); the exact range must contain it.
    EXPECT_GE(range.max, hi - 1e-12);
    EXPECT_LE(range.min, lo + 1e-12);
    const double scale = std::max(1.0, hi - lo);
    EXPECT_NEAR(range.max, hi, 1e-6 * scale);
    EXPECT_NEAR(range.min, lo, 1e-6 * scale);
  }
}

TEST(Frames, stay_orthonormal_and_continuous_on_every_track_with_both_methods_and_leveling) {
  for (const RideCase& c : all_cases()) {
    const ArcLengthTable path(c.bezier);
    for (int variant = 0; variant < 3; ++variant) {
      const FrameMethod method = variant == 1 ? FrameMethod::Sloan : FrameMethod::DoubleReflection;
      const char* name = variant == 0 ? "double reflection" : variant == 1 ? "sloan" : "leveled";
      FrameOptions options = options_for(path, method);
      // Leveling over a thirtieth of the track: strong enough to act on every track. It may
      // roll a sample by at most its rate times the roll (under pi).
      if (variant == 2) options.level_length = path.length() / 30.0;
      const double allowance =
          variant == 2
              ? std::numbers::pi * (1.0 - std::exp(-options.spacing / options.level_length))
              : 0.0;
      const FrameTable frames(path, c.closed, options);
      check_frames(c, frames, name, allowance);
      // Interpolated frames between the samples are orthonormal too.
      for (int i = 0; i <= 313; ++i) {
        const Frame f = frames.at(path, path.length() * i / 313.0);
        ASSERT_TRUE(finite(f.normal) && finite(f.tangent)) << c.name;
        EXPECT_LT(std::abs(glm::dot(f.tangent, f.normal)), 1e-9) << c.name;
        EXPECT_NEAR(glm::length(f.normal), 1.0, 1e-9) << c.name;
      }
    }
  }
}

TEST(Frames, do_not_flip_or_spin_on_straight_axis_tracks) {
  // The course's xaxis/yaxis/zaxis.sp: Sloan's T0 x V is zero for yaxis with V = y and for
  // zaxis with the default V = z. A straight line's rotation-minimizing frame is constant.
  const fs::path splines = kCourse / "splines";
  if (!fs::is_directory(splines)) {
    if (running_in_ci()) FAIL() << "CI=true and the course tracks are missing: " << splines;
    GTEST_SKIP() << "course tracks not found at " << splines;
  }
  for (const char* file : {"xaxis.sp", "yaxis.sp", "zaxis.sp"}) {
    for (const Vec3& up : {Vec3(0, 0, 1), Vec3(0, 1, 0), Vec3(1, 0, 0)}) {
      for (FrameMethod method : {FrameMethod::DoubleReflection, FrameMethod::Sloan}) {
        const RideCase c = cases_of(splines / file, false).front();
        const ArcLengthTable path(c.bezier);
        FrameOptions options = options_for(path, method);
        options.up = up;
        const FrameTable frames(path, false, options);
        const Vec3 first = frames.samples().front().normal;
        SCOPED_TRACE(std::string(file) + " up (" + std::to_string(up.x) + "," +
                     std::to_string(up.y) + "," + std::to_string(up.z) + ")");
        check_frames(c, frames, method == FrameMethod::Sloan ? "sloan" : "double reflection");
        for (const Frame& f : frames.samples()) {
          ASSERT_LT(angle_between(f.normal, first), 1e-9) << "at s = " << f.s;
        }
        // The normal is perpendicular to the line and, where up allows, leans up.
        const double lean = glm::dot(first, up);
        const double tilt = std::abs(glm::dot(frames.samples().front().tangent, up));
        if (tilt < 0.99) {
          EXPECT_GT(lean, 0.0);
        } else {
          EXPECT_TRUE(frames.used_fallback_up());
        }
      }
    }
  }
}

TEST(Frames, do_not_flip_through_a_vertical_climb_and_over_the_top) {
  // Level, then straight up, then over onto its back (a quarter of a loop, then a half):
  // the normal must follow round without flipping where the tangent passes vertical.
  std::vector<Vec3> points;
  for (int i = -3; i < 0; ++i) points.emplace_back(i, 0.0, 0.0);
  for (int i = 0; i <= 24; ++i) {
    const double a = std::numbers::pi * i / 16.0;  // 0 .. 3/2 pi round a circle of radius 5
    points.emplace_back(5.0 * std::sin(a), 0.0, 5.0 - 5.0 * std::cos(a));
  }
  vks::CurveSpec spec;
  const vks::Spline spline(points, spec);
  const RideCase c{"climb", bezier_of(spline), false};
  const ArcLengthTable path(c.bezier);
  for (FrameMethod method : {FrameMethod::DoubleReflection, FrameMethod::Sloan}) {
    const FrameTable frames(path, false, options_for(path, method));
    check_frames(c, frames, method == FrameMethod::Sloan ? "sloan" : "double reflection");
    // A planar curve's rotation-minimizing normal stays in the plane (y = 0) and points to
    // the centre of the circle: at the top (upside down) it points down.
    for (const Frame& f : frames.samples()) {
      ASSERT_LT(std::abs(f.normal.y), 1e-9) << "s = " << f.s;
      if (f.position.z > 9.9999) {
        EXPECT_LT(f.normal.z, -0.999) << "s = " << f.s;
      }
    }
  }
}

TEST(Frames, close_on_closed_tracks_after_distributing_the_holonomy) {
  bool some_twist = false;
  for (const RideCase& c : all_cases()) {
    if (!c.closed) continue;
    const ArcLengthTable path(c.bezier);
    for (FrameMethod method : {FrameMethod::DoubleReflection, FrameMethod::Sloan}) {
      SCOPED_TRACE(c.name + (method == FrameMethod::Sloan ? " / sloan" : " / double reflection"));
      const FrameTable frames(path, true, options_for(path, method));
      const Frame& first = frames.samples().front();
      const Frame& last = frames.samples().back();
      EXPECT_LT(angle_between(first.tangent, last.tangent), 1e-6);
      EXPECT_LT(angle_between(first.normal, last.normal), 1e-6);
      EXPECT_LT(glm::length(first.position - last.position), 1e-9 * path.length());
      some_twist = some_twist || std::abs(frames.holonomy()) > 1e-3;

      // Without distribution the same frame would jump at the seam by the holonomy.
      FrameOptions raw = options_for(path, method);
      raw.distribute_holonomy = false;
      const FrameTable undistributed(path, true, raw);
      const double jump = angle_between(undistributed.samples().front().normal,
                                        undistributed.samples().back().normal);
      EXPECT_NEAR(jump, std::abs(frames.holonomy()), 1e-9);
    }
  }
  // The showcase's helix and banked turn give it a real holonomy: the test is not vacuous.
  EXPECT_TRUE(some_twist);
}

// The roll of a frame about its tangent, from the level normal (world up made perpendicular
// to the tangent); NaN where the tangent is too steep for a level to exist.
double roll_of(const Frame& f) {
  const Vec3 up(0.0, 0.0, 1.0);
  const Vec3 level = up - glm::dot(up, f.tangent) * f.tangent;
  if (glm::length(level) < 0.3) return NAN;
  const Vec3 l = glm::normalize(level);
  return std::atan2(glm::dot(f.tangent, glm::cross(l, f.normal)), glm::dot(l, f.normal));
}

TEST(Frames, leveling_brings_the_rider_level_after_a_helix_and_keeps_loops_inverted) {
  const RideCase c = cases_of(kShowcase, false).front();
  const ArcLengthTable path(c.bezier);
  FrameOptions options;
  options.spacing = 0.25;
  options.distribute_holonomy = false;
  const FrameTable pure(path, true, options);
  options.distribute_holonomy = true;
  options.level_length = 20.0;
  const FrameTable leveled(path, true, options);
  double pure_worst = 0.0, leveled_worst = 0.0, leveled_top = 0.0;
  for (std::size_t i = 0; i < pure.samples().size(); ++i) {
    const Frame& p = pure.samples()[i];
    const Frame& l = leveled.samples()[i];
    // The brake run and the station, level and straight after the helix (s > 570 m).
    if (p.s > 570.0) {
      pure_worst = std::max(pure_worst, std::abs(roll_of(p)));
      leveled_worst = std::max(leveled_worst, std::abs(roll_of(l)));
    }
    // The loop's top (the highest point between 150 m and 210 m): still upside down.
    if (p.s > 150.0 && p.s < 210.0 && std::abs(l.tangent.z) < 0.2 && l.position.z > 20.0) {
      leveled_top = std::max(leveled_top, std::abs(roll_of(l)));
    }
  }
  // The pure rotation-minimizing frame leaves the rider rolled by tens of degrees there.
  EXPECT_GT(pure_worst, 0.5);
  EXPECT_LT(leveled_worst, 0.02);  // about a degree
  EXPECT_GT(leveled_top, 2.8);     // within 20 degrees of inverted
  // And it still closes.
  EXPECT_LT(angle_between(leveled.samples().front().normal, leveled.samples().back().normal), 1e-6);
}

TEST(Frames, reject_a_bad_spacing) {
  const ArcLengthTable path({Segment{Vec3(0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(3, 0, 0)}});
  FrameOptions options;
  options.spacing = 0.0;
  EXPECT_ERROR(FrameTable(path, false, options), vks::ErrorCode::BadInput);
  options.spacing = NAN;
  EXPECT_ERROR(FrameTable(path, false, options), vks::ErrorCode::BadInput);
}

TEST(Speed, conserves_energy_and_never_drops_below_the_minimum) {
  for (const RideCase& c : all_cases()) {
    SCOPED_TRACE(c.name);
    const ArcLengthTable path(c.bezier);
    RideOptions options;
    options.min_speed = 2.5;
    const Ride ride(path, c.closed, options);
    const double energy =
        0.5 * options.min_speed * options.min_speed + options.gravity * ride.max_height();
    for (int i = 0; i <= 1000; ++i) {
      const double s = path.length() * i / 1000.0;
      const double v = ride.speed_at(s);
      const double h = path.at(path.parameter(s)).position.z;
      ASSERT_TRUE(std::isfinite(v));
      EXPECT_GE(v, options.min_speed * (1.0 - 1e-12));
      // Kinetic plus potential energy per unit mass is the same everywhere.
      EXPECT_NEAR(0.5 * v * v + options.gravity * h, energy, 1e-9 * std::abs(energy) + 1e-12);
    }
  }
}

namespace {
// A straight Bezier segment from a to b at constant speed |b - a| in t.
Segment straight(const Vec3& a, const Vec3& b) {
  return Segment{a, a + (b - a) / 3.0, a + 2.0 * (b - a) / 3.0, b};
}
}  // namespace

TEST(Speed, the_car_takes_the_time_physics_says_for_a_lap) {
  // A closed triangle of straight track: down a ramp from the top A to the bottom B, up a
  // ramp to C at A's height, level back to A. Energy conservation with the minimum speed v0
  // at the top gives constant acceleration g sin(theta) along each ramp, so each ramp takes
  // (v_B - v0) / (g sin(theta)) with v_B = sqrt(v0^2 + 2 g H) (the textbook v^2 = v0^2 + 2 a s),
  // and the level return |CA| / v0: a lap time in closed form, independent of the code.
  const double height = 20.0;
  const Vec3 a(0.0, 0.0, height), b(40.0, 0.0, 0.0), c(0.0, 10.0, height);
  const ArcLengthTable path({straight(a, b), straight(b, c), straight(c, a)});
  const double down = glm::length(b - a), up = glm::length(c - b), back = glm::length(a - c);
  for (SpeedModel model : {SpeedModel::Physics, SpeedModel::Constant}) {
    RideOptions options;
    options.model = model;
    Ride ride(path, true, options);
    double expected = (down + up + back) / options.constant_speed;
    if (model == SpeedModel::Physics) {
      const double g = options.gravity, v0 = options.min_speed;
      const double v_bottom = std::sqrt(v0 * v0 + 2.0 * g * height);
      expected =
          (v_bottom - v0) / (g * height / down) + (v_bottom - v0) / (g * height / up) + back / v0;
    }

    constexpr double kDt = 1.0 / 60.0;
    double time = 0.0;
    double previous_s = 0.0;
    Vec3 previous = path.at(0.0).position;
    while (ride.laps() == 0) {
      const double v = ride.speed();
      ride.advance(kDt);
      time += kDt;
      // The chord of one step is at most the distance the speed allows.
      if (ride.laps() == 0) {
        const Vec3 p = path.at(path.parameter(ride.s())).position;
        EXPECT_LE(glm::length(p - previous), (ride.s() - previous_s) * (1.0 + 1e-9));
        const double v_max = std::max(v, ride.speed());
        EXPECT_LE(ride.s() - previous_s, v_max * kDt * 1.01 + 1e-9);
        previous = p;
        previous_s = ride.s();
      }
      ASSERT_LT(time, 10.0 * expected) << "the car does not get round";
    }
    // The lap ends somewhere inside the last step.
    const char* name = model == SpeedModel::Physics ? "physics" : "constant";
    EXPECT_NEAR(time, expected, kDt) << name;
    std::cout << "[ lap      ] " << name << ": " << time << " s in steps of " << kDt
              << " s, closed form " << expected << " s\n";
  }
}

TEST(Speed, open_tracks_start_over_and_closed_tracks_wrap) {
  const ArcLengthTable path({Segment{Vec3(0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(3, 0, 0)}});
  RideOptions options;
  options.model = SpeedModel::Constant;
  options.constant_speed = 1.0;
  Ride open(path, false, options);
  open.advance(3.5);
  // The car reached the end after 3 s and started over (the overshoot of that one sub-step
  // is dropped): it is about 0.5 into its second run.
  EXPECT_EQ(open.laps(), 1u);
  EXPECT_GT(open.s(), 0.49);
  EXPECT_LE(open.s(), 0.5 + 1e-9);
  Ride loop(path, true, options);
  loop.advance(3.5);
  EXPECT_EQ(loop.laps(), 1u);
  EXPECT_NEAR(loop.s(), 0.5, 1e-9);
  loop.restart();
  EXPECT_EQ(loop.s(), 0.0);
  EXPECT_EQ(loop.laps(), 0u);
}

TEST(Speed, rejects_bad_options) {
  const ArcLengthTable path({Segment{Vec3(0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(3, 0, 0)}});
  RideOptions options;
  options.gravity = 0.0;
  EXPECT_ERROR(Ride(path, false, options), vks::ErrorCode::BadInput);
  options = {};
  options.min_speed = -1.0;
  EXPECT_ERROR(Ride(path, false, options), vks::ErrorCode::BadInput);
  options = {};
  options.model = SpeedModel::Constant;
  options.constant_speed = 0.0;
  EXPECT_ERROR(Ride(path, false, options), vks::ErrorCode::BadInput);
}
