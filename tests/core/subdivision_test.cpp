// Properties of the CPU reference subdivision, checked independently of the method: chord
// lengths and distances are measured on the reference curve, densely sampled.
#include "vkspline/core/subdivision.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <iostream>
#include <limits>
#include <random>

#include "expect_error.hpp"
#include "mode_examples.hpp"
#include "random_points.hpp"
#include "screen_geometry.hpp"
#include "vkspline/core/rational_subdivision.hpp"

namespace {

using vks::BasisType;
using vks::ReferenceEvaluator;
using vks::Spline;
using vks::SubdivisionMode;
using vks::SubdivisionOptions;
using vks::Vec3;
using vks::testing::distance_to_chord;
using vks::testing::perspective_camera;
using vks::testing::random_points;
using vks::testing::to_pixels;

// Arc length of one segment between u0 and u1, by a dense polyline (a lower bound that
// converges quickly for a cubic).
double arc_length(const ReferenceEvaluator& ref, std::size_t k, double u0, double u1, int steps) {
  double length = 0.0;
  Vec3 prev = ref.at(k, u0).position;
  for (int i = 1; i <= steps; ++i) {
    const Vec3 p = ref.at(k, u0 + (u1 - u0) * i / steps).position;
    length += glm::length(p - prev);
    prev = p;
  }
  return length;
}

struct Case {
  BasisType basis;
  bool closed;
  std::size_t n;
};
const Case kCases[] = {{BasisType::CatmullRom, false, 12}, {BasisType::CatmullRom, true, 9},
                       {BasisType::BSpline, false, 10},    {BasisType::Bezier, false, 10},
                       {BasisType::Bezier, true, 9},       {BasisType::Hermite, false, 10},
                       {BasisType::Natural, false, 8},     {BasisType::Natural, true, 8}};

// Visits each emitted line: (segment of its start, u0, u1 on that segment, start, end).
template <typename F>
void for_each_line(const vks::Subdivision& s, const ReferenceEvaluator& ref, bool closed, F f) {
  const auto& v = s.vertices;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const bool last = i + 1 == v.size();
    if (last && !closed) break;
    // The line ends at the next vertex, or at u = 1 of this segment when the next one
    // starts another segment (the same point, by C0 continuity within the curve).
    const bool same_segment = !last && v[i + 1].segment == v[i].segment;
    const double u1 = same_segment ? v[i + 1].u : 1.0;
    f(v[i].segment, v[i].u, u1, v[i].position, ref.at(v[i].segment, u1).position);
  }
}

TEST(Subdivision, max_length_every_chord_at_most_length) {
  for (const Case& c : kCases) {
    for (double extent : {1e-3, 1.0, 1e5}) {
      const Spline spline(random_points(c.n, extent, 7), {c.basis, 0.5, c.closed});
      const ReferenceEvaluator ref(spline);
      for (double fraction : {0.3, 0.05, 0.01}) {
        SubdivisionOptions options;
        options.mode = SubdivisionMode::MaxLength;
        options.length = fraction * extent;
        const auto result = vks::subdivide(ref, c.closed, options);
        double worst = 0.0;
        for_each_line(result, ref, c.closed,
                      [&](auto, double, double, const Vec3& a, const Vec3& b) {
                        worst = std::max(worst, glm::length(b - a) / options.length);
                      });
        // The bound is exact in real arithmetic; rounding of u and p costs ~1e-15 relative.
        EXPECT_LE(worst, 1.0 + 1e-12) << vks::basis_name(c.basis) << " extent " << extent;
      }
    }
  }
}

TEST(Subdivision, max_length_count_within_twice_the_ideal) {
  for (const Case& c : kCases) {
    const Spline spline(random_points(c.n, 10.0, 11), {c.basis, 0.5, c.closed});
    const ReferenceEvaluator ref(spline);
    double arc = 0.0;
    for (std::size_t k = 0; k < ref.segment_count(); ++k) arc += arc_length(ref, k, 0.0, 1.0, 4000);
    SubdivisionOptions options;
    options.mode = SubdivisionMode::MaxLength;
    options.length = arc / 2000.0;  // ideal: 2000 lines, far more than one per segment
    const auto result = vks::subdivide(ref, c.closed, options);
    std::uint64_t lines = 0;
    for (auto n : result.counts) lines += n;
    const double ideal = arc / options.length;
    EXPECT_GE(static_cast<double>(lines), ideal * 0.999) << vks::basis_name(c.basis);
    EXPECT_LE(static_cast<double>(lines), 2.0 * ideal) << vks::basis_name(c.basis);
  }
}

