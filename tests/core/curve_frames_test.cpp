// Frames along pieces (core/curve_frames.hpp) against closed forms: a helix (curvature
// r / (r^2 + c^2), torsion c / (r^2 + c^2), and its rotation-minimizing frame turning against
// the Frenet frame at minus the torsion's rate), a NURBS circle (curvature 1 / r, torsion 0,
// RMF = Frenet up to a constant rotation), a straight line (curvature 0: the Frenet fallback);
// and the RMF against the ride's own double reflection (ride.hpp FrameTable) on a closed track.
#include "vkspline/core/curve_frames.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <glm/geometric.hpp>
#include <iostream>
#include <numbers>
#include <vector>

#include "expect_error.hpp"
#include "nurbs_circle.hpp"
#include "vkspline/core/error.hpp"
#include "vkspline/core/ride.hpp"
#include "vkspline/core/spline.hpp"
#include "vkspline/core/track.hpp"

namespace {

using vks::BezierPiece;
using vks::CurveFrameMethod;
using vks::CurveFrameOptions;
using vks::CurveFrames;
using vks::FrameParameter;
using vks::Vec3;
using vks::Vec4;

constexpr double kPi = std::numbers::pi;

double signed_angle(const Vec3& a, const Vec3& b, const Vec3& axis) {
  return std::atan2(glm::dot(axis, glm::cross(a, b)), glm::dot(a, b));
}

// The helix (r cos t, r sin t, c t), t in [0, turns 2 pi], as cubic Hermite pieces (the exact
// position and derivative at each knot), `per_turn` pieces a turn.
struct Helix {
  double r = 2.0;
  double c = 0.5;
  double turns = 2.0;
  Vec3 at(double t) const { return {r * std::cos(t), r * std::sin(t), c * t}; }
  Vec3 d1(double t) const { return {-r * std::sin(t), r * std::cos(t), c}; }
  double speed() const { return std::sqrt(r * r + c * c); }
  double curvature() const { return r / (r * r + c * c); }
  double torsion() const { return c / (r * r + c * c); }
  std::vector<BezierPiece> pieces(int per_turn) const {
    const int n = static_cast<int>(turns * per_turn);
    const double h = turns * 2.0 * kPi / n;
    std::vector<BezierPiece> out;
    for (int k = 0; k < n; ++k) {
      const double t0 = k * h, t1 = (k + 1) * h;
      const Vec3 p0 = at(t0), p3 = at(t1);
      const Vec3 p1 = p0 + (h / 3.0) * d1(t0), p2 = p3 - (h / 3.0) * d1(t1);
      out.push_back({t0, t1, {Vec4(p0, 1.0), Vec4(p1, 1.0), Vec4(p2, 1.0), Vec4(p3, 1.0)}});
    }
    return out;
  }
};

// m samples a piece (u = j / m) and the last point; s is the helix's exact arc length at the
// piece's parameter (the pieces interpolate it at the knots).
std::vector<FrameParameter> samples_of(const std::vector<BezierPiece>& pieces, int m,
                                       double speed) {
  std::vector<FrameParameter> out;
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    for (int j = 0; j < m; ++j) {
      const double u = static_cast<double>(j) / m;
      const double t = pieces[k].t0 + u * (pieces[k].t1 - pieces[k].t0);
      out.push_back({static_cast<std::uint32_t>(k), u, speed * t});
    }
  }
  out.push_back({static_cast<std::uint32_t>(pieces.size() - 1), 1.0, speed * pieces.back().t1});
  return out;
}

// Worst errors of the frames of one helix approximation against the closed forms.
struct HelixErrors {
  double curvature = 0.0;  // relative
  double torsion = 0.0;    // relative
  double twist = 0.0;      // radians: (RMF angle to Frenet) - (start angle - tau s)
};

HelixErrors helix_errors(const Helix& helix, int per_turn) {
  const auto pieces = helix.pieces(per_turn);
  const auto samples = samples_of(pieces, 8, helix.speed());
  const double length = samples.back().s;
  CurveFrameOptions rmf;
  CurveFrameOptions frenet;
  frenet.method = CurveFrameMethod::Frenet;
  const CurveFrames a = vks::curve_frames(pieces, false, samples, length, rmf);
  const CurveFrames b = vks::curve_frames(pieces, false, samples, length, frenet);
  HelixErrors e;
  const double start = signed_angle(b.samples[0].normal, a.samples[0].normal, a.samples[0].tangent);
  double previous = start;
  double unwrapped = start;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const vks::FrameSample& f = a.samples[i];
    EXPECT_TRUE(b.samples[i].frenet) << i;
    e.curvature = std::max(e.curvature, std::abs(f.curvature / helix.curvature() - 1.0));
    e.torsion = std::max(e.torsion, std::abs(f.torsion / helix.torsion() - 1.0));
    const double angle = signed_angle(b.samples[i].normal, f.normal, f.tangent);
    unwrapped += std::remainder(angle - previous, 2.0 * kPi);
    previous = angle;
    e.twist = std::max(e.twist, std::abs(unwrapped - (start - helix.torsion() * f.s)));
  }
  return e;
}

