// Properties of the parameterized Catmull-Rom curves (core/catmull_rom_param.hpp):
//  - every segment runs exactly from p_k+1 to p_k+2 (the curve interpolates its points);
//  - the Bezier form equals the Barry-Goldman pyramid written out here, for any alpha;
//  - alpha 0 is the uniform Catmull-Rom basis with tension 0.5 (Spline::bezier);
//  - in the knot parameter t the curve is C1 across segments;
//  - on Yuksel's example the uniform curve loops within a segment and the centripetal one
//    does not;
//  - coincident points give finite control points that approach the fallback continuously;
//  - bad alpha, too few points and non-finite points throw SplineError.
// Tolerances: the Bezier points are a few products of bounded coefficients with point
// differences of magnitude <= 2 M, M the largest coordinate; comparisons allow 64 eps M
// (positions) and the pyramid, itself a chain of 6 affine combinations with coefficients up
// to ~d_max / d_min, 1e-12 relative.
#include "vkspline/core/catmull_rom_param.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <glm/geometric.hpp>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "vkspline/core/error.hpp"
#include "vkspline/core/reference.hpp"
#include "vkspline/core/spline.hpp"

namespace {

using vks::Segment;
using vks::Vec3;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kAlphas[] = {0.0, 0.25, 0.5, 0.75, 1.0};

double max_abs(const Vec3& v) {
  return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
}

std::vector<Vec3> random_points(std::uint32_t seed, std::size_t n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coord(-5.0, 5.0);
  std::vector<Vec3> out(n);
  for (Vec3& p : out) {
    const double x = coord(rng);
    const double y = coord(rng);
    const double z = coord(rng);
    p = Vec3(x, y, z);
  }
  return out;
}

double magnitude(const std::vector<Vec3>& points) {
  double m = 0.0;
  for (const Vec3& p : points) m = std::max(m, max_abs(p));
  return m;
}

// The Barry-Goldman pyramid (Barry & Goldman 1988, as Yuksel et al. 2011 write it) at t in
// [t1, t2]: three linear interpolations, two blends of those, one blend of the two.
Vec3 pyramid(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3, double alpha,
             double u) {
  const double t0 = 0.0;
  const double t1 = t0 + std::pow(glm::distance(p0, p1), alpha);
  const double t2 = t1 + std::pow(glm::distance(p1, p2), alpha);
  const double t3 = t2 + std::pow(glm::distance(p2, p3), alpha);
  const double t = t1 + u * (t2 - t1);
  const auto lerp = [t](const Vec3& a, const Vec3& b, double ta, double tb) {
    return (tb - t) / (tb - ta) * a + (t - ta) / (tb - ta) * b;
  };
  const Vec3 a1 = lerp(p0, p1, t0, t1);
  const Vec3 a2 = lerp(p1, p2, t1, t2);
  const Vec3 a3 = lerp(p2, p3, t2, t3);
  const Vec3 b1 = lerp(a1, a2, t0, t2);
  const Vec3 b2 = lerp(a2, a3, t1, t3);
  return lerp(b1, b2, t1, t2);
}

// Whether the polyline through `points` crosses itself (segments that do not share an end),
// in the xy plane.
bool self_intersects(const std::vector<Vec3>& points) {
  const auto cross = [](const Vec3& o, const Vec3& a, const Vec3& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  };
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    for (std::size_t j = i + 2; j + 1 < points.size(); ++j) {
      const Vec3 &a = points[i], &b = points[i + 1], &c = points[j], &d = points[j + 1];
      const double d1 = cross(c, d, a), d2 = cross(c, d, b);
      const double d3 = cross(a, b, c), d4 = cross(a, b, d);
      if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) &&
          ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) {
        return true;
      }
    }
  }
  return false;
}

std::vector<Vec3> dense(const Segment& segment, int samples) {
  std::vector<Vec3> out;
  for (int i = 0; i <= samples; ++i) {
    out.push_back(vks::de_casteljau(segment, double(i) / samples).position);
  }
  return out;
}

double min_speed(const Segment& segment, int samples) {
  double slowest = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= samples; ++i) {
    slowest = std::min(slowest, glm::length(vks::de_casteljau(segment, double(i) / samples).d1));
  }
  return slowest;
}

bool finite(const Segment& segment) {
  return std::all_of(segment.begin(), segment.end(), [](const Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
  });
}

}  // namespace

TEST(CatmullRomParam, every_segment_interpolates_its_two_middle_points) {
  for (bool closed : {false, true}) {
    const std::vector<Vec3> points = random_points(701, 9);
    for (double alpha : kAlphas) {
      const std::vector<Segment> segments = vks::catmull_rom_segments(points, alpha, closed);
      ASSERT_EQ(segments.size(), closed ? 9u : 6u);
      for (std::size_t k = 0; k < segments.size(); ++k) {
        EXPECT_EQ(segments[k][0], points[(k + 1) % 9]);
        EXPECT_EQ(segments[k][3], points[(k + 2) % 9]);
        EXPECT_EQ(vks::de_casteljau(segments[k], 0.0).position, points[(k + 1) % 9]);
        EXPECT_EQ(vks::de_casteljau(segments[k], 1.0).position, points[(k + 2) % 9]);
      }
    }
  }
}

