#include "gpu/detail/float_params.hpp"

#include <cmath>
#include <string>

#include "vkspline/core/error.hpp"

namespace vks::gpu {

float positive_float32(double value, const char* what) {
  const auto f = static_cast<float>(value);
  if (!(f > 0.0f) || !std::isfinite(f)) {
    throw_bad_input(std::string(what) + " " + std::to_string(value) +
                    " is not a positive finite float32, which the GPU computes in");
  }
  return f;
}

float finite_float32(double value, const char* what) {
  const auto f = static_cast<float>(value);
  if (!std::isfinite(f)) throw_bad_input(std::string(what) + " is not a finite float32");
  return f;
}

}  // namespace vks::gpu
