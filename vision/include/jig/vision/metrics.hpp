#pragma once
// Agreement of an extracted polygon with the truth, both in mm.
#include <vector>

#include "jig/core/types.hpp"

namespace jig::vision {

// Intersection over union (Green's theorem on the boundary pieces, doubles).
// Precondition: both simple polygons; throws InvalidPolygon otherwise.
double polygon_iou(const std::vector<Vec2d>& a, const std::vector<Vec2d>& b);

// Symmetric Hausdorff distance between the two boundaries [mm], boundaries
// sampled every `step` mm (error <= step/2) against exact point-segment distances.
double boundary_hausdorff(const std::vector<Vec2d>& a, const std::vector<Vec2d>& b, double step = 0.02);

}  // namespace jig::vision
