// Lighting, sky and fog shared by the coaster's fragment shaders: one directional light (the
// sun, FrameUniforms::sun), a sky-coloured ambient term, Phong specular, and distance fog
// that fades everything into the horizon colour, so the ground plane's far edge and the sky
// below the horizon meet without a seam. Colours are linear; the targets are sRGB.
#ifndef VKSPLINE_COASTER_SHADING_GLSL
#define VKSPLINE_COASTER_SHADING_GLSL

layout(std140, set = 0, binding = VKS_FRAME_BINDING_UNIFORMS) uniform Frame {
  FrameUniforms frame;
};

const vec3 kZenith = vec3(0.075, 0.23, 0.62);
const vec3 kHorizon = vec3(0.56, 0.70, 0.86);
const vec3 kSunColour = vec3(1.0, 0.95, 0.86);
const vec3 kSkyAmbient = vec3(0.30, 0.40, 0.55);
const vec3 kGroundBounce = vec3(0.16, 0.17, 0.10);
const float kFogDensity = 0.0009;  // per metre: half the contrast gone at about 770 m

// Cheap on a CPU rasterizer (every pixel of the sky runs this): sqrt instead of pow for the
// gradient, the sun's glow as repeated squares, its disc only where it can be.
vec3 sky_colour(vec3 dir) {
  const float up = clamp(dir.z, 0.0, 1.0);
  vec3 colour = mix(kHorizon, kZenith, sqrt(up));
  const float sun = max(dot(dir, frame.sun.xyz), 0.0);
  const float s2 = sun * sun;
  const float s4 = s2 * s2;
  const float s8 = s4 * s4;
  colour += kSunColour * (0.12 * s8 * s4);  // glow: sun^12
  if (sun > 0.995) colour += kSunColour * (6.0 * pow(sun, 900.0));  // the disc
  return colour;
}

// Phong: ambient from the sky above and the ground below, Lambert diffuse, a specular lobe.
vec3 phong(vec3 albedo, vec3 n, vec3 position, float specular, float shininess) {
  const vec3 l = frame.sun.xyz;
  const vec3 v = normalize(frame.eye.xyz - position);
  const vec3 ambient = mix(kGroundBounce, kSkyAmbient, 0.5 + 0.5 * n.z);
  const float diffuse = max(dot(n, l), 0.0);
  const vec3 r = reflect(-l, n);
  const float highlight = diffuse > 0.0 ? pow(max(dot(r, v), 0.0), shininess) : 0.0;
  return albedo * (ambient + diffuse * kSunColour) + specular * highlight * kSunColour;
}

// Lambert only, for the ground (a matte, upward-facing plane: n = +z).
vec3 lambert_ground(vec3 albedo) {
  const float diffuse = max(frame.sun.z, 0.0);
  return albedo * (kSkyAmbient + diffuse * kSunColour);
}

vec3 apply_fog(vec3 colour, vec3 position) {
  const float distance = length(position - frame.eye.xyz);
  const float fog = 1.0 - exp(-kFogDensity * distance);
  return mix(colour, kHorizon, fog);
}

#endif
