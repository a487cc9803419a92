// vks::local_origin and vks::relative_to_origin: the origin the GPU holds a curve relative to
// (core/local_origin.hpp). Properties over seeded random curves of many sizes and distances:
// near the world origin it is zero; far from it every position lies within 1.5 extents of it
// and moves there without rounding; a Hermite list's tangents do not count; and a camera
// composed with it maps local positions where the world camera maps world ones.
#include "vkspline/core/local_origin.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <random>
#include <vector>

namespace vks {
namespace {

struct Box {
  Vec3 lo, hi;
  double extent() const {
    const Vec3 s = hi - lo;
    return std::max({s.x, s.y, s.z});
  }
};

Box box_of(const std::vector<Vec3>& points, std::size_t step = 1) {
  Box b{Vec3(INFINITY), Vec3(-INFINITY)};
  for (std::size_t i = 0; i < points.size(); i += step) {
    b.lo = glm::min(b.lo, points[i]);
    b.hi = glm::max(b.hi, points[i]);
  }
  return b;
}

std::vector<Vec3> random_curve(std::mt19937_64& rng, std::size_t n, double size,
                               const Vec3& centre) {
  std::uniform_real_distribution<double> unit(-0.5, 0.5);
  std::vector<Vec3> points;
  for (std::size_t i = 0; i < n; ++i) {
    points.push_back(centre + size * Vec3(unit(rng), unit(rng), unit(rng)));
  }
  return points;
}

TEST(LocalOrigin, is_zero_for_curves_near_the_world_origin) {
  std::mt19937_64 rng(1);
  for (double size : {1e-6, 1e-3, 1.0, 1e3, 1e6}) {
    for (double away : {0.0, 0.5, 1.0, 3.0}) {  // the centre, in sizes from the origin
      const auto points = random_curve(rng, 20, size, Vec3(away * size, -away * size, 0.0));
      // Every coordinate within four extents of the world origin: nothing moves.
      const Box b = box_of(points);
      const double reach = std::max({std::abs(b.lo.x), std::abs(b.lo.y), std::abs(b.lo.z),
                                     std::abs(b.hi.x), std::abs(b.hi.y), std::abs(b.hi.z)});
      if (reach > 4.0 * b.extent()) continue;
      EXPECT_EQ(local_origin(points), Vec3(0.0)) << size << " " << away;
    }
  }
  EXPECT_EQ(local_origin(std::vector<Vec3>{}), Vec3(0.0));
  EXPECT_EQ(local_origin(std::vector<Vec3>{Vec3(0.0)}), Vec3(0.0));
}

TEST(LocalOrigin, far_away_every_position_is_near_it_and_moves_there_exactly) {
  std::mt19937_64 rng(2);
  std::size_t cases = 0;
  for (double size : {1e-3, 1.0, 50.0, 1e4}) {
    for (double distance : {1e2, 1e4, 1e6, 1e7, 1e9}) {
      if (distance < 8.0 * size) continue;
      const Vec3 centre = distance * glm::normalize(Vec3(1.0, -2.0, 0.3));
      const auto points = random_curve(rng, 30, size, centre);
      const Vec3 o = local_origin(points);
      const double extent = box_of(points).extent();
      ASSERT_NE(o, Vec3(0.0)) << size << " at " << distance;
      for (const Vec3& p : points) {
        const Vec3 local = p - o;
        for (int c = 0; c < 3; ++c) {
          EXPECT_LT(std::abs(local[c]), 1.5 * extent) << size << " at " << distance;
        }
        // No rounding: the local point moves back to the very same double.
        EXPECT_EQ(local + o, p) << size << " at " << distance;
      }
      ++cases;
    }
  }
  EXPECT_GE(cases, 15u);
  // One position repeated is its own origin: the local curve is all zeros.
  const std::vector<Vec3> same(4, Vec3(1e6, 2e6, 3.0));
  EXPECT_EQ(local_origin(same), same[0]);
}

TEST(LocalOrigin, hermite_tangents_do_not_count) {
  // Positions far away, tangents near zero: the origin follows the positions only.
  std::vector<Vec3> list;
  for (int i = 0; i < 8; ++i) {
    list.push_back(Vec3(1e6 + 10.0 * i, 2e6, 5.0));  // p_i
    list.push_back(Vec3(10.0, 0.0, 1.0));            // t_i
  }
  EXPECT_EQ(point_roles(BasisType::Hermite), PointRoles::HermitePairs);
  EXPECT_EQ(point_roles(BasisType::CatmullRom), PointRoles::Positions);
  const Vec3 o = local_origin(list, PointRoles::HermitePairs);
  for (std::size_t i = 0; i < list.size(); i += 2) {
    EXPECT_LT(glm::length(list[i] - o), 1.5 * 70.0 * std::sqrt(3.0));
  }
  // Read as positions, the tangents near zero make it one curve around the world origin.
  EXPECT_EQ(local_origin(list, PointRoles::Positions), Vec3(0.0));
}

TEST(LocalOrigin, a_camera_relative_to_it_sees_local_points_where_the_world_camera_sees_them) {
  const Vec3 o(1048576.0, -2097152.0, 256.0);
  const glm::dmat4 vp = glm::perspective(glm::radians(60.0), 16.0 / 9.0, 0.1, 1e4) *
                        glm::lookAt(o + Vec3(0.0, -80.0, 30.0), o, Vec3(0.0, 0.0, 1.0));
  const glm::dmat4 local = relative_to_origin(vp, o);
  std::mt19937_64 rng(3);
  for (const Vec3& p : random_curve(rng, 50, 40.0, o)) {
    const glm::dvec4 want = vp * glm::dvec4(p, 1.0);
    const glm::dvec4 got = local * glm::dvec4(p - o, 1.0);
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(got[c], want[c], 1e-9 * (1.0 + std::abs(want[c])));
  }
  EXPECT_EQ(relative_to_origin(vp, Vec3(0.0)), vp);
}

}  // namespace
}  // namespace vks
