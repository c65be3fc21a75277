#pragma once
// Cutting an outline into two mating parts (for generated assembly instances):
// a straight cut, a stepped cut and a peg-and-hole cut along a line. Exact CGAL
// Boolean set operations inside; doubles in, doubles out. No CGAL here.
#include <optional>
#include <string>
#include <vector>

#include "jig/core/types.hpp"

namespace jig {

enum class CutKind { straight, stepped, peg };
const char* to_string(CutKind kind);               // "straight", "stepped", "peg"
std::optional<CutKind> parse_cut_kind(const std::string& name);

// The cut line goes through `point` [mm] with unit-free direction angle `angle` [rad].
// stepped: the line jumps sideways by `step` [mm] at `point` (a Z-shaped cut).
// peg: a rectangular peg of `peg_width` x `peg_length` [mm], centred at `point`,
// grows from part `first` across the line into part `second` (a hole there).
struct CutOptions {
  CutKind kind = CutKind::straight;
  Vec2d point{0, 0};        // [mm]
  double angle = 0.0;       // [rad] direction of the cut line
  double step = 5.0;        // [mm] stepped
  double peg_width = 6.0;   // [mm] peg
  double peg_length = 8.0;  // [mm] peg
  double min_area_fraction = 0.1;  // each part at least this share of the outline's area
};

// Two simple CCW polygons [mm]: `first` on the left of the cut direction, `second` on
// the right; their interiors are disjoint and their union is the outline (up to the
// rounding of the new cut vertices to doubles).
struct CutParts {
  std::vector<Vec2d> first;
  std::vector<Vec2d> second;
};

// Cuts a simple polygon (either orientation). Returns nullopt when the cut does not
// give exactly two simple parts without holes (the line crosses the outline more
// than twice, the peg does not fit strictly inside, a part is too small).
// Throws InvalidPolygon when `outline` is not simple.
std::optional<CutParts> cut_outline(const std::vector<Vec2d>& outline, const CutOptions& options);

// Signed area [mm^2] (CCW positive); for tests and generators.
double signed_area(const std::vector<Vec2d>& ring);

}  // namespace jig
