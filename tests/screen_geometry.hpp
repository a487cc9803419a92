// The geometry the subdivision tests (CPU reference and GPU alike) measure their guarantees
// in: distances from a curve to its chords, in object space or in pixels, and the camera the
// screen-flatness cases look through. Header-only: core_tests and gpu_tests both include it.
#pragma once

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "vkspline/core/subdivision.hpp"
#include "vkspline/core/vec.hpp"

namespace vks::testing {

// Distance from q to the segment [a, b] (V: glm::dvec2 or glm::dvec3).
template <typename V>
double distance_to_chord(const V& q, const V& a, const V& b) {
  const V ab = b - a;
  const double len2 = glm::dot(ab, ab);
  const double t = len2 > 0.0 ? std::clamp(glm::dot(q - a, ab) / len2, 0.0, 1.0) : 0.0;
  return glm::length(q - (a + t * ab));
}

// Pixel coordinates of x under `screen` (w > 0 assumed).
inline glm::dvec2 to_pixels(const ScreenSpace& screen, const Vec3& x) {
  const glm::dvec4 c = screen.view_projection * glm::dvec4(x, 1.0);
  return {(c.x / c.w + 1.0) * 0.5 * screen.viewport_width,
          (c.y / c.w + 1.0) * 0.5 * screen.viewport_height};
}

// The norm of the pixel map's derivative at x (w > 0): how far a pixel moves per unit of x.
inline double pixel_lipschitz(const ScreenSpace& screen, const Vec3& x) {
  const glm::dmat4& m = screen.view_projection;
  const glm::dvec4 c = m * glm::dvec4(x, 1.0);
  double sum = 0.0;
  for (int axis = 0; axis < 2; ++axis) {
    const double half = 0.5 * (axis == 0 ? screen.viewport_width : screen.viewport_height);
    for (int j = 0; j < 3; ++j) {
      const double d = half * (m[j][axis] / c.w - c[axis] * m[j][3] / (c.w * c.w));
      sum += d * d;
    }
  }
  return std::sqrt(sum);
}

// A camera at (0, -d, 0.3 d) looking at the origin, 60 degree vertical field of view.
inline ScreenSpace perspective_camera(double distance, double width, double height) {
  ScreenSpace screen;
  const glm::dmat4 view =
      glm::lookAt(glm::dvec3(0.0, -distance, 0.3 * distance), glm::dvec3(0.0), glm::dvec3(0, 0, 1));
  const glm::dmat4 projection = glm::perspective(glm::radians(60.0), width / height, 0.1, 1e4);
  screen.view_projection = projection * view;
  screen.viewport_width = width;
  screen.viewport_height = height;
  return screen;
}

}  // namespace vks::testing
