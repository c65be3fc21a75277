#pragma once
// Test helpers for the grasp module.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "../common/test_support.hpp"
#include "jig/core/scene.hpp"

namespace jig::grasp::test {

using jig::test::cases;
using jig::test::error_of;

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
