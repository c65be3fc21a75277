#pragma once
// Errors at input boundaries (files, config, images). Each carries the
// offending value in its message: one clear line for the user.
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

// A device or bus failure (servo timeout, port gone). The CLI maps it to exit 3.
struct DeviceError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace jig
