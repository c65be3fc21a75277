#pragma once
// Test helpers for the grasp module.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "jig/geometry/scene.hpp"

namespace jig::grasp::test {

// The message of the exception thrown by f (fails the test if none).
template <class E = std::exception, class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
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

inline std::filesystem::path shared_datasets() { return JIG_SHARED_DATASETS; }

// A two-object scene: a, b with goal `relative`, a wall as the fixed body.
inline Scene pair_scene(std::vector<Vec2d> a, std::vector<Vec2d> b, Pose2d rel, bool overlap = true) {
  Scene s;
  s.fixed.push_back(Body{"wall", {{-500, -500}, {500, -500}, {500, -490}, {-500, -490}}});
  s.objects.push_back(Body{"a", std::move(a)});
  s.objects.push_back(Body{"b", std::move(b)});
  s.goal.a = "a";
  s.goal.b = "b";
  s.goal.relative = rel;
  s.goal.overlap = overlap;
  return s;
}

inline std::vector<Vec2d> rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

}  // namespace jig::grasp::test