// GIVEN random points and alphas in [0, 1] THEN de Casteljau on the Bezier points equals the
// Barry-Goldman pyramid at the same t.
TEST(CatmullRomParam, bezier_form_equals_the_barry_goldman_pyramid) {
  double worst = 0.0;
  for (std::uint32_t seed = 0; seed < 200; ++seed) {
    const std::vector<Vec3> p = random_points(7000 + seed, 4);
    for (double alpha : kAlphas) {
      const Segment segment = vks::catmull_rom_segment(p[0], p[1], p[2], p[3], alpha);
      for (int i = 0; i <= 16; ++i) {
        const double u = i / 16.0;
        const Vec3 a = vks::de_casteljau(segment, u).position;
        const Vec3 b = pyramid(p[0], p[1], p[2], p[3], alpha, u);
        const double error = max_abs(a - b) / magnitude(p);
        worst = std::max(worst, error);
        ASSERT_LE(error, 1e-12) << "seed " << seed << " alpha " << alpha << " u " << u;
      }
    }
  }
  std::cout << "[ measured ] Catmull-Rom Bezier vs pyramid: worst " << worst / kEps
            << " eps max|P|\n";
}

TEST(CatmullRomParam, alpha_zero_equals_the_uniform_catmull_rom_with_tension_half) {
  for (bool closed : {false, true}) {
    const std::vector<Vec3> points = random_points(702, 8);
    const vks::Spline spline(points, {vks::BasisType::CatmullRom, 0.5, closed});
    const std::vector<Segment> segments =
        vks::catmull_rom_segments(points, vks::kUniformAlpha, closed);
    ASSERT_EQ(segments.size(), spline.segment_count());
    for (std::size_t k = 0; k < segments.size(); ++k) {
      const Segment expected = spline.bezier(k);
      for (std::size_t j = 0; j < 4; ++j) {
        EXPECT_LE(max_abs(segments[k][j] - expected[j]), 64.0 * kEps * magnitude(points))
            << "segment " << k << " point " << j;
      }
    }
    const std::vector<double> knots = vks::catmull_rom_knots(points, vks::kUniformAlpha, closed);
    for (std::size_t k = 0; k < knots.size(); ++k) EXPECT_EQ(knots[k], static_cast<double>(k));
  }
}

// In the knot parameter t, segment k's velocity is 3 (b1 - b0) / d and 3 (b3 - b2) / d at its
// ends (d = t_k+2 - t_k+1): the next segment starts with the velocity this one ends with.
TEST(CatmullRomParam, curve_is_c1_in_the_knot_parameter) {
  for (bool closed : {false, true}) {
    const std::vector<Vec3> points = random_points(703, 10);
    for (double alpha : kAlphas) {
      const std::vector<Segment> segments = vks::catmull_rom_segments(points, alpha, closed);
      const std::vector<double> knots = vks::catmull_rom_knots(points, alpha, closed);
      ASSERT_EQ(knots.size(), segments.size() + 1);
      for (std::size_t k = 0; k + 1 < segments.size() + (closed ? 1 : 0); ++k) {
        const std::size_t next = (k + 1) % segments.size();
        const double d = knots[k + 1] - knots[k];
        const double e = knots[next + 1] - knots[next];
        const Vec3 out = 3.0 * (segments[k][3] - segments[k][2]) / d;
        const Vec3 in = 3.0 * (segments[next][1] - segments[next][0]) / e;
        EXPECT_LE(max_abs(out - in), 1e-12 * (max_abs(out) + 1.0))
            << "alpha " << alpha << " join " << k;
      }
    }
  }
}

// Yuksel et al.'s kind of example: a short middle chord between two long ones. The uniform curve's
// tangents (|p2 - p0| / 2 ~ 0.74) dwarf the chord (0.1), so its segment loops; the
// centripetal segment neither loops nor stops (Yuksel et al. prove it), nor does the chordal.
TEST(CatmullRomParam, centripetal_has_no_loop_where_uniform_self_intersects) {
  const Vec3 p0(0, 0, 0), p1(1, 1, 0), p2(1.1, 1, 0), p3(2, 0, 0);
  const Segment uniform = vks::catmull_rom_segment(p0, p1, p2, p3, vks::kUniformAlpha);
  const Segment centripetal = vks::catmull_rom_segment(p0, p1, p2, p3, vks::kCentripetalAlpha);
  const Segment chordal = vks::catmull_rom_segment(p0, p1, p2, p3, vks::kChordalAlpha);
  constexpr int kSamples = 2000;
  EXPECT_TRUE(self_intersects(dense(uniform, kSamples)));
  EXPECT_FALSE(self_intersects(dense(centripetal, kSamples)));
  EXPECT_FALSE(self_intersects(dense(chordal, kSamples)));
  // Never stopping: the slowest centripetal speed is a good fraction of the chord (0.1).
  EXPECT_GT(min_speed(centripetal, kSamples), 0.01);
  // The same on a whole open curve with this pinch in the middle.
  const std::vector<Vec3> ride = {Vec3(-1, -1, 0), p0, p1, p2, p3, Vec3(3, -1, 0)};
  bool uniform_loops = false;
  for (const Segment& s : vks::catmull_rom_segments(ride, vks::kUniformAlpha, false)) {
    uniform_loops = uniform_loops || self_intersects(dense(s, kSamples));
  }
  EXPECT_TRUE(uniform_loops);
  for (const Segment& s : vks::catmull_rom_segments(ride, vks::kCentripetalAlpha, false)) {
    EXPECT_FALSE(self_intersects(dense(s, kSamples)));
    EXPECT_GT(min_speed(s, kSamples), 0.0);
  }
}