TEST(CurveFrames, helix_rmf_turns_against_frenet_at_minus_the_torsion) {
  const Helix helix;
  // Cubic Hermite pieces approximate the helix to O(h^4) in position, so curvature, torsion
  // (C''' is constant a piece: first order) and the twist converge to the closed forms as the
  // pieces shrink; the test asks for that convergence and for small errors at 64 a turn.
  const HelixErrors coarse = helix_errors(helix, 16);
  const HelixErrors fine = helix_errors(helix, 32);
  const HelixErrors finest = helix_errors(helix, 64);
  std::cout << "helix errors at 16/32/64 pieces a turn: curvature " << coarse.curvature << " "
            << fine.curvature << " " << finest.curvature << ", torsion " << coarse.torsion << " "
            << fine.torsion << " " << finest.torsion << ", twist (rad) " << coarse.twist << " "
            << fine.twist << " " << finest.twist << "\n";
  EXPECT_LT(fine.curvature, 0.6 * coarse.curvature);
  EXPECT_LT(finest.curvature, 0.6 * fine.curvature);
  EXPECT_LT(finest.curvature, 1e-3);
  EXPECT_LT(fine.torsion, 0.6 * coarse.torsion);
  EXPECT_LT(finest.torsion, 0.6 * fine.torsion);
  EXPECT_LT(finest.torsion, 2e-2);
  EXPECT_LT(fine.twist, 0.6 * coarse.twist);
  EXPECT_LT(finest.twist, 0.6 * fine.twist);
  // Two turns of torsion 0.1176 over 26 m of arc: 3.08 rad of twist; the error is a small part.
  EXPECT_LT(finest.twist, 1e-2);
}

TEST(CurveFrames, frames_are_orthonormal_and_right_handed) {
  const Helix helix;
  const auto pieces = helix.pieces(16);
  const auto samples = samples_of(pieces, 5, helix.speed());
  for (const auto method : {CurveFrameMethod::RotationMinimizing, CurveFrameMethod::Frenet}) {
    CurveFrameOptions options;
    options.method = method;
    const CurveFrames f = vks::curve_frames(pieces, false, samples, samples.back().s, options);
    for (const vks::FrameSample& x : f.samples) {
      EXPECT_NEAR(glm::length(x.tangent), 1.0, 1e-12);
      EXPECT_NEAR(glm::length(x.normal), 1.0, 1e-12);
      EXPECT_NEAR(glm::dot(x.tangent, x.normal), 0.0, 1e-12);
      EXPECT_NEAR(glm::length(x.binormal - glm::cross(x.tangent, x.normal)), 0.0, 1e-12);
    }
  }
}

// The standard 9-point NURBS circle (degree 2, weights sqrt(1/2)) of radius r at height z.
vks::NurbsCurve circle(double r, double z) {
  return vks::test::nurbs_circle(Vec3(0, 0, z), r);
}

TEST(CurveFrames, circle_curvature_is_one_over_r_and_rmf_is_frenet_turned) {
  const double r = 3.0;
  const auto pieces = vks::bezier_pieces(circle(r, 1.5));
  std::vector<FrameParameter> samples;
  for (std::uint32_t k = 0; k < pieces.size(); ++k) {
    for (int j = 0; j < 50; ++j) {
      // The s here are not the true arc length (the rational parameter is not), but the
      // holonomy of a plane curve is 0, so they do not matter beyond being increasing.
      samples.push_back({k, j / 50.0, (k + j / 50.0) * 0.5 * kPi * r});
    }
  }
  const double length = 2.0 * kPi * r;
  CurveFrameOptions options;
  options.up = Vec3(1.0, 0.3, 1.0);  // not the circle's axis: a generic first normal
  const CurveFrames rmf = vks::curve_frames(pieces, true, samples, length, options);
  options.method = CurveFrameMethod::Frenet;
  const CurveFrames frenet = vks::curve_frames(pieces, true, samples, length, options);
  EXPECT_NEAR(rmf.holonomy, 0.0, 1e-12);
  const double angle0 =
      signed_angle(frenet.samples[0].normal, rmf.samples[0].normal, rmf.samples[0].tangent);
  EXPECT_GT(std::abs(angle0), 0.1);  // a real rotation, not the identity
  double worst = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const vks::FrameSample& f = rmf.samples[i];
    EXPECT_NEAR(f.curvature, 1.0 / r, 1e-13) << i;
    EXPECT_NEAR(f.torsion, 0.0, 1e-13) << i;
    EXPECT_TRUE(frenet.samples[i].frenet);
    // The Frenet normal points to the centre.
    EXPECT_NEAR(glm::dot(frenet.samples[i].normal, -Vec3(f.position.x, f.position.y, 0.0) / r), 1.0,
                1e-12);
    const double angle = signed_angle(frenet.samples[i].normal, f.normal, f.tangent);
    worst = std::max(worst, std::abs(std::remainder(angle - angle0, 2.0 * kPi)));
  }
  std::cout << "circle: RMF - Frenet angle varies by at most " << worst << " rad\n";
  EXPECT_LT(worst, 1e-12);
}

