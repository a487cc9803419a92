// gpu::Tessellator's tubes (capture_tube), checked on their cross-section around the curve
// (tess_tube_check.hpp) for every profile shape, and their frame following the knot normals
// the engine supplies.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <iostream>
#include <string>
#include <vector>

#include "expect_error.hpp"
#include "tess_tube_check.hpp"
#include "tessellator_fixture.hpp"
#include "vkspline/core/error.hpp"
#include "vkspline/core/reference.hpp"

namespace vks::gpu_test {
namespace {

TEST_F(TessellatorTest, tube_vertices_lie_on_the_cross_section_around_the_curve) {
  const auto points = random_points_mt64(10, 4.0, 51);
  for (BasisType basis : {BasisType::CatmullRom, BasisType::Natural, BasisType::BSpline}) {
    for (gpu::ProfileShape shape :
         {gpu::ProfileShape::Circle, gpu::ProfileShape::Square, gpu::ProfileShape::Rail}) {
      const CurveSpec spec{basis, 0.5, basis != BasisType::Natural};
      const Spline spline(points, spec);
      const gpu::ResidentCurve curve(context(), points);
      gpu::TubeOptions tube;
      tube.shape = shape;
      tube.radius = 0.15;
      tube.sides = 10;
      tube.offset = shape == gpu::ProfileShape::Rail ? glm::dvec2(0.4, 0.1) : glm::dvec2(0.0);
      const gpu::TubeCapture capture =
          tessellator().capture_tube({curve, spec}, max_length(0.5), tube);
      const std::string label =
          std::string(basis_name(basis)) + " shape " + std::to_string(static_cast<int>(shape));
      const TubeReport report = check_tube(spline, capture, true, label);
      EXPECT_EQ(report.violations, 0u) << report.first_violation;
      EXPECT_GT(report.vertices, 100u);
      std::cout << "[ tess     ] tube " << label << ": " << report.vertices
                << " vertices, worst radius error " << report.radius_error << ", worst lean "
                << report.along_tangent << "\n";
    }
  }
}

TEST_F(TessellatorTest, tube_follows_the_engine_supplied_knot_normals) {
  // A helix: its knot normals point at the axis; the tube's "up" must follow them exactly at
  // the knots, and every vertex stays on the circle.
  std::vector<Vec3> points;
  for (int i = 0; i < 16; ++i) {
    const double a = 0.6 * i;
    points.emplace_back(3.0 * std::cos(a), 3.0 * std::sin(a), 0.4 * i);
  }
  const CurveSpec spec{BasisType::CatmullRom, 0.5, false};
  const Spline spline(points, spec);
  const ReferenceEvaluator reference(spline);
  const gpu::ResidentCurve curve(context(), points);
  gpu::TubeOptions tube;
  tube.shape = gpu::ProfileShape::Rail;
  tube.radius = 0.2;
  for (std::size_t k = 0; k <= spline.segment_count(); ++k) {
    const CurvePoint c =
        k < spline.segment_count() ? reference.at(k, 0.0) : reference.at(k - 1, 1.0);
    tube.knot_normals.push_back(Vec3(-c.position.x, -c.position.y, 0.0));  // towards the axis
  }
  const gpu::TubeCapture capture = tessellator().capture_tube({curve, spec}, max_length(0.3), tube);
  const TubeReport report = check_tube(spline, capture, true, "helix rail");
  EXPECT_EQ(report.violations, 0u) << report.first_violation;
  // At each knot the profile's top (the head's centre line, (0, r)) lies along the normal.
  for (std::size_t k = 0; k < spline.segment_count(); ++k) {
    const CurvePoint c = reference.at(k, 0.0);
    const Vec3 t = glm::normalize(c.d1);
    Vec3 n = tube.knot_normals[k] - glm::dot(tube.knot_normals[k], t) * t;
    n = glm::normalize(n);
    // Profile vertices 6 and 7 are the head's top edge (r, r) -> (-r, r): their midpoint is r up.
    const Vec3 top =
        0.5 * (vec_of(capture.at(k, 0, 6).position) + vec_of(capture.at(k, 0, 7).position));
    const Vec3 up = glm::normalize(top - c.position);
    EXPECT_GT(glm::dot(up, n), 1.0 - 1e-5) << "segment " << k;
  }

  EXPECT_ERROR(
      {
        gpu::TubeOptions wrong = tube;
        wrong.knot_normals.pop_back();
        (void)tessellator().capture_tube({curve, spec}, max_length(0.3), wrong);
      },
      vks::ErrorCode::BadInput);
}

}  // namespace
}  // namespace vks::gpu_test
