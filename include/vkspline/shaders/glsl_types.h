// GLSL's scalar, vector and matrix type names for C++ (as GLM types), so that a struct the
// shared headers declare once reads the same on both sides. Every GLM type used here is
// column-major with the std430 sizes of its GLSL twin (the layouts' static_asserts check it).
#ifndef VKSPLINE_GLSL_TYPES_H
#define VKSPLINE_GLSL_TYPES_H

#ifdef __cplusplus
#include <cstdint>
#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>
namespace vks::glsl {
using uint = std::uint32_t;
using uvec4 = glm::uvec4;
using vec4 = glm::vec4;
using mat4 = glm::mat4;
}  // namespace vks::glsl
#endif

#endif