TEST(Subdivision, flatness_curve_within_tolerance_of_every_chord) {
  for (const Case& c : kCases) {
    for (double extent : {1e-3, 1.0, 1e5}) {
      const Spline spline(random_points(c.n, extent, 5), {c.basis, 0.5, c.closed});
      const ReferenceEvaluator ref(spline);
      for (double fraction : {1e-2, 1e-4}) {
        SubdivisionOptions options;
        options.mode = SubdivisionMode::Flatness;
        options.tolerance = fraction * extent;
        const auto result = vks::subdivide(ref, c.closed, options);
        double worst = 0.0;
        for_each_line(result, ref, c.closed,
                      [&](std::uint32_t k, double u0, double u1, const Vec3& a, const Vec3& b) {
                        for (int i = 1; i < 32; ++i) {
                          const Vec3 q = ref.at(k, u0 + (u1 - u0) * i / 32.0).position;
                          worst = std::max(worst, distance_to_chord(q, a, b) / options.tolerance);
                        }
                      });
        EXPECT_LE(worst, 1.0 + 1e-9) << vks::basis_name(c.basis) << " extent " << extent;
        EXPECT_GT(worst, 0.05) << "the bound should not be wildly pessimistic";
      }
    }
  }
}

TEST(Subdivision, flatness_gives_flat_parts_few_lines) {
  // A straight Bezier segment needs one line at any tolerance; a curved one many.
  const Spline line({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {3, 1, 0}, {2, 2, 0}, {3, 3, 0}},
                    {BasisType::Bezier, 0.5, false});
  const ReferenceEvaluator ref(line);
  SubdivisionOptions options;
  options.mode = SubdivisionMode::Flatness;
  options.tolerance = 1e-4;
  const auto result = vks::subdivide(ref, false, options);
  EXPECT_EQ(result.counts[0], 1u);
  EXPECT_GT(result.counts[1], 20u);
}

TEST(Subdivision, recursive_lines_at_most_length_unless_depth_limit) {
  for (const Case& c : kCases) {
    const Spline spline(random_points(c.n, 10.0, 3), {c.basis, 0.5, c.closed});
    const ReferenceEvaluator ref(spline);
    SubdivisionOptions options;
    options.mode = SubdivisionMode::Recursive;
    options.length = 0.5;
    const auto result = vks::subdivide(ref, c.closed, options);
    EXPECT_EQ(result.segments_at_depth_limit, 0u);
    for_each_line(result, ref, c.closed,
                  [&](auto, double u0, double u1, const Vec3& a, const Vec3& b) {
                    EXPECT_LE(glm::length(b - a), options.length);
                    // Break points are dyadic: u1 - u0 is a power of two.
                    const double width = u1 - u0;
                    EXPECT_EQ(width, std::exp2(std::round(std::log2(width))));
                  });
  }
}

TEST(Subdivision, recursive_reports_depth_limit) {
  const Spline spline(random_points(6, 10.0, 3), {BasisType::CatmullRom, 0.5, false});
  const ReferenceEvaluator ref(spline);
  SubdivisionOptions options;
  options.mode = SubdivisionMode::Recursive;
  options.length = 1e-6;
  options.max_depth = 4;
  const auto result = vks::subdivide(ref, false, options);
  EXPECT_EQ(result.segments_at_depth_limit, ref.segment_count());
  for (auto n : result.counts) EXPECT_EQ(n, 16u);
}

