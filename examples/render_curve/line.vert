#version 450
// The engine's vertices (vks::gpu::GpuVertex: segment, u, position) drawn as a line strip.
layout(location = 0) in vec3 position;
layout(push_constant) uniform Push {
  mat4 view_projection;
} push;

void main() {
  gl_Position = push.view_projection * vec4(position, 1.0);
}
