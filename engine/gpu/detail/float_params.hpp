// The float32 copies of the parameters that GPU passes compute with, refused where float32
// cannot hold them (they would divide by zero or infinity on the GPU). Internal to engine/gpu.
#pragma once

namespace vks::gpu {

// Throws Error(BadInput) naming `what` unless float(value) is positive and finite.
float positive_float32(double value, const char* what);
// Throws Error(BadInput) naming `what` unless float(value) is finite.
float finite_float32(double value, const char* what);

}  // namespace vks::gpu
