#include <gtest/gtest.h>

#include "vkspline/core/reference.hpp"

TEST(Smoke, catmull_rom_segment_starts_at_second_point) {
  vks::Spline s({{0, 0, 0}, {1, 0, 0}, {2, 1, 0}, {3, 1, 0}}, {});
  vks::ReferenceEvaluator ref(s);
  EXPECT_EQ(ref.at(0, 0.0).position, vks::Vec3(1, 0, 0));
}
