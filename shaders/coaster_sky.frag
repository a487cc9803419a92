#version 460
// The sky's colour along this pixel's view ray; below the horizon, where the ground plane
// ends, the horizon colour (full fog).
#extension GL_GOOGLE_include_directive : require
#include "coaster_layout.h"
#include "coaster_shading.glsl"

layout(location = 0) in vec3 ray;
layout(location = 0) out vec4 out_colour;

void main() {
  out_colour = vec4(sky_colour(normalize(ray)), 1.0);
}
