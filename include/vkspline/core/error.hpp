// The one error type of the engine: a code the caller can act on, and a message that says
// what happened and what was expected. Every failure the engine reports to its caller is a
// vks::Error (or one of its kinds below); anything else that escapes is a bug.
#pragma once

#include <stdexcept>
#include <string>

namespace vks {

enum class ErrorCode {
  BadInput,           // a track file, a curve, a parameter the engine cannot take: fix the input
  LimitExceeded,      // valid input whose result passes a limit (vertices, a buffer, a budget)
  DeviceUnavailable,  // no Vulkan driver or device, or the device lacks a needed feature
  OutOfDeviceMemory,  // the driver ran out of device (or host) memory
  DeviceLost,         // the device was lost (a fault, a reset, a removed GPU)
  DeviceError,        // any other unexpected result of a Vulkan call
  Internal,           // an invariant of the engine broke: a bug to report
};

// "bad input", "limit exceeded", ...
const char* error_code_name(ErrorCode code);

// The exit status the engine's tools (vkspline, vkspline_coaster) give an error: 2 for what
// the user can fix in the input (BadInput, LimitExceeded), 1 for the device and the rest.
int exit_status(ErrorCode code);

class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ErrorCode code() const { return code_; }

 private:
  ErrorCode code_;
};

// A curve that cannot be built as asked: too few points for its basis, a point count the
// basis cannot split into segments, a non-finite coordinate or tension. The message says
// what was expected. Always ErrorCode::BadInput.
class SplineError : public Error {
 public:
  explicit SplineError(const std::string& message) : Error(ErrorCode::BadInput, message) {}
};

// Shorthands for the two codes that input causes.
[[noreturn]] inline void throw_bad_input(const std::string& message) {
  throw Error(ErrorCode::BadInput, message);
}
[[noreturn]] inline void throw_limit(const std::string& message) {
  throw Error(ErrorCode::LimitExceeded, message);
}

}  // namespace vks
