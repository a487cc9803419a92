#include "vkspline/core/error.hpp"

namespace vks {

const char* error_code_name(ErrorCode code) {
  switch (code) {
    case ErrorCode::BadInput:
      return "bad input";
    case ErrorCode::LimitExceeded:
      return "limit exceeded";
    case ErrorCode::DeviceUnavailable:
      return "device unavailable";
    case ErrorCode::OutOfDeviceMemory:
      return "out of device memory";
    case ErrorCode::DeviceLost:
      return "device lost";
    case ErrorCode::DeviceError:
      return "device error";
    case ErrorCode::Internal:
      return "internal error";
  }
  return "unknown error code";
}

int exit_status(ErrorCode code) {
  return code == ErrorCode::BadInput || code == ErrorCode::LimitExceeded ? 2 : 1;
}

}  // namespace vks
