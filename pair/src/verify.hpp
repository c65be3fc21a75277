#pragma once
// Internal to jig::pair: the exact check of a proposed mate (CGAL inside verify.cpp).
#include <vector>

#include "jig/core/types.hpp"

namespace jig::pair::detail {

// Exact area [mm^2] of a ∩ b, both simple rings [mm] (any orientation), rounded to
// double at the end. Throws InvalidPolygon when b (placed by doubles) is not simple.
double exact_overlap_area(const std::vector<Vec2d>& a, const std::vector<Vec2d>& b);

}  // namespace jig::pair::detail