TEST(Subdivision, recursive_flaw_draws_a_closed_loop_segment_as_one_line) {
  // A Bezier segment whose end points coincide: a loop of diameter ~2, one line of length 0.
  const Spline loop({{0, 0, 0}, {3, 3, 0}, {-3, 3, 0}, {0, 0, 0}}, {BasisType::Bezier, 0.5, false});
  const ReferenceEvaluator ref(loop);
  SubdivisionOptions options;
  options.mode = SubdivisionMode::Recursive;
  options.length = 0.01;
  const auto recursive = vks::subdivide(ref, false, options);
  EXPECT_EQ(recursive.counts[0], 1u) << "the classic test sees |p(1) - p(0)| = 0 and stops";
  options.mode = SubdivisionMode::MaxLength;
  const auto bounded = vks::subdivide(ref, false, options);
  EXPECT_GT(bounded.counts[0], 200u) << "the guaranteed mode follows the loop";
}

TEST(Subdivision, degenerate_segments_give_minimal_output) {
  const Spline point({{1, 2, 3}, {1, 2, 3}, {1, 2, 3}, {1, 2, 3}}, {BasisType::Bezier, 0.5, false});
  const ReferenceEvaluator ref(point);
  for (auto mode :
       {SubdivisionMode::Recursive, SubdivisionMode::MaxLength, SubdivisionMode::Flatness}) {
    SubdivisionOptions options;
    options.mode = mode;
    const auto result = vks::subdivide(ref, false, options);
    ASSERT_EQ(result.vertices.size(), 2u);
    EXPECT_EQ(result.vertices[0].position, Vec3(1, 2, 3));
    EXPECT_EQ(result.vertices[1].u, 1.0);
  }
}

TEST(Subdivision, rejects_zero_negative_and_nan_lengths) {
  const Spline spline(random_points(5, 1.0, 1), {});
  const ReferenceEvaluator ref(spline);
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity()}) {
    SubdivisionOptions options;
    options.length = bad;
    options.tolerance = bad;
    for (auto mode :
         {SubdivisionMode::Recursive, SubdivisionMode::MaxLength, SubdivisionMode::Flatness}) {
      options.mode = mode;
      EXPECT_ERROR(vks::subdivide(ref, false, options), vks::ErrorCode::BadInput);
    }
  }
}

// A SubdivisionMode value outside the enum (a cast, a corrupt file) fails loudly, never
// falls through to one of the modes: the check the GPU passes share (vks::validate) and both
// CPU references.
TEST(Subdivision, a_mode_outside_the_enum_is_refused_as_bad_input) {
  const Spline spline(random_points(5, 1.0, 1), {});
  const ReferenceEvaluator ref(spline);
  const std::vector<vks::BezierPiece> pieces = {
      {.t0 = 0.0, .t1 = 1.0, .points = {{0, 0, 0, 1}, {1, 1, 0, 1}, {2, 0, 0, 1}, {3, 1, 0, 1}}}};
  SubdivisionOptions options;  // valid lengths and tolerances: only the mode is wrong
  for (SubdivisionMode known : vks::kAllSubdivisionModes) {
    options.mode = known;
    EXPECT_NO_THROW(vks::validate(options)) << "mode " << static_cast<int>(known);
  }
  for (int unknown : {static_cast<int>(vks::kAllSubdivisionModes.size()), 9, 255, -1}) {
    options.mode = static_cast<SubdivisionMode>(unknown);
    EXPECT_ERROR(vks::validate(options), vks::ErrorCode::BadInput) << "mode " << unknown;
    EXPECT_ERROR(vks::subdivide(ref, false, options), vks::ErrorCode::BadInput) << unknown;
    EXPECT_ERROR(vks::subdivide_pieces(pieces, false, options), vks::ErrorCode::BadInput)
        << unknown;
  }
}

TEST(Subdivision, refuses_outputs_above_the_vertex_limit_before_allocating) {
  const Spline spline(random_points(5, 1e6, 1), {});
  const ReferenceEvaluator ref(spline);
  SubdivisionOptions options;
  options.length = 1e-9;  // ~1e15 vertices
  options.mode = SubdivisionMode::MaxLength;
  EXPECT_ERROR(vks::subdivide(ref, false, options), vks::ErrorCode::LimitExceeded);
  options.mode = SubdivisionMode::Recursive;
  options.max_depth = 40;
  options.max_vertices = 100000;
  EXPECT_ERROR(vks::subdivide(ref, false, options), vks::ErrorCode::LimitExceeded);
}

