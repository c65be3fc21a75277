// Cutting an outline into two mating parts with exact Boolean set operations
// (CGAL regularized intersection/difference on the project's Epeck kernel).
#include "jig/corpus/cut.hpp"

#include "jig/core/enum_names.hpp"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <algorithm>
#include <cmath>
#include <iterator>

#include "jig/core/error.hpp"
#include "jig/geometry/polygon.hpp"

namespace jig {

namespace {
using CgalPolygon = CGAL::Polygon_2<Kernel>;
using CgalPolygonWithHoles = CGAL::Polygon_with_holes_2<Kernel>;

CgalPolygon to_cgal(const std::vector<Vec2d>& ring) {
  CgalPolygon p;
  for (Vec2d v : ring) p.push_back(to_exact(v));
  return p;
}

// The one hole-free piece of a Boolean result as a validated CCW double ring, or nullopt.
std::optional<std::vector<Vec2d>> single_piece(const std::vector<CgalPolygonWithHoles>& pieces) {
  if (pieces.size() != 1 || pieces[0].number_of_holes() != 0) return std::nullopt;
  std::vector<Vec2d> ring;
  for (auto it = pieces[0].outer_boundary().vertices_begin(); it != pieces[0].outer_boundary().vertices_end(); ++it) {
    const Vec2d v = to_double(*it);
    if (ring.empty() || !(ring.back() == v)) ring.push_back(v);
  }
  while (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
  try {
    return Polygon::from_points(ring, "cut part").to_doubles();  // rounding must keep it simple
  } catch (const InvalidPolygon&) {
    return std::nullopt;
  }
}

FT area_of(const std::vector<CgalPolygonWithHoles>& pieces) {
  FT a = 0;
  for (const auto& p : pieces) {
    a += p.outer_boundary().area();
    for (auto h = p.holes_begin(); h != p.holes_end(); ++h) a += h->area();
  }
  return a;
}
}  // namespace

namespace {
constexpr EnumNames<CutKind, 3> kCutNames{
    {{{CutKind::straight, "straight"}, {CutKind::stepped, "stepped"}, {CutKind::peg, "peg"}}}};
}  // namespace

const char* to_string(CutKind kind) { return kCutNames.name(kind); }
std::optional<CutKind> parse_cut_kind(const std::string& name) { return kCutNames.parse(name); }

double signed_area(const std::vector<Vec2d>& ring) {
  double a = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) a += ring[i].cross(ring[(i + 1) % ring.size()]);
  return 0.5 * a;
}

std::optional<CutParts> cut_outline(const std::vector<Vec2d>& outline, const CutOptions& o) {
  const Polygon poly = Polygon::from_points(outline, "outline");  // throws InvalidPolygon
  const std::vector<Vec2d> ccw = poly.to_doubles();
  const CgalPolygon P = to_cgal(ccw);
  const CGAL::Bbox_2 bb = poly.bbox();
  // Far enough that the cut region covers the outline wherever the line is.
  const double L = 4 * (std::hypot(bb.xmax() - bb.xmin(), bb.ymax() - bb.ymin()) +
                        std::abs(o.point.x - bb.xmin()) + std::abs(o.point.y - bb.ymin()) + 1.0);
  const Vec2d d{std::cos(o.angle), std::sin(o.angle)}, n{-d.y, d.x}, p = o.point;
  // The region on the left of the cut (CCW), including the peg for a peg cut.
  std::vector<Vec2d> left;
  if (o.kind == CutKind::stepped) {
    const Vec2d h = n * (0.5 * o.step);
    left = {p - d * L - h, p - h, p + h, p + d * L + h, p + d * L + n * L, p - d * L + n * L};
  } else {
    left = {p - d * L, p + d * L, p + d * L + n * L, p - d * L + n * L};
  }
  CgalPolygon R = to_cgal(left);
  if (o.kind == CutKind::peg) {
    if (!(o.peg_width > 0) || !(o.peg_length > 0)) return std::nullopt;
    const Vec2d w = d * (0.5 * o.peg_width), l = n * o.peg_length;
    // The peg and a margin around it must lie strictly inside the outline, so the
    // hole in the second part is a clean notch opening onto the cut line.
    const double m = 0.15 * std::min(o.peg_width, o.peg_length);
    const Vec2d wm = d * (0.5 * o.peg_width + m), nm = n * m;
    const CgalPolygon margin = to_cgal({p - wm + nm, p - wm - l - nm, p + wm - l - nm, p + wm + nm});
    std::vector<CgalPolygonWithHoles> inside;
    CGAL::intersection(P, margin, std::back_inserter(inside));
    if (area_of(inside) != margin.area()) return std::nullopt;
    const CgalPolygon peg = to_cgal({p - w + n * (0.5 * o.peg_length), p - w - l, p + w - l, p + w + n * (0.5 * o.peg_length)});
    CgalPolygonWithHoles joined;
    if (!CGAL::join(R, peg, joined) || joined.number_of_holes() != 0) return std::nullopt;
    R = joined.outer_boundary();
  }
  std::vector<CgalPolygonWithHoles> first, second;
  CGAL::intersection(P, R, std::back_inserter(first));
  CGAL::difference(P, R, std::back_inserter(second));
  const FT total = P.area();
  const FT min_area = total * FT(o.min_area_fraction);
  if (area_of(first) < min_area || area_of(second) < min_area) return std::nullopt;
  auto a = single_piece(first), b = single_piece(second);
  if (!a || !b) return std::nullopt;
  return CutParts{std::move(*a), std::move(*b)};
}

}  // namespace jig