// Coincident consecutive points: no NaN for any alpha, a repeated middle point gives a segment
// that stays put, and for alpha < 1 moving the points together approaches the same segment.
TEST(CatmullRomParam, coincident_points_give_finite_segments_that_are_the_limit) {
  const Vec3 a(0, 0, 0), b(1, 2, 0), c(3, 1, 1), d(4, 4, 2);
  for (double alpha : kAlphas) {
    SCOPED_TRACE(alpha);
    for (const auto& quad : std::vector<std::array<Vec3, 4>>{
             {b, b, c, d}, {a, b, b, d}, {a, b, c, c}, {b, b, b, b}, {a, a, a, d}, {b, b, c, c}}) {
      const Segment s = vks::catmull_rom_segment(quad[0], quad[1], quad[2], quad[3], alpha);
      EXPECT_TRUE(finite(s));
    }
    const Segment still = vks::catmull_rom_segment(a, b, b, d, alpha);
    if (alpha > 0.0) {
      for (const Vec3& q : still) EXPECT_EQ(q, b);
    }
    if (alpha > 0.0 && alpha < 1.0) {
      // p0 -> p1: the fallback is the limit of the nearby segments.
      const Segment merged = vks::catmull_rom_segment(b, b, c, d, alpha);
      const Segment near = vks::catmull_rom_segment(b + Vec3(1e-30, -1e-30, 1e-30), b, c, d, alpha);
      for (std::size_t j = 0; j < 4; ++j) EXPECT_LE(max_abs(merged[j] - near[j]), 1e-5) << j;
    }
  }
  // Open curves with repeats build without NaN.
  const std::vector<Vec3> repeats = {a, a, b, b, c, d, d};
  for (double alpha : kAlphas) {
    for (const Segment& s : vks::catmull_rom_segments(repeats, alpha, false)) {
      EXPECT_TRUE(finite(s));
    }
  }
  // Tiny and huge distances: no underflow to a zero interval, no overflow.
  const Segment tiny = vks::catmull_rom_segment(Vec3(0), Vec3(1e-200, 0, 0),
                                                Vec3(2e-200, 1e-200, 0), Vec3(3e-200, 0, 0), 0.5);
  EXPECT_TRUE(finite(tiny));
  EXPECT_NE(tiny[1], tiny[0]);
  const Segment huge = vks::catmull_rom_segment(Vec3(0), Vec3(1e200, 0, 0), Vec3(2e200, 1e200, 0),
                                                Vec3(3e200, 0, 0), 1.0);
  EXPECT_TRUE(finite(huge));
}

TEST(CatmullRomParam, bad_input_throws_spline_error_naming_the_problem) {
  const std::vector<Vec3> points = random_points(704, 5);
  const auto message = [&](std::vector<Vec3> p, double alpha, bool closed) {
    try {
      (void)vks::catmull_rom_segments(p, alpha, closed);
    } catch (const vks::SplineError& error) {
      return std::string(error.what());
    }
    return std::string("nothing thrown");
  };
  EXPECT_NE(message(points, -0.1, false).find("alpha must be a number from 0"), std::string::npos);
  EXPECT_NE(message(points, 1.5, false).find("to 1 (chordal)"), std::string::npos);
  EXPECT_NE(message(points, std::nan(""), false).find("alpha"), std::string::npos);
  EXPECT_NE(message({points[0], points[1], points[2]}, 0.5, false)
                .find("at least 4 control points, got 3"),
            std::string::npos);
  EXPECT_NE(message({points[0], points[1]}, 0.5, true).find("at least 3"), std::string::npos);
  std::vector<Vec3> bad = points;
  bad[3].z = std::numeric_limits<double>::infinity();
  EXPECT_NE(message(bad, 0.5, false).find("control point 3 has a non-finite coordinate"),
            std::string::npos);
  EXPECT_THROW((void)vks::catmull_rom_knots(bad, 0.5, false), vks::SplineError);
  const std::vector<Vec3> three = {points[0], points[1], points[2]};
  EXPECT_EQ(vks::catmull_rom_segments(three, 0.5, true).size(), 3u);
}
