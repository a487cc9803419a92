// Curves far from the world origin (georeferenced or large-world coordinates) keep the
// precision they have at it, on every GPU path: each curve is moved by offsets from 0 to 1e7
// and checked against the double reference with the bound of its own extent
// (error_bound.hpp section 7, pieces_bound.hpp), which a float32 evaluation at the world
// coordinates misses by orders of magnitude (near 1e6 a float is only good to 1/16).
//
// Evaluation is checked in world coordinates: the GPU's row plus the curve's origin, in
// double, against the reference at the moved points. Subdivision and tessellation are checked
// in the GPU's own frame (local_frame.hpp), because their comparisons rerun its float
// arithmetic; the NURBS and Catmull-Rom pieces too, against PiecesBound of the moved curve
// relative to the origin, with offsets that are multiples of 4096 so that the pieces' inputs
// stay as float-exact as the cases make them (nurbs_cases.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/ext/matrix_transform.hpp>
#include <string>
#include <vector>

#include "compare.hpp"
#include "gpu_fixture.hpp"
#include "local_frame.hpp"
#include "nurbs_cases.hpp"
#include "pieces_check.hpp"
#include "random_points.hpp"
#include "screen_geometry.hpp"
#include "subdivider_fixture.hpp"
#include "tessellator_fixture.hpp"
#include "vkspline/core/basis.hpp"
#include "vkspline/core/local_origin.hpp"
#include "vkspline/core/track.hpp"
#include "vkspline/gpu/resident_pieces.hpp"

