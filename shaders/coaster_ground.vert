#version 460
// The ground: one square (two triangles, from gl_VertexIndex) at the ground height, centred
// under the track, large enough that the fog hides its edge.
#extension GL_GOOGLE_include_directive : require
#include "coaster_layout.h"
#include "coaster_shading.glsl"

layout(location = 0) out vec3 world_position;

void main() {
  const vec2 corners[6] = vec2[6](vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, -1), vec2(1, 1),
                                  vec2(-1, 1));
  const vec2 xy = frame.ground.zw + frame.ground.y * corners[gl_VertexIndex];
  world_position = vec3(xy, frame.ground.x);
  gl_Position = frame.view_proj * vec4(world_position, 1.0);
}
