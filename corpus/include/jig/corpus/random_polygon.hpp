#pragma once
// Seeded generators of simple polygons, for tests and benchmarks. No CGAL.
#include <cstdint>
#include <random>
#include <vector>

#include "jig/core/types.hpp"

namespace jig {

struct StarPolygonOptions {
  Vec2d center{0, 0};    // [mm]
  double radius = 50;    // mean radius [mm]
  double jitter = 0.3;   // relative radial noise in [0, 1): r in radius*(1 -+ jitter)
  double grid = 0;       // > 0: snap vertices to this grid [mm] (makes degeneracies likely)
  bool smooth = false;   // low-frequency radial noise instead of per-vertex noise
};

// A simple polygon with n >= 3 vertices, star-shaped around `center` (CCW).
// With grid > 0, snapping may merge vertices: fewer than n may come back, and
// the result is re-drawn until it is simple.
std::vector<Vec2d> random_star_polygon(std::mt19937_64& rng, int n, const StarPolygonOptions& options = {});

}  // namespace jig
