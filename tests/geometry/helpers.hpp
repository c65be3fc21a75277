#pragma once
// Test helpers for exact geometry.
#include <gtest/gtest.h>

#include <initializer_list>
#include <string>

#include "jig/geometry/polygon.hpp"

namespace jig::test {

inline Polygon poly(std::initializer_list<Vec2d> pts) { return Polygon::from_points(std::vector<Vec2d>(pts)); }
inline Polygon rect(double x0, double y0, double x1, double y1) { return poly({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}); }

// The message of the InputError thrown by f (fails the test if none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an exception";
  return "";
}

// Fewer random cases under the sanitizers (same seeds, a prefix of the cases).
#if defined(__SANITIZE_ADDRESS__)
inline constexpr int kScale = 10;
#else
inline constexpr int kScale = 1;
#endif
inline int cases(int n) { return std::max(1, n / kScale); }

}  // namespace jig::test
