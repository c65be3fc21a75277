#pragma once
// Errors at input boundaries (files, config, images, command-line values).
// Each carries the file, field and offending value in its message: one clear
// line for the user. The error policy of every module:
//   - bad input: throw InputError (here) -> exit 2;
//   - a device or bus failure: jig::arm::DeviceError (jig/arm/error.hpp) -> exit 3;
//   - an expected outcome (no grasp, unreachable, servo timeout): a result type;
//   - a bug: JIG_ASSERT (jig/core/assert.hpp).
#include <stdexcept>
#include <string>

namespace jig {

// Bad input from a user: a file, field or value. The CLI maps it to exit 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A polygon that is not simple, degenerate or non-finite (a kind of InputError).
struct InvalidPolygon : InputError {
  using InputError::InputError;
};

}  // namespace jig