namespace vks::gpu_test {
namespace {

// The offsets: along a direction that moves every coordinate (and z a little, as a
// georeferenced height would), from the origin to 1e7.
constexpr double kMagnitudes[] = {0.0, 1e3, 1e5, 1e6, 1e7};
const Vec3 kDirection(1.0, -2.0, 0.25);

// Multiples of 4096 near the same magnitudes, for the pieces.
Vec3 aligned(const Vec3& offset) {
  return 4096.0 * glm::round(offset / 4096.0);
}

// The positions of `points` moved by `offset` (a Hermite list's tangents stay).
std::vector<Vec3> moved(std::span<const Vec3> points, PointRoles roles, const Vec3& offset) {
  return local_points(points, roles, -offset);
}

// The largest side of the positions' bounding box.
double extent_of(std::span<const Vec3> points, PointRoles roles) {
  const std::size_t step = roles == PointRoles::HermitePairs ? 2 : 1;
  Vec3 lo(INFINITY), hi(-INFINITY);
  for (std::size_t i = 0; i < points.size(); i += step) {
    lo = glm::min(lo, points[i]);
    hi = glm::max(hi, points[i]);
  }
  const Vec3 size = hi - lo;
  return std::max({size.x, size.y, size.z});
}

// The smallest count from n up that the basis takes (0: none within 8 more).
std::size_t valid_n(BasisType basis, bool closed, std::size_t n) {
  for (std::size_t k = n; k < n + 8; ++k) {
    if (!point_count_error(basis, k, closed)) return k;
  }
  return 0;
}

std::string offset_name(double magnitude) {
  char text[32];
  std::snprintf(text, sizeof(text), "offset %.0e", magnitude);
  return text;
}

class FarOriginTest : public GpuTest {};

TEST_F(FarOriginTest, sampling_every_basis_far_away_is_as_precise_as_at_the_origin) {
  gpu::Evaluator evaluator(context());
  std::vector<Accuracy> by_offset(std::size(kMagnitudes));
  std::uint32_t seed = 400;
  for (BasisType basis : kAllBases) {
    for (bool closed : {false, true}) {
      const std::size_t n = valid_n(basis, closed, 13);
      if (n == 0) continue;  // a basis without this closed flag
      const PointRoles roles = point_roles(basis);
      // A track-sized curve (50 m) and a small part (5 cm), both around the origin first.
      for (double extent : {50.0, 0.05}) {
        const std::vector<Vec3> base = vks::testing::random_points(n, extent, seed++);
        const double size = extent_of(base, roles);
        for (std::size_t m = 0; m < std::size(kMagnitudes); ++m) {
          const Vec3 offset = kMagnitudes[m] * kDirection;
          const std::vector<Vec3> points = moved(base, roles, offset);
          const std::string label = std::string(basis_name(basis)) +
                                    (closed ? " closed" : " open") + ", extent " +
                                    std::to_string(extent) + ", " + offset_name(kMagnitudes[m]);
          const Accuracy a =
              compare_with_reference(context(), evaluator, points, {basis, 0.5, closed}, 16, label);
          EXPECT_EQ(a.violations, 0u) << a.first_violation;
          // Independently of the bound's own derivation: within 2^-16 of the curve's size,
          // which float32 at the world coordinates misses from offset ~100 sizes on.
          EXPECT_LE(a.position_error, 0x1p-16 * size) << label;
          by_offset[m].merge(a);
        }
      }
    }
  }
  const double at_origin = by_offset[0].position_bound_units;
  for (std::size_t m = 0; m < std::size(kMagnitudes); ++m) {
    std::cout << "[ far      ] sampling, " << offset_name(kMagnitudes[m]) << ": "
              << by_offset[m].summary() << "\n";
    // "Stays where it is": far away no worse than twice the worst at the origin.
    EXPECT_LE(by_offset[m].position_bound_units, 2.0 * at_origin) << offset_name(kMagnitudes[m]);
  }
}

TEST_F(FarOriginTest, the_origin_is_zero_near_the_world_origin_and_near_the_curve_far_from_it) {
  const std::vector<Vec3> base = vks::testing::random_points(12, 50.0, 9);
  const double size = extent_of(base, PointRoles::Positions);
  for (double magnitude : kMagnitudes) {
    const std::vector<Vec3> points = moved(base, PointRoles::Positions, magnitude * kDirection);
    const gpu::ResidentCurve curve(context(), points);
    if (magnitude == 0.0) {
      EXPECT_EQ(curve.origin(), Vec3(0.0));
      continue;
    }
    // Every stored position within 1.5 sizes of the origin, and exactly representable.
    for (const Vec3& p : points) {
      const Vec3 local = p - curve.origin();
      EXPECT_LE(std::max({std::abs(local.x), std::abs(local.y), std::abs(local.z)}), 1.5 * size);
      EXPECT_EQ(local + curve.origin(), p);
    }
  }
  // A Hermite list moves its positions only, and refuses to be read with the other roles.
  const std::vector<Vec3> hermite = moved(base, PointRoles::HermitePairs, 1e6 * kDirection);
  const gpu::ResidentCurve as_points(context(), hermite,
                                     {.origin = local_origin(hermite, PointRoles::HermitePairs)});
  ASSERT_NE(as_points.origin(), Vec3(0.0));
  EXPECT_THROW(gpu::CurveSource(as_points, {BasisType::Hermite, 0.5, false}), SplineError);
  const gpu::ResidentCurve as_pairs(context(), hermite, {.roles = PointRoles::HermitePairs});
  EXPECT_THROW(gpu::CurveSource(as_pairs, {BasisType::CatmullRom, 0.5, false}), SplineError);
  EXPECT_NO_THROW(gpu::CurveSource(as_pairs, {BasisType::Hermite, 0.5, false}));
}

TEST_F(FarOriginTest, nurbs_and_catmull_rom_pieces_far_away_stay_within_their_bound) {
  gpu::Evaluator evaluator(context());
  std::vector<PiecesReport> by_offset(std::size(kMagnitudes));
  std::uint64_t seed = 700;
  for (int degree : {2, 3}) {
    for (Knots kind : {Knots::Clamped, Knots::Periodic}) {
      for (Weights weights : {Weights::One, Weights::Mild}) {
        const NurbsCase c = make_case(degree, kind, weights, 12, seed++);
        for (std::size_t m = 0; m < std::size(kMagnitudes); ++m) {
          const Vec3 offset = aligned(kMagnitudes[m] * kDirection);
          const std::span<const double> w = c.curve.weights();
          const std::span<const double> knots = c.curve.knots();
          const NurbsCurve curve(degree, moved(c.curve.points(), PointRoles::Positions, offset),
                                 std::vector<double>(w.begin(), w.end()),
                                 std::vector<double>(knots.begin(), knots.end()));
          const gpu::ResidentPieces resident =
              gpu::ResidentPieces::nurbs(context(), curve, c.closed);
          // (Some cases lie off centre already: their origin may be set at offset 0 too.)
          if (kMagnitudes[m] >= 1e5) {
            EXPECT_NE(resident.origin(), Vec3(0.0)) << c.label;
          }
          const PiecesBound bound = PiecesBound::nurbs(local_nurbs(curve, resident.origin()));
          const std::string label = c.label + ", " + offset_name(kMagnitudes[m]);
          const PiecesReport r = check_pieces(evaluator, resident, bound, 8, label);
          EXPECT_EQ(r.violations, 0u) << label << ": " << r.first_violation;
          by_offset[m].merge(r);
        }
      }
    }
  }
  for (double alpha : {0.5, 1.0}) {
    for (bool closed : {false, true}) {
      const std::vector<Vec3> base = vks::testing::random_points(11, 50.0, 80);
      for (std::size_t m = 0; m < std::size(kMagnitudes); ++m) {
        const std::vector<Vec3> points =
            moved(base, PointRoles::Positions, aligned(kMagnitudes[m] * kDirection));
        const gpu::ResidentCurve curve(context(), points);
        const gpu::ResidentPieces resident = gpu::ResidentPieces::catmull_rom(curve, alpha, closed);
        EXPECT_EQ(resident.origin(), curve.origin());
        const PiecesBound bound = PiecesBound::catmull_rom(
            local_points(points, PointRoles::Positions, curve.origin()), alpha, closed);
        const std::string label = "catmull-rom alpha " + std::to_string(alpha) +
                                  (closed ? " closed, " : " open, ") + offset_name(kMagnitudes[m]);
        const PiecesReport r = check_pieces(evaluator, resident, bound, 8, label);
        EXPECT_EQ(r.violations, 0u) << label << ": " << r.first_violation;
        by_offset[m].merge(r);
      }
    }
  }
  const double at_origin = by_offset[0].position_units;
  for (std::size_t m = 0; m < std::size(kMagnitudes); ++m) {
    std::cout << "[ far      ] pieces, " << offset_name(kMagnitudes[m]) << ": worst position "
              << by_offset[m].position_units << " bound, derivative "
              << by_offset[m].derivative_units << " bound, " << by_offset[m].samples
              << " samples\n";
    EXPECT_LE(by_offset[m].position_units, 2.0 * at_origin) << offset_name(kMagnitudes[m]);
  }
}

// The camera moved with the curve: the same view of it wherever it is.
ScreenSpace moved_camera(double distance, const Vec3& offset) {
  ScreenSpace screen = vks::testing::perspective_camera(distance, 1920, 1080);
  screen.view_projection = screen.view_projection * glm::translate(glm::dmat4(1.0), -offset);
  return screen;
}

class FarOriginSubdividerTest : public SubdividerTest {};

TEST_F(FarOriginSubdividerTest, every_mode_far_away_matches_the_cpu_as_at_the_origin) {
  std::vector<SubdivisionReport> by_offset(std::size(kMagnitudes));
  for (const CurveCase& c : kCurveCases) {
    const PointRoles roles = point_roles(c.basis);
    const std::vector<Vec3> base = vks::testing::random_points(c.n, 20.0, 31);
    for (std::size_t m = 0; m < std::size(kMagnitudes); ++m) {
      const Vec3 offset = kMagnitudes[m] * kDirection;
      const std::vector<Vec3> points = moved(base, roles, offset);
      const Spline spline(points, {c.basis, 0.5, c.closed});
      const gpu::ResidentCurve curve(context(), points, {.roles = roles});
      const std::string where = ", " + offset_name(kMagnitudes[m]);
      SubdivisionOptions options;
      options.mode = SubdivisionMode::MaxLength;
      options.length = 0.4;
      by_offset[m].merge(
          run_and_compare(curve, spline, options, describe(c, "max-length" + where)).report);
      options.mode = SubdivisionMode::Flatness;
      options.tolerance = 1e-3;
      by_offset[m].merge(
          run_and_compare(curve, spline, options, describe(c, "flatness" + where)).report);
      options.mode = SubdivisionMode::ScreenFlatness;
      options.tolerance = 0.5;
      options.screen = moved_camera(120.0, offset);
      options.screen.fallback_tolerance = 1e-2;
      by_offset[m].merge(
          run_and_compare(curve, spline, options, describe(c, "screen" + where)).report);
      options.mode = SubdivisionMode::Recursive;
      options.length = 1.0;
      options.max_depth = 12;
      by_offset[m].merge(
          run_and_compare(curve, spline, options, describe(c, "recursive" + where)).report);
    }
  }
  for (std::size_t m = 0; m < std::size(kMagnitudes); ++m) {
    std::cout << "[ far      ] subdivision, " << offset_name(kMagnitudes[m]) << ": "
              << by_offset[m].summary() << "\n";
    EXPECT_LE(by_offset[m].ambiguous, ambiguity_cap(by_offset[m].expected_ambiguous))
        << by_offset[m].summary();
  }
}

class FarOriginTessellatorTest : public TessellatorTest {};

TEST_F(FarOriginTessellatorTest, captures_far_away_are_as_precise_as_at_the_origin) {
  for (BasisType basis :
       {BasisType::CatmullRom, BasisType::BSpline, BasisType::Hermite, BasisType::Natural}) {
    const PointRoles roles = point_roles(basis);
    const std::size_t n = valid_n(basis, false, 11);
    const std::vector<Vec3> base = vks::testing::random_points(n, 20.0, 55);
    for (double magnitude : kMagnitudes) {
      const std::vector<Vec3> points = moved(base, roles, magnitude * kDirection);
      SubdivisionOptions options;
      options.mode = SubdivisionMode::MaxLength;
      options.length = 0.5;
      const CaptureReport r = capture_and_check(
          points, {basis, 0.5, false}, options,
          std::string(basis_name(basis)) + " max-length, " + offset_name(magnitude));
      std::cout << "[ far      ] tessellation " << basis_name(basis) << ", "
                << offset_name(magnitude) << ": " << r.summary() << "\n";
    }
  }
}

}  // namespace
}  // namespace vks::gpu_test
