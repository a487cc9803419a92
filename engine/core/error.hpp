// Errors that the core reports to its callers.
#pragma once

#include <stdexcept>
#include <string>

namespace vks {

// A curve that cannot be built as asked: too few points for its basis, a point count the
// basis cannot split into segments, a non-finite coordinate or tension. The message says
// what was expected.
class SplineError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace vks
