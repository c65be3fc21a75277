#pragma once
// Internal to jig::pair: one object's outline prepared for matching (boundary
// samples with normals, straight pieces, an edge grid for "near the boundary"
// queries, row slabs for "inside"), and the scoring of a candidate pose of b
// against a on those samples. Doubles only: this is the filter that ranks
// candidate poses; the exact check of the chosen ones is in verify.cpp.
#include <cstddef>
#include <optional>
#include <vector>

#include "jig/core/types.hpp"

namespace jig::pair::detail {

// A boundary sample: point and outward unit normal [mm], the edge it lies on,
// the arc length it stands for [mm].
struct Sample {
  Vec2d p, n;
  std::size_t edge = 0;
  double weight = 0.0;
};

// A maximal run of nearly collinear edges: vertices first .. last (cyclic),
// from point p to point q (CCW), length [mm].
struct Piece {
  std::size_t first = 0, last = 0;
  Vec2d p, q;
  double length = 0.0;
};

// Uniform grid over the edges, each edge listed in every cell its bounding box
// grown by `reach` touches: all edges within `reach` of a point are in its cell.
// (A hand-written grid: the boost::geometry rtree would do, but the query here is
// one cell lookup on a few hundred edges, and it keeps this file free of Boost.)
struct EdgeGrid {
  double x0 = 0, y0 = 0, cell = 1, reach = 0;
  int nx = 0, ny = 0;
  std::vector<std::vector<std::size_t>> cells;
  std::vector<std::vector<std::size_t>> rows;  // edges whose y-range meets each row of cells (inside tests)
  const std::vector<std::size_t>* at(Vec2d x) const;  // nullptr outside the grid
};

struct Shape {
  std::vector<Vec2d> ring;         // CCW [mm]
  std::vector<Vec2d> normal;       // outward unit normal of edge i (ring[i] -> ring[i+1])
  std::vector<std::size_t> piece_of_edge;
  std::vector<Piece> pieces;
  std::vector<Sample> samples;     // in ring order
  std::vector<std::size_t> probe;  // a permutation of samples, spread along the ring (early exits)
  EdgeGrid grid;
  double area = 0, perimeter = 0;
  Vec2d centroid;
};

// Precondition: `ring` simple and CCW with >= 3 vertices; spacing, reach > 0.
Shape make_shape(const std::vector<Vec2d>& ring, double spacing, double merge_tolerance, double reach);

// Distance from x to the boundary [mm] and the nearest edge, if within the grid's reach.
struct Near {
  double distance = 0;
  std::size_t edge = 0;
};
std::optional<Near> near_boundary(const Shape& s, Vec2d x);
std::optional<Near> near_boundary_brute(const Shape& s, Vec2d x, double reach);  // test reference, O(n)
bool inside(const Shape& s, Vec2d x);  // strictly inside (crossing test over the edges of x's row)
bool inside_brute(const Shape& s, Vec2d x);  // the same over every edge (test reference)

// How b's samples, placed by X_ab (b's frame -> a's frame), meet a, and a's meet b.
struct Score {
  double contact = 0;      // [mm] b's boundary within tolerance of a's with opposed normals
  double penetration = 0;  // [mm] boundary of either inside the other beyond tolerance
  double weighted = 0;     // contact weighted by each piece's covered share, on both (see pair.hpp)
  double joints = 1;       // smoothness of the worst end of the contact in [0, 1] (1: outlines continue straight)
  bool complete = false;   // false when stopped early at `max_penetration`
};
struct ScoreParams {
  double tolerance = 0.25;       // [mm] (the grids' reach)
  double cos_opposed = 0.94;     // normals opposed when dot < -cos_opposed
  double max_penetration = 1e9;  // [mm] stop scoring beyond this
  bool details = false;          // compute `weighted` and `joints` (full pass)
};
Score score_pose(const Shape& a, const Shape& b, const Pose2d& X_ab, const ScoreParams& params);
// The same contact and penetration with brute-force queries (test reference).
Score score_pose_brute(const Shape& a, const Shape& b, const Pose2d& X_ab, const ScoreParams& params);

// Point-to-line ICP of b's contact samples onto a's boundary, damped (a single
// straight contact leaves the slide along it where it was). Returns the refined X_ab.
Pose2d refine_pose(const Shape& a, const Shape& b, const Pose2d& X_ab, const ScoreParams& params, int iterations = 8);

}  // namespace jig::pair::detail
