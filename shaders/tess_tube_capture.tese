#version 460
// tess_tube_eval.glsl, built for capture: also writes every
// vertex to the capture buffer (rasterization is discarded).
// Two modules rather than a specialization constant: synchronization validation counts a
// storage buffer that a module declares as written by every draw, whatever the constant says.
#define VKS_TESS_CAPTURE 1
#extension GL_GOOGLE_include_directive : require
#include "tess_tube_eval.glsl"
