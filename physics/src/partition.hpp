#pragma once
// Convex pieces of a simple polygon for Box2D (at most 8 vertices each).
#include <vector>

#include "jig/core/types.hpp"

namespace jig::physics {

// Pieces whose union is `ring` (CCW, simple, as stored by the scene reader)
// [mm]: CGAL's approximate convex partition (Hertel-Mehlhorn), each piece then
// fanned into convex polygons of at most `max_vertices` (>= 3). Vertices closer
// than `weld` mm are merged, vertices of a piece where its boundary turns by
// less than asin(straight_sine) dropped (Box2D's float hull fails on nearly
// collinear vertices; 1e-3: a vertex under 1 um off the chord of a 1 mm edge
// pair; a triangle with such a vertex is dropped), and pieces under
// `min_area` mm^2 dropped (slivers Box2D cannot take). Throws nothing; returns no pieces only for a sliver polygon.
std::vector<std::vector<Vec2d>> convex_pieces(const std::vector<Vec2d>& ring, int max_vertices = 8,
                                              double weld = 0.1, double min_area = 0.1, double straight_sine = 1e-3);

// Signed area of a ring [mm^2] (CCW positive).
double signed_area(const std::vector<Vec2d>& ring);

}  // namespace jig::physics
