#pragma once
// Polygon simplification (CGAL Polyline_simplification_2), keeping the
// polygon simple. No CGAL in this header: doubles in, doubles out.
#include <vector>

#include "jig/core/types.hpp"

namespace jig {

// Removes vertices while the simplified boundary stays within `tolerance` [mm]
// of the original (Hausdorff-like, via squared distance cost) and simple.
// Precondition: `ring` is a simple polygon (either orientation), tolerance >= 0.
// Throws InvalidPolygon on a non-simple input.
std::vector<Vec2d> simplify_polygon(const std::vector<Vec2d>& ring, double tolerance);

}  // namespace jig
