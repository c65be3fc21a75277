#pragma once
// Test helpers for exact geometry.
#include <gtest/gtest.h>

#include <initializer_list>
#include <string>

#include "../common/test_support.hpp"
#include "jig/geometry/polygon.hpp"

namespace jig::test {

inline Polygon poly(std::initializer_list<Vec2d> pts) { return Polygon::from_points(std::vector<Vec2d>(pts)); }
inline Polygon rect(double x0, double y0, double x1, double y1) { return poly({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}); }

}  // namespace jig::test