TEST(Subdivision, vertices_are_ordered_and_open_curves_end_at_u_one) {
  const Spline spline(random_points(8, 1.0, 2), {});
  const ReferenceEvaluator ref(spline);
  SubdivisionOptions options;
  options.length = 0.05;
  const auto result = vks::subdivide(ref, false, options);
  for (std::size_t i = 1; i < result.vertices.size(); ++i) {
    const auto& a = result.vertices[i - 1];
    const auto& b = result.vertices[i];
    EXPECT_TRUE(b.segment > a.segment || (b.segment == a.segment && b.u > a.u));
  }
  EXPECT_EQ(result.vertices.back().segment, ref.segment_count() - 1);
  EXPECT_EQ(result.vertices.back().u, 1.0);
}

// --- Screen-space flatness ---

// The worst screen distance (in units of the tolerance) between the curve, sampled densely,
// and the projected chords, over segments in front of the camera.
double worst_screen_deviation(const vks::Subdivision& s, const ReferenceEvaluator& ref, bool closed,
                              const vks::ScreenSpace& screen, double tolerance) {
  double worst = 0.0;
  for_each_line(
      s, ref, closed, [&](std::uint32_t k, double u0, double u1, const Vec3& a, const Vec3& b) {
        if (!vks::screen_bound(ref.bezier(k), screen).in_front) return;
        const glm::dvec2 pa = to_pixels(screen, a), pb = to_pixels(screen, b);
        for (int i = 1; i < 32; ++i) {
          const glm::dvec2 q = to_pixels(screen, ref.at(k, u0 + (u1 - u0) * i / 32.0).position);
          worst = std::max(worst, distance_to_chord(q, pa, pb) / tolerance);
        }
      });
  return worst;
}

TEST(Subdivision, screen_flatness_with_an_affine_projection_is_wang_on_the_projected_points) {
  // An orthographic camera: w = 1 everywhere, so the bound must reduce to Wang's formula
  // applied to the projected (pixel) control points.
  vks::ScreenSpace screen;
  screen.view_projection = glm::ortho(-12.0, 12.0, -8.0, 8.0, -100.0, 100.0) *
                           glm::lookAt(glm::dvec3(0, -5, 2), glm::dvec3(0), glm::dvec3(0, 0, 1));
  screen.viewport_width = 1200;
  screen.viewport_height = 800;
  const Spline spline(random_points(12, 5.0, 21), {BasisType::CatmullRom, 0.5, false});
  const ReferenceEvaluator ref(spline);
  for (std::size_t k = 0; k < ref.segment_count(); ++k) {
    vks::Segment projected{};
    for (std::size_t i = 0; i < 4; ++i) {
      const glm::dvec2 q = to_pixels(screen, ref.bezier(k)[i]);
      projected[i] = Vec3(q, 0.0);
    }
    const vks::ScreenBound bound = vks::screen_bound(ref.bezier(k), screen);
    ASSERT_TRUE(bound.in_front);
    for (double t : {0.1, 0.5, 2.0}) {
      EXPECT_EQ(vks::screen_flatness_count(bound, t), vks::flatness_count(projected, t))
          << "segment " << k << " tolerance " << t;
    }
  }
  SubdivisionOptions options;
  options.mode = SubdivisionMode::ScreenFlatness;
  options.tolerance = 0.25;
  options.screen = screen;
  const auto result = vks::subdivide(ref, false, options);
  const double worst = worst_screen_deviation(result, ref, false, screen, options.tolerance);
  EXPECT_LE(worst, 1.0 + 1e-9);
  EXPECT_GT(worst, 0.05);
  EXPECT_EQ(result.segments_behind_camera, 0u);
}

