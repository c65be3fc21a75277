#pragma once
// Geometry shared by the SVG and PNG renderers of a Canvas, so both draw the same shapes.
#include <algorithm>
#include <array>

#include "jig/core/types.hpp"

namespace jig::draw::detail {

// Arrow head: a triangle of this length and half-width per unit stroke width [px].
constexpr double kHeadLength = 4.0, kHeadHalfWidth = 2.0;
constexpr double kDash = 4.0, kGap = 3.0;  // dash pattern [px]

inline std::array<Vec2d, 3> arrow_head(Vec2d from, Vec2d to, double width) {
  const Vec2d d = to - from;
  const double len = d.norm();
  const Vec2d u = len > 0 ? d * (1.0 / len) : Vec2d{1, 0};
  const Vec2d n{-u.y, u.x};
  const double l = kHeadLength * std::max(1.0, width), w = kHeadHalfWidth * std::max(1.0, width);
  const Vec2d base = to - u * l;
  return {to, base + n * w, base - n * w};
}

}  // namespace jig::draw::detail