TEST(CurveFrames, straight_line_has_zero_curvature_and_frenet_falls_back) {
  // A line with an uneven parameter: C'' is parallel to C' but not zero.
  const Vec3 d = glm::normalize(Vec3(1.0, 2.0, 0.5));
  const Vec3 o(10.0, -3.0, 2.0);
  std::vector<BezierPiece> pieces;
  pieces.push_back(
      {0.0, 1.0, {Vec4(o, 1), Vec4(o + 0.1 * d, 1), Vec4(o + 0.7 * d, 1), Vec4(o + 1.0 * d, 1)}});
  pieces.push_back(
      {1.0,
       2.0,
       {Vec4(o + d, 1), Vec4(o + 1.3 * d, 1), Vec4(o + 1.4 * d, 1), Vec4(o + 2.0 * d, 1)}});
  std::vector<FrameParameter> samples;
  for (std::uint32_t k = 0; k < 2; ++k) {
    for (int j = 0; j <= 10; ++j) samples.push_back({k, j / 10.0, 0.0});
  }
  CurveFrameOptions options;
  options.method = CurveFrameMethod::Frenet;
  const CurveFrames f = vks::curve_frames(pieces, false, samples, 2.0, options);
  const Vec3 up = glm::normalize(options.up - glm::dot(options.up, d) * d);
  for (const vks::FrameSample& x : f.samples) {
    EXPECT_FALSE(x.frenet);
    // Only rounding: de Casteljau on points of size <= 12 leaves |dC'|, |dC''| of a few
    // 1e-15 * 12 p^2, and C' x C'' of parallel vectors their product's size over |C'|^3
    // (|C'| >= 0.3 here): below 1e-11.
    EXPECT_LT(x.curvature, 1e-11);
    EXPECT_EQ(x.torsion, 0.0);
    EXPECT_NEAR(glm::length(x.normal - up), 0.0, 1e-12);  // the RMF's first frame, carried
  }
}

TEST(CurveFrames, frenet_before_its_first_defined_sample_is_the_rmf_then_frenet) {
  // A straight piece, then a helix: before the bend the Frenet frame is undefined.
  const Helix helix;
  std::vector<BezierPiece> pieces = helix.pieces(16);
  const Vec3 p0 = helix.at(0.0), t = helix.d1(0.0);
  const Vec3 a = p0 - 3.0 * t;
  pieces.insert(
      pieces.begin(),
      BezierPiece{-3.0, 0.0, {Vec4(a, 1), Vec4(a + t, 1), Vec4(a + 2.0 * t, 1), Vec4(p0, 1)}});
  std::vector<FrameParameter> samples;
  for (std::uint32_t k = 0; k < pieces.size(); ++k) {
    for (int j = 0; j < 4; ++j) samples.push_back({k, j / 4.0, 0.0});
  }
  CurveFrameOptions options;
  options.method = CurveFrameMethod::Frenet;
  const CurveFrames f = vks::curve_frames(pieces, false, samples, 30.0, options);
  const Vec3 t0 = glm::normalize(t);
  const Vec3 up = glm::normalize(options.up - glm::dot(options.up, t0) * t0);
  for (int j = 0; j < 4; ++j) {
    EXPECT_FALSE(f.samples[j].frenet);
    EXPECT_NEAR(glm::length(f.samples[j].normal - up), 0.0, 1e-12);
  }
  for (std::size_t i = 4; i < samples.size(); ++i) {
    EXPECT_TRUE(f.samples[i].frenet);
    // The helix's Frenet normal points to its axis.
    const Vec3 p = f.samples[i].position;
    EXPECT_GT(glm::dot(f.samples[i].normal, -glm::normalize(Vec3(p.x, p.y, 0.0))), 0.99);
  }
}