TEST(Subdivision, screen_flatness_under_perspective_keeps_every_chord_within_the_pixels) {
  double overall_min = 1e300, overall_max = 0.0;
  for (const Case& c : kCases) {
    for (double distance : {6.0, 15.0, 60.0}) {
      const Spline spline(random_points(c.n, 3.0, 13), {c.basis, 0.5, c.closed});
      const ReferenceEvaluator ref(spline);
      SubdivisionOptions options;
      options.mode = SubdivisionMode::ScreenFlatness;
      options.screen = perspective_camera(distance, 1920, 1080);
      for (double pixels : {2.0, 0.5}) {
        options.tolerance = pixels;
        const auto result = vks::subdivide(ref, c.closed, options);
        EXPECT_EQ(result.segments_behind_camera, 0u);
        const double worst = worst_screen_deviation(result, ref, c.closed, options.screen, pixels);
        EXPECT_LE(worst, 1.0 + 1e-9) << vks::basis_name(c.basis) << " distance " << distance;
        EXPECT_GT(worst, 0.02) << "the perspective bound should not be wildly pessimistic";
        overall_min = std::min(overall_min, worst);
        overall_max = std::max(overall_max, worst);
      }
    }
  }
  // How close the bound comes: 1 would be exact; a smaller worst case is the price of the
  // rational curve's derivative bound.
  std::cout << "[ screen   ] worst deviation / tolerance per case: " << overall_min << " .. "
            << overall_max << "\n";
}

TEST(Subdivision, screen_flatness_gives_far_curves_fewer_lines) {
  const Spline spline(random_points(20, 3.0, 17), {BasisType::CatmullRom, 0.5, false});
  const ReferenceEvaluator ref(spline);
  SubdivisionOptions options;
  options.mode = SubdivisionMode::ScreenFlatness;
  options.tolerance = 0.5;
  std::size_t previous = std::numeric_limits<std::size_t>::max();
  for (double distance : {8.0, 30.0, 120.0}) {
    options.screen = perspective_camera(distance, 1920, 1080);
    const std::size_t n = vks::subdivide(ref, false, options).vertices.size();
    EXPECT_LT(n, previous) << "distance " << distance;
    previous = n;
  }
}

TEST(Subdivision, screen_flatness_falls_back_where_the_hull_reaches_the_camera_plane) {
  // The camera sits at the origin looking down +y; one segment passes beside and behind it.
  vks::ScreenSpace screen;
  screen.view_projection = glm::perspective(glm::radians(60.0), 1.0, 0.1, 100.0) *
                           glm::lookAt(glm::dvec3(0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1));
  screen.viewport_width = 1000;
  screen.viewport_height = 1000;
  screen.fallback_tolerance = 0.01;
  const Spline spline(
      {{-1, 5, 0}, {0, 6, 0}, {1, 5, 0}, {1, 2, 0}, {1, -3, 0}, {0, -4, 0}, {-1, -3, 0}},
      {BasisType::Bezier, 0.5, false});
  const ReferenceEvaluator ref(spline);
  EXPECT_TRUE(vks::screen_bound(ref.bezier(0), screen).in_front);
  EXPECT_FALSE(vks::screen_bound(ref.bezier(1), screen).in_front);
  SubdivisionOptions options;
  options.mode = SubdivisionMode::ScreenFlatness;
  options.tolerance = 1.0;
  options.screen = screen;
  const auto result = vks::subdivide(ref, false, options);
  EXPECT_EQ(result.segments_behind_camera, 1u);
  EXPECT_EQ(result.counts[1], vks::flatness_count(ref.bezier(1), screen.fallback_tolerance));
  // A near threshold beyond the front segment's nearest control point sends it back too.
  options.screen.min_w = 5.5;
  EXPECT_EQ(vks::subdivide(ref, false, options).segments_behind_camera, 2u);
}

