#include "jig/core/assert.hpp"

#include <cstdio>
#include <cstdlib>

namespace jig::detail {

void assertion_failed(const char* condition, const char* message, const char* file, int line) noexcept {
  std::fprintf(stderr, "jig: assertion failed (a bug): %s: %s [%s:%d]\n", message, condition, file, line);
  std::abort();
}

}  // namespace jig::detail
