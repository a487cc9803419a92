#version 460
// tess_tube_eval.glsl, built for rendering: positions for the
// rasterizer only.
// Two modules rather than a specialization constant: synchronization validation counts a
// storage buffer that a module declares as written by every draw, whatever the constant says.
#extension GL_GOOGLE_include_directive : require
#include "tess_tube_eval.glsl"
