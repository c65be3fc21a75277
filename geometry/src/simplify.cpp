// Simplification with CGAL Polyline_simplification_2: it removes vertices from
// a constrained triangulation, so the result stays simple (no new crossings).
// Runs on the inexact-constructions kernel: simplification only drops input
// vertices (no new coordinates), and its cost is a distance in mm.
#include "jig/geometry/simplify.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_plus_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polyline_simplification_2/simplify.h>
#include <fmt/core.h>

#include "jig/core/error.hpp"
#include "jig/geometry/polygon.hpp"

namespace jig {

namespace {
namespace PS = CGAL::Polyline_simplification_2;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = PS::Vertex_base_2<K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
using CT = CGAL::Constrained_triangulation_plus_2<CDT>;
}  // namespace

std::vector<Vec2d> simplify_polygon(const std::vector<Vec2d>& ring, double tolerance) {
  if (!(tolerance >= 0) || !std::isfinite(tolerance))
    throw InputError(fmt::format("simplification tolerance must be a finite number >= 0, got {}", tolerance));
  const Polygon valid = Polygon::from_points(ring, "polygon to simplify");  // throws when not simple
  if (tolerance == 0 || valid.size() <= 3) return valid.to_doubles();
  CGAL::Polygon_2<K> poly;
  for (const Vec2d& p : valid.to_doubles()) poly.push_back(K::Point_2(p.x, p.y));
  const auto out = PS::simplify(poly, PS::Squared_distance_cost(), PS::Stop_above_cost_threshold(tolerance * tolerance));
  std::vector<Vec2d> result;
  result.reserve(out.size());
  for (const auto& p : out.container()) result.push_back({p.x(), p.y()});
  if (result.size() < 3) return valid.to_doubles();
  return Polygon::from_points(result, "simplified polygon").to_doubles();
}

}  // namespace jig