TEST(CurveFrames, closed_rmf_matches_the_ride_and_meets_itself_at_the_seam) {
  // A closed, non-planar Catmull-Rom loop: its RMF has holonomy.
  std::vector<Vec3> points;
  for (int i = 0; i < 8; ++i) {
    const double a = 2.0 * kPi * i / 8;
    points.emplace_back(10.0 * std::cos(a), 6.0 * std::sin(a), 3.0 * std::sin(2.0 * a));
  }
  vks::CurveSpec spec;
  spec.closed = true;
  const vks::Spline spline(points, spec);
  std::vector<vks::Segment> bezier;
  for (std::size_t k = 0; k < spline.segment_count(); ++k) bezier.push_back(spline.bezier(k));
  const vks::ArcLengthTable path(bezier);
  vks::FrameOptions ride;
  ride.spacing = path.length() / 400.0;
  const vks::FrameTable table(path, true, ride);
  EXPECT_GT(std::abs(table.holonomy()), 0.05);

  std::vector<FrameParameter> samples;
  for (const vks::Frame& f : table.samples()) {
    const auto k = static_cast<std::uint32_t>(
        std::min(std::floor(f.t), static_cast<double>(bezier.size()) - 1.0));
    samples.push_back({k, f.t - k, f.s});
  }
  const auto pieces = vks::polynomial_pieces(bezier);
  const CurveFrames frames = vks::curve_frames(pieces, true, samples, path.length());
  EXPECT_NEAR(frames.holonomy, table.holonomy(), 1e-9);
  double worst = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    worst = std::max(worst, glm::length(frames.samples[i].normal - table.samples()[i].normal));
  }
  std::cout << "closed loop: holonomy " << frames.holonomy << " rad, |N - N_ride| <= " << worst
            << "\n";
  EXPECT_LT(worst, 1e-9);
  // The last sample is the start point again: the distributed frame meets the first.
  EXPECT_LT(glm::length(frames.samples.back().normal - frames.samples.front().normal), 1e-9);

  // Without distribution the seam shows the holonomy.
  CurveFrameOptions raw;
  raw.distribute_holonomy = false;
  const CurveFrames undistributed = vks::curve_frames(pieces, true, samples, path.length(), raw);
  EXPECT_EQ(undistributed.holonomy, 0.0);
  const double seam =
      signed_angle(undistributed.samples.front().normal, undistributed.samples.back().normal,
                   undistributed.samples.front().tangent);
  EXPECT_NEAR(seam, table.holonomy(), 1e-6);
}

TEST(CurveFrames, vertical_start_falls_back_to_a_world_axis) {
  std::vector<BezierPiece> pieces;
  pieces.push_back(
      {0.0, 1.0, {Vec4(0, 0, 0, 1), Vec4(0, 0, 1, 1), Vec4(0, 0, 2, 1), Vec4(0, 0, 3, 1)}});
  const std::vector<FrameParameter> samples{{0, 0.0, 0.0}, {0, 1.0, 3.0}};
  const CurveFrames f = vks::curve_frames(pieces, false, samples, 3.0);
  EXPECT_TRUE(f.used_fallback_up);
  EXPECT_NEAR(glm::length(f.samples[0].normal - Vec3(1, 0, 0)), 0.0, 1e-15);
}

TEST(CurveFrames, refuses_bad_input) {
  const Helix helix;
  const auto pieces = helix.pieces(4);
  const std::vector<FrameParameter> good{{0, 0.0, 0.0}, {1, 0.5, 1.0}};
  using vks::ErrorCode;
  EXPECT_ERROR(vks::curve_frames({}, false, good, 1.0), ErrorCode::BadInput);
  EXPECT_ERROR(vks::curve_frames(pieces, false, {}, 1.0), ErrorCode::BadInput);
  EXPECT_ERROR(vks::curve_frames(pieces, false, good, 0.0), ErrorCode::BadInput);
  const std::vector<FrameParameter> far{{99, 0.0, 0.0}};
  EXPECT_ERROR(vks::curve_frames(pieces, false, far, 1.0), ErrorCode::BadInput);
  const std::vector<FrameParameter> bad_u{{0, 1.5, 0.0}};
  EXPECT_ERROR(vks::curve_frames(pieces, false, bad_u, 1.0), ErrorCode::BadInput);
  CurveFrameOptions zero_up;
  zero_up.up = Vec3(0.0);
  EXPECT_ERROR(vks::curve_frames(pieces, false, good, 1.0, zero_up), ErrorCode::BadInput);
}

}  // namespace
