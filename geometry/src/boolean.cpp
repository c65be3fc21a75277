// Reference predicates through CGAL's regularized Boolean set operations.
// Slow to compile and run; independent of predicates.cpp (used by the plan
// checker and as a test reference).
#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <iterator>
#include <vector>

#include "jig/geometry/predicates.hpp"

namespace jig {

namespace {
using CgalPolygon = CGAL::Polygon_2<Kernel>;
using CgalPolygonWithHoles = CGAL::Polygon_with_holes_2<Kernel>;

CgalPolygon to_cgal(const Polygon& p) { return CgalPolygon(p.vertices().begin(), p.vertices().end()); }
}  // namespace

bool interiors_overlap_boolean(const Polygon& p, const Polygon& q) {
  // do_intersect on polygons decides whether the interiors intersect.
  return CGAL::do_intersect(to_cgal(p), to_cgal(q));
}

FT intersection_area(const Polygon& p, const Polygon& q) {
  std::vector<CgalPolygonWithHoles> parts;
  CGAL::intersection(to_cgal(p), to_cgal(q), std::back_inserter(parts));
  FT area = 0;
  for (const auto& part : parts) {
    area += part.outer_boundary().area();
    for (auto h = part.holes_begin(); h != part.holes_end(); ++h) area += h->area();  // holes are CW: negative
  }
  return area;
}

}  // namespace jig
