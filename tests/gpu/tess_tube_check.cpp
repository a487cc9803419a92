#include "tess_tube_check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>

#include "tess_capture_check.hpp"
#include "vkspline/core/reference.hpp"

namespace vks::gpu_test {

TubeReport check_tube(const Spline& spline, const gpu::TubeCapture& tube, bool shared_ends,
                      const std::string& label) {
  const ReferenceEvaluator reference(spline);
  TubeReport report;
  const std::size_t segments = spline.segment_count();
  const auto r = static_cast<std::uint32_t>(tube.profile.size());
  EXPECT_EQ(tube.ring, r + 1);
  for (std::size_t k = 0; k < segments; ++k) {
    for (std::uint32_t i = 0; i <= tube.counts[k]; ++i) {
      for (std::uint32_t j = 0; j <= r; ++j) {
        const gpu::TubeVertex& v = tube.at(k, i, j);
        ++report.vertices;
        const std::string where = label + " segment " + std::to_string(k) + " ring " +
                                  std::to_string(i) + " vertex " + std::to_string(j);
        if (v.segment != k || v.around != j) {
          report.violation(where + ": slot holds segment " + std::to_string(v.segment) +
                           " vertex " + std::to_string(v.around));
          continue;
        }
        const CurvePoint c = reference.at(k, v.u);
        const Vec3 offset = vec_of(v.position) - c.position;
        const glm::dvec4 q = tube.profile[j % r];
        const double want = std::hypot(q.x, q.y);
        const double got = glm::length(offset);
        // Float rounding of the centre and the frame: relative to the centre's magnitude.
        const double tolerance = 1e-5 * (want + max_coordinate(c.position) + 1.0);
        const double radius_error = std::abs(got - want);
        report.radius_error = std::max(report.radius_error, radius_error / want);
        if (!(radius_error <= tolerance)) {
          report.violation(where + ": " + std::to_string(got) + " from the curve, profile says " +
                           std::to_string(want));
        }
        // Where the tangent vanishes (repeated points) the frame falls back: no lean to check.
        const bool has_tangent = glm::length(c.d1) > 1e-9 * (max_coordinate(c.position) + 1.0);
        const double along =
            has_tangent ? std::abs(glm::dot(offset, glm::normalize(c.d1))) / got : 0.0;
        report.along_tangent = std::max(report.along_tangent, along);
        if (!(along <= 1e-3)) {
          report.violation(where + ": the section leans along the tangent by " +
                           std::to_string(along));
        }
        const double normal_length = glm::length(vec_of(v.normal));
        if (!(std::abs(normal_length - 1.0) <= 1e-5)) {
          report.violation(where + ": normal of length " + std::to_string(normal_length));
        }
        if (j == r && !same_bits(v.position, tube.at(k, i, 0).position)) {
          report.violation(where + ": the seam does not close");
        }
      }
    }
  }
  if (shared_ends) {
    const std::size_t joins = spline.spec().closed ? segments : segments - 1;
    for (std::size_t k = 0; k < joins; ++k) {
      const std::size_t next = (k + 1) % segments;
      for (std::uint32_t j = 0; j <= r; ++j) {
        if (!same_bits(tube.at(k, tube.counts[k], j).position, tube.at(next, 0, j).position)) {
          report.violation(label + ": the end ring of segment " + std::to_string(k) +
                           " and the start ring of " + std::to_string(next) + " differ at " +
                           std::to_string(j));
          break;
        }
      }
    }
  }
  return report;
}

}  // namespace vks::gpu_test
