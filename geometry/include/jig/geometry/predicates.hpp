#pragma once
// Exact predicates between polygons (and finger disks). Include from .cpp only.
// "Overlap" always means the open interiors intersect; touching boundaries
// do not overlap.
#include <cstdint>
#include <optional>
#include <vector>

#include "jig/core/tolerances.hpp"
#include "jig/geometry/polygon.hpp"

namespace jig {

// Interiors intersect. Indexed (box intersection of edges): about
// O((n+m) log(n+m) + k*(n+m)) for k boundary contacts.
bool interiors_overlap(const Polygon& p, const Polygon& q);
// Same answer by brute force over all edge pairs, O(n*m) (test reference).
bool interiors_overlap_brute(const Polygon& p, const Polygon& q);
// Same answer through CGAL Boolean set operations (independent reference,
// used by the checker).
bool interiors_overlap_boolean(const Polygon& p, const Polygon& q);
// Exact area of the intersection of the two polygons [mm^2] (Boolean ops).
FT intersection_area(const Polygon& p, const Polygon& q);
// Exact area of q covered by the region that p sweeps when translated from 0
// to v [mm^2]: the union of p, p + v and every edge's parallelogram, by
// Boolean ops (independent reference, used by the checker).
FT swept_intersection_area(const Polygon& p, const Vector& v, const Polygon& q);

// Boundaries meet and interiors are disjoint.
bool touches(const Polygon& p, const Polygon& q);
// Squared distance between the boundaries [mm^2] (0 when they meet or cross).
FT boundary_squared_distance(const Polygon& p, const Polygon& q);

enum class Side { inside, on_boundary, outside };
Side locate(const Polygon& p, const Point& x);       // exact
bool on_boundary(const Polygon& p, const Point& x);  // exact
// Squared distance from x to the boundary [mm^2].
FT squared_distance_to_boundary(const Polygon& p, const Point& x);

// Where a boundary point is: the edge it lies on, or a vertex (within
// `vertex_tol` [mm] of it, spec section 4).
struct BoundaryLocation {
  std::size_t edge = 0;       // edge index (from vertex `edge` to `edge+1`)
  bool at_vertex = false;     // then `vertex` is the vertex index
  std::size_t vertex = 0;
};
// The nearest boundary location of x (x is expected on, or within a tolerance
// of, the boundary).
BoundaryLocation nearest_boundary_location(const Polygon& p, Vec2d x, double vertex_tol = kSpecLengthTolerance);
// Unit outward normal at a boundary point (spec section 4 rule for vertices).
Vec2d outward_normal(const Polygon& p, Vec2d x);
// Exact, unnormalised outward normal of edge i (length = edge length).
Vector edge_outward_normal(const Polygon& p, std::size_t i);

// A disk of radius r [mm] at c overlaps the polygon's interior (distance from c
// to the polygon < r, or c inside).
// Interval-filtered: exact arithmetic only when the distance is too near r
// for the intervals to decide.
bool disk_overlaps(const Polygon& p, const Point& c, const FT& r);
// Same answer with the exact distance to every edge (test reference).
bool disk_overlaps_brute(const Polygon& p, const Point& c, const FT& r);
// disk_overlaps for many disks against one polygon: the edges in a uniform
// grid of cell `cell` [mm] (in doubles, from the exact coordinates' interval
// enclosures), each query visiting only the edges within reach of the disk
// (interval bounds, exact only near the threshold) and, when no edge is that
// near, the edges crossing a ray from the centre (exact orientation tests).
// Same answers as disk_overlaps. Holds scratch space: one per thread.
// Precondition: cell > 0 and finite (JIG_ASSERT); p outlives the index.
class DiskIndex {
 public:
  DiskIndex(const Polygon& p, double cell);
  bool overlaps(const Point& c, const FT& r);

 private:
  const Polygon* p_;
  double x0_ = 0, y0_ = 0, h_ = 1;
  long nx_ = 1, ny_ = 1;
  std::vector<std::uint32_t> start_, edges_;  // CSR: cell -> edge indices
  std::vector<double> vxlo_, vxhi_, vylo_, vyhi_;  // vertex interval enclosures
  std::vector<std::uint32_t> stamp_;
  std::vector<std::uint32_t> near_;
  std::uint32_t tick_ = 0;
  long cell_x(double x) const;
  long cell_y(double y) const;
};

// A disk of radius r moving from c0 to c1 (its swept capsule) overlaps the interior.
bool swept_disk_overlaps(const Polygon& p, const Point& c0, const Point& c1, const FT& r);
// The polygon translated along v (from 0 to v) sweeps over q's interior.
bool swept_polygon_overlaps(const Polygon& moving, const Vector& v, const Polygon& q);

}  // namespace jig
