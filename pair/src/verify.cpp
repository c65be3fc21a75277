#include "verify.hpp"

#include "jig/geometry/polygon.hpp"
#include "jig/geometry/predicates.hpp"

namespace jig::pair::detail {

double exact_overlap_area(const std::vector<Vec2d>& a, const std::vector<Vec2d>& b) {
  const Polygon pa = Polygon::from_points(a, "a");
  const Polygon pb = Polygon::from_points(b, "b placed by T_rel");
  // Boxes apart: no Boolean operation needed.
  if (!CGAL::do_overlap(pa.bbox(), pb.bbox())) return 0.0;
  return CGAL::to_double(intersection_area(pa, pb));
}

}  // namespace jig::pair::detail
