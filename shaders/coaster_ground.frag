#version 460
// A procedural grass checkerboard with survey lines, filtered by its screen-space footprint
// (fwidth) so that it fades to its average instead of shimmering towards the horizon.
#extension GL_GOOGLE_include_directive : require
#include "coaster_layout.h"
#include "coaster_shading.glsl"

layout(location = 0) in vec3 world_position;
layout(location = 0) out vec4 out_colour;

const float kTile = 5.0;   // m
const float kGrid = VKS_GROUND_PATTERN_PERIOD;  // m between survey lines
const vec3 kGrassA = vec3(0.13, 0.27, 0.06);
const vec3 kGrassB = vec3(0.17, 0.33, 0.08);
const vec3 kLine = vec3(0.34, 0.36, 0.28);

// The box-filtered checker (the integral of the square wave over the pixel's footprint).
float filtered_checker(vec2 p) {
  const vec2 w = max(fwidth(p), vec2(1e-4));
  const vec2 i = 2.0 * (abs(fract((p - 0.5 * w) * 0.5) - 0.5) -
                        abs(fract((p + 0.5 * w) * 0.5) - 0.5)) / w;
  return 0.5 - 0.5 * i.x * i.y;
}

// Thin lines every kGrid metres, antialiased and faded out once they are thinner than a pixel.
float grid_lines(vec2 p) {
  const vec2 q = p / kGrid;
  const vec2 w = max(fwidth(q), vec2(1e-5));
  const vec2 d = abs(fract(q - 0.5) - 0.5) / w;  // distance to a line, in pixels
  const float line = 1.0 - min(min(d.x, d.y), 1.0);
  const float width = 0.12 / kGrid;  // a 12 cm line
  return line * clamp(width / max(w.x, w.y), 0.0, 1.0) * 0.9 + line * 0.1;
}

void main() {
  const vec2 p = world_position.xy;
  vec3 albedo = mix(kGrassA, kGrassB, filtered_checker(p / kTile));
  albedo = mix(albedo, kLine, grid_lines(p));
  const vec3 lit = lambert_ground(albedo);
  out_colour = vec4(apply_fog(lit, world_position), 1.0);
}
