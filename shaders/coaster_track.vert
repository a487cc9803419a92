#version 460
// The track mesh that coaster_track.comp built: world-space vertices, projected.
#extension GL_GOOGLE_include_directive : require
#include "coaster_layout.h"
#include "coaster_shading.glsl"

layout(location = 0) in vec4 in_position;  // xyz, w the material
layout(location = 1) in vec4 in_normal;

layout(location = 0) out vec3 world_position;
layout(location = 1) out vec3 world_normal;
layout(location = 2) flat out uint material;

void main() {
  world_position = in_position.xyz;
  world_normal = in_normal.xyz;
  material = uint(in_position.w + 0.5);
  gl_Position = frame.view_proj * vec4(in_position.xyz, 1.0);
}
