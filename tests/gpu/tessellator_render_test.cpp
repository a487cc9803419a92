// gpu::Tessellator's rendering (render): the curve and its tube land where the camera puts
// them.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tessellator_fixture.hpp"

namespace vks::gpu_test {
namespace {

TEST_F(TessellatorTest, renders_the_curve_and_the_tube_where_the_camera_says) {
  // A circle of radius 2 in the plane z = 0, seen from above: an orthographic camera maps
  // x, y in [-3, 3] to the 128 x 128 target (Vulkan's y points down the image).
  std::vector<Vec3> points;
  for (int i = 0; i < 12; ++i) {
    const double a = 2.0 * 3.14159265358979 * i / 12;
    points.emplace_back(2.0 * std::cos(a), 2.0 * std::sin(a), 0.0);
  }
  const CurveSpec spec{BasisType::CatmullRom, 0.5, true};
  const gpu::ResidentCurve curve(context(), points);
  gpu::RenderOptions view;
  view.width = view.height = 128;
  view.view_projection = glm::dmat4(1.0 / 3, 0, 0, 0,   // column 0
                                    0, -1.0 / 3, 0, 0,  // column 1 (y flipped)
                                    0, 0, -0.1, 0,      // column 2 (up is nearer)
                                    0, 0, 0.5, 1);      // column 3
  auto lit = [&](const gpu::RenderedFrame& frame, double x, double y) {
    const int px = static_cast<int>((x / 3.0 + 1.0) * 64.0);
    const int py = static_cast<int>((-y / 3.0 + 1.0) * 64.0);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const std::size_t at = (static_cast<std::size_t>(py + dy) * 128 + (px + dx)) * 4;
        if (frame.rgba[at] > 100) return true;  // the curve's colour has red 255
      }
    }
    return false;
  };
  for (bool as_tube : {false, true}) {
    gpu::TubeOptions tube;
    tube.radius = 0.1;
    const gpu::RenderedFrame frame =
        tessellator().render({curve, spec}, max_length(0.1), view, as_tube ? &tube : nullptr);
    ASSERT_EQ(frame.rgba.size(), 128u * 128u * 4u);
    EXPECT_TRUE(lit(frame, 2.0, 0.0) && lit(frame, 0.0, 2.0) && lit(frame, -2.0, 0.0) &&
                lit(frame, 0.0, -2.0))
        << (as_tube ? "tube" : "curve") << " missing where the circle projects";
    EXPECT_FALSE(lit(frame, 0.0, 0.0)) << "the centre should be background";
    EXPECT_FALSE(lit(frame, 2.8, 2.8)) << "the corner should be background";
  }
}

}  // namespace
}  // namespace vks::gpu_test
