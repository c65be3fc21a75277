#pragma once
// The arm's error at its device boundary (see jig/core/error.hpp for the policy).
#include <stdexcept>

namespace jig::arm {

// A device or bus failure (port gone, cannot open, write failed). The CLI maps
// it to exit 3. A servo that does not answer is a result (bus.hpp), not this.
struct DeviceError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace jig::arm
