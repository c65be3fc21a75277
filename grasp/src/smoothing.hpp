#pragma once
// Normal smoothing over a closed boundary (internal to jig_grasp): the one
// definition used by contact sampling (enumerate.cpp, SamplingOptions::
// smoothing_radius) and by the noisy-contour measurement (labelling.cpp).
// No CGAL here.
#include <algorithm>
#include <cstddef>
#include <span>

#include "jig/core/types.hpp"

namespace jig::grasp::detail {

// Length-weighted sum of the unit edge normals of a closed ring over the arc
// [arc - R, arc + R], R = min(radius, perimeter / 2), wrapping around vertex 0.
// `start[k]`: arc length at vertex k [mm], start.size() = edges + 1, start.back()
// = perimeter; `unit_in[k]`: unit normal of edge k. The caller normalises the
// sum (and picks a fallback when it is zero). radius > 0 [mm].
inline Vec2d smoothed_normal_sum(std::span<const double> start, std::span<const Vec2d> unit_in, double arc,
                                 double radius) {
  const double perimeter = start.back();
  Vec2d acc{0, 0};
  const double R = std::min(radius, perimeter / 2);
  auto add_window = [&](double lo, double hi) {  // lo <= hi within [0, perimeter]
    for (std::size_t k = 0; k < unit_in.size(); ++k) {
      const double ov = std::min(hi, start[k + 1]) - std::max(lo, start[k]);
      if (ov > 0) acc = acc + unit_in[k] * ov;
    }
  };
  double lo = arc - R, hi = arc + R;
  if (lo < 0) {
    add_window(lo + perimeter, perimeter);
    lo = 0;
  }
  if (hi > perimeter) {
    add_window(0, hi - perimeter);
    hi = perimeter;
  }
  add_window(lo, hi);
  return acc;
}

}  // namespace jig::grasp::detail
