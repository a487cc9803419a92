#version 460
// The sky: one triangle that covers the screen, at depth 0 (infinitely far with reverse-Z),
// drawn last with the depth test so that only pixels nothing else covered run its shader.
// The view ray is computed here, at the corners: it is linear in the screen position, so
// the interpolated ray is exact and the fragment shader only normalizes it.
#extension GL_GOOGLE_include_directive : require
#include "coaster_layout.h"
#include "coaster_shading.glsl"

layout(location = 0) out vec3 ray;

void main() {
  const vec2 corners[3] = vec2[3](vec2(-1, -1), vec2(3, -1), vec2(-1, 3));
  const vec2 ndc = corners[gl_VertexIndex];
  // With the infinite reverse-Z projection, clip depth 0 unprojects to a direction (w = 0).
  ray = (frame.inv_view_proj * vec4(ndc, 0.0, 1.0)).xyz;
  gl_Position = vec4(ndc, 0.0, 1.0);
}
