// The frame pass's shared arithmetic (frames_*.comp): unit quaternions and the scan element
// GpuFrameMap (frames_layout.h), whose composition is closed:
//   "set n" after anything = "set n";  "rotate q" after "set n" = "set q n";
//   "rotate q2" after "rotate q1" = "rotate q2 q1" (renormalized: a division by its norm).
#ifndef VKSPLINE_FRAMES_COMMON_GLSL
#define VKSPLINE_FRAMES_COMMON_GLSL

// Quaternions as vec4(vector part, real part).
vec4 quat_mul(vec4 a, vec4 b) {
  return vec4(a.w * b.xyz + b.w * a.xyz + cross(a.xyz, b.xyz), a.w * b.w - dot(a.xyz, b.xyz));
}

vec3 quat_rotate(vec4 q, vec3 v) {
  const vec3 t = 2.0 * cross(q.xyz, v);
  return v + q.w * t + cross(q.xyz, t);
}

GpuFrameMap frame_map_identity() {
  GpuFrameMap m;
  m.q = vec4(0.0, 0.0, 0.0, 1.0);
  m.n = vec4(0.0);
  return m;
}

GpuFrameMap frame_map_set(vec3 n) {
  GpuFrameMap m;
  m.q = vec4(0.0, 0.0, 0.0, 1.0);
  m.n = vec4(n, 1.0);
  return m;
}

// `second` after `first`.
GpuFrameMap frame_map_then(GpuFrameMap first, GpuFrameMap second) {
  if (second.n.w != 0.0) return second;
  GpuFrameMap m;
  if (first.n.w != 0.0) {
    const vec3 n = quat_rotate(second.q, first.n.xyz);
    m.q = vec4(0.0, 0.0, 0.0, 1.0);
    m.n = vec4(n / length(n), 1.0);
  } else {
    const vec4 q = quat_mul(second.q, first.q);
    m.q = q / length(q);
    m.n = vec4(0.0);
  }
  return m;
}

// v without its part along the unit axis, normalized; `fallback` where nothing is left.
vec3 perpendicular_unit(vec3 v, vec3 axis, vec3 fallback) {
  const vec3 p = v - dot(v, axis) * axis;
  const float l = length(p);
  return l > 0.0 ? p / l : fallback;
}

#endif