TEST(Subdivision, screen_flatness_rejects_bad_screens) {
  const Spline spline(random_points(5, 1.0, 1), {});
  const ReferenceEvaluator ref(spline);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SubdivisionOptions good;
  good.mode = SubdivisionMode::ScreenFlatness;
  good.tolerance = 1.0;
  good.screen = perspective_camera(10.0, 100, 100);
  EXPECT_NO_THROW(vks::subdivide(ref, false, good));
  for (int bad = 0; bad < 6; ++bad) {
    SubdivisionOptions options = good;
    switch (bad) {
      case 0:
        options.tolerance = 0.0;
        break;
      case 1:
        options.screen.viewport_width = -1.0;
        break;
      case 2:
        options.screen.viewport_height = nan;
        break;
      case 3:
        options.screen.fallback_tolerance = 0.0;
        break;
      case 4:
        options.screen.view_projection[2][3] = nan;
        break;
      case 5:
        options.screen.min_w = std::numeric_limits<double>::infinity();
        break;
    }
    EXPECT_ERROR(vks::subdivide(ref, false, options), vks::ErrorCode::BadInput) << "case " << bad;
  }
}

TEST(Subdivision, speed_bound_integral_inverts_the_break_points) {
  const Spline spline(random_points(8, 4.0, 9), {});
  const ReferenceEvaluator ref(spline);
  for (std::size_t k = 0; k < ref.segment_count(); ++k) {
    const auto bounds = vks::speed_bounds(ref.bezier(k));
    const double total = vks::speed_bound_integral(bounds, 1.0);
    const std::uint32_t n = 37;
    for (std::uint32_t i = 0; i < n; ++i) {
      const double u = vks::max_length_break(bounds, n, i);
      EXPECT_NEAR(vks::speed_bound_integral(bounds, u), total * i / n, 1e-12 * total);
    }
  }
}

}  // namespace

// Every mode of kAllSubdivisionModes has a CPU reference that the GPU paths are compared with:
// on every basis, open and closed, each mode's example options (mode_examples.hpp) give at
// least one line per segment, counts that add up to the vertices, break points that rise from
// u = 0 inside each segment, vertices exactly on the reference curve, and an open curve's
// final (last segment, u = 1). A mode without its case in subdivide() fails here (or earlier,
// in the build).
TEST(Subdivision, every_mode_has_a_cpu_reference_whose_vertices_lie_on_the_curve) {
  for (SubdivisionMode mode : vks::kAllSubdivisionModes) {
    for (BasisType basis : vks::kAllBases) {
      for (bool closed : {false, true}) {
        std::size_t n = 12;  // the first count from 12 up that the basis takes
        while (vks::point_count_error(basis, n, closed)) ++n;
        const Spline spline(random_points(n, 2.0, 17), {basis, 0.5, closed});
        const ReferenceEvaluator ref(spline);
        const SubdivisionOptions options = vks::testing::example_options(mode, 2.0);
        const vks::Subdivision s = vks::subdivide(ref, closed, options);
        const std::string what = std::string(vks::testing::mode_spelling(mode)) + ", " +
                                 std::string(vks::basis_name(basis)) +
                                 (closed ? " closed" : " open");
        ASSERT_EQ(s.counts.size(), ref.segment_count()) << what;
        std::size_t total = closed ? 0 : 1;
        for (std::uint32_t c : s.counts) {
          EXPECT_GE(c, 1u) << what;
          total += c;
        }
        ASSERT_EQ(s.vertices.size(), total) << what;
        std::size_t v = 0;
        for (std::size_t k = 0; k < s.counts.size(); ++k) {
          for (std::uint32_t i = 0; i < s.counts[k]; ++i, ++v) {
            const vks::SubdivisionVertex& x = s.vertices[v];
            EXPECT_EQ(x.segment, k) << what;
            if (i == 0) {
              EXPECT_EQ(x.u, 0.0) << what << " segment " << k;
            } else {
              EXPECT_GT(x.u, s.vertices[v - 1].u) << what << " segment " << k;
            }
            EXPECT_LT(x.u, 1.0) << what;
            EXPECT_EQ(x.position, ref.at(k, x.u).position) << what << " segment " << k;
          }
        }
        if (!closed) {
          EXPECT_EQ(s.vertices.back().segment, ref.segment_count() - 1) << what;
          EXPECT_EQ(s.vertices.back().u, 1.0) << what;
        }
      }
    }
  }
}
