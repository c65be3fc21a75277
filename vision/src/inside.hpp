#pragma once
// Even-odd point-in-polygon test on doubles, for the vision module's pixel and
// mm polygons (fast, and a point on the boundary may go either way; exact
// questions belong to jig::locate in geometry/).
#include <vector>

#include "jig/core/types.hpp"

namespace jig::vision::detail {

inline bool inside(const std::vector<Vec2d>& poly, Vec2d p) {
  bool in = false;
  for (std::size_t i = 0, n = poly.size(), j = n - 1; i < n; j = i++) {
    const Vec2d a = poly[i], b = poly[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
  }
  return in;
}

}  // namespace jig::vision::detail
