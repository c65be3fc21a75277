// Exact predicates between polygons. Overlap = open interiors intersect.
//
// interiors_overlap: the boundaries are intersected edge against edge (CGAL
// box_intersection_d filters the pairs). A transversal crossing, or a shared
// collinear piece with both interiors on the same side, means overlap. Else the
// boundary of each polygon is cut at the points where it meets the other's into
// arcs; an arc lies wholly inside or wholly outside the other polygon (or on its
// boundary), so one point-location per arc decides.
#include "jig/geometry/predicates.hpp"

#include "jig/core/assert.hpp"

#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/Interval_nt.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace jig {

namespace {

using EdgeBox = CGAL::Box_intersection_d::Box_with_handle_d<double, 2, std::size_t, CGAL::Box_intersection_d::ID_EXPLICIT>;

std::vector<EdgeBox> edge_boxes(const Polygon& p) {
  std::vector<EdgeBox> boxes;
  boxes.reserve(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) boxes.emplace_back(p.edge(i).bbox(), i);
  return boxes;
}

// Points where polygon `p`'s edges meet the other boundary, per edge.
struct Splits {
  std::vector<std::vector<Point>> on_edge;
  bool any = false;
  explicit Splits(std::size_t n) : on_edge(n) {}
  void add(std::size_t e, const Point& x) {
    on_edge[e].push_back(x);
    any = true;
  }
};

// Outcome of intersecting edge i of p with edge j of q. Returns true when it
// proves that the interiors overlap; otherwise records the meeting points.
bool meet_edges(const Polygon& p, std::size_t i, const Polygon& q, std::size_t j, Splits& sp, Splits& sq) {
  const Segment a = p.edge(i), b = q.edge(j);
  const auto o1 = CGAL::orientation(a.source(), a.target(), b.source());
  const auto o2 = CGAL::orientation(a.source(), a.target(), b.target());
  if (o1 != CGAL::COLLINEAR && o1 == o2) return false;  // b strictly on one side
  const auto o3 = CGAL::orientation(b.source(), b.target(), a.source());
  const auto o4 = CGAL::orientation(b.source(), b.target(), a.target());
  if (o3 != CGAL::COLLINEAR && o3 == o4) return false;
  if (o1 != CGAL::COLLINEAR && o2 != CGAL::COLLINEAR && o3 != CGAL::COLLINEAR && o4 != CGAL::COLLINEAR)
    return true;  // proper transversal crossing
  if (o1 == CGAL::COLLINEAR && o2 == CGAL::COLLINEAR) {
    // Collinear edges: their common piece (if any) has both endpoints among the
    // four endpoints. Same direction => both interiors on the same (left) side.
    std::vector<Point> common;
    for (const Point& x : {b.source(), b.target()})
      if (a.has_on(x)) common.push_back(x);
    for (const Point& x : {a.source(), a.target()})
      if (b.has_on(x)) common.push_back(x);
    if (common.empty()) return false;
    const bool has_length = std::any_of(common.begin(), common.end(), [&](const Point& x) { return x != common[0]; });
    if (has_length && (a.to_vector() * b.to_vector()) > 0) return true;
    for (const Point& x : common) {
      sp.add(i, x);
      sq.add(j, x);
    }
    return false;
  }
  // Touching at a single point that is an endpoint of at least one edge.
  const auto x = CGAL::intersection(a, b);
  if (!x) return false;
  const Point* pt = boost::get<Point>(&*x);
  JIG_ASSERT(pt != nullptr, "nearest-edge search found no edge");
  sp.add(i, *pt);
  sq.add(j, *pt);
  return false;
}

// Does some arc of p's boundary (cut at the split points) lie inside q?
// The boundary is walked as a cyclic sequence of vertices and split points; an
// arc starts at each split point, and its first straight piece (to the next
// point of the sequence) decides where the whole arc lies.
bool some_arc_inside(const Polygon& p, Splits& sp, const Polygon& q) {
  const auto& qv = q.vertices();
  const std::size_t n = p.size();
  std::vector<Point> seq;
  std::vector<char> is_split;
  seq.reserve(n + 8);
  std::vector<char> vertex_split(n, 0);
  for (std::size_t e = 0; e < n; ++e)
    for (const Point& x : sp.on_edge[e]) {
      if (x == p.vertex(e)) vertex_split[e] = 1;
      if (x == p.vertex(e + 1)) vertex_split[(e + 1) % n] = 1;
    }
  for (std::size_t e = 0; e < n; ++e) {
    const Point s = p.vertex(e), t = p.vertex(e + 1);
    seq.push_back(s);
    is_split.push_back(vertex_split[e]);
    auto& pts = sp.on_edge[e];
    std::sort(pts.begin(), pts.end(), [&](const Point& u, const Point& w) {
      return CGAL::compare_distance_to_point(s, u, w) == CGAL::SMALLER;
    });
    pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
    for (const Point& x : pts) {
      if (x == s || x == t) continue;
      seq.push_back(x);
      is_split.push_back(1);
    }
  }
  for (std::size_t k = 0; k < seq.size(); ++k) {
    if (!is_split[k]) continue;
    const Point mid = CGAL::midpoint(seq[k], seq[(k + 1) % seq.size()]);
    if (CGAL::bounded_side_2(qv.begin(), qv.end(), mid, Kernel()) == CGAL::ON_BOUNDED_SIDE) return true;
  }
  return false;
}

template <class ForEachPair>
bool overlap_from_pairs(const Polygon& p, const Polygon& q, ForEachPair&& for_each_pair) {
  if (!CGAL::do_overlap(p.bbox(), q.bbox())) return false;
  Splits sp(p.size()), sq(q.size());
  bool crossing = false;
  for_each_pair([&](std::size_t i, std::size_t j) {
    if (!crossing && meet_edges(p, i, q, j, sp, sq)) crossing = true;
  });
  if (crossing) return true;
  if (!sp.any) {
    // Boundaries disjoint: overlap iff one contains the other.
    const auto& pv = p.vertices();
    const auto& qv = q.vertices();
    return CGAL::bounded_side_2(qv.begin(), qv.end(), pv[0], Kernel()) == CGAL::ON_BOUNDED_SIDE ||
           CGAL::bounded_side_2(pv.begin(), pv.end(), qv[0], Kernel()) == CGAL::ON_BOUNDED_SIDE;
  }
  return some_arc_inside(p, sp, q) || some_arc_inside(q, sq, p);
}

}  // namespace

bool interiors_overlap(const Polygon& p, const Polygon& q) {
  return overlap_from_pairs(p, q, [&](auto&& visit) {
    std::vector<EdgeBox> bp = edge_boxes(p), bq = edge_boxes(q);
    CGAL::box_intersection_d(bp.begin(), bp.end(), bq.begin(), bq.end(),
                             [&](const EdgeBox& a, const EdgeBox& b) { visit(a.handle(), b.handle()); });
  });
}

bool interiors_overlap_brute(const Polygon& p, const Polygon& q) {
  return overlap_from_pairs(p, q, [&](auto&& visit) {
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t j = 0; j < q.size(); ++j) visit(i, j);
  });
}

Side locate(const Polygon& p, const Point& x) {
  switch (CGAL::bounded_side_2(p.vertices().begin(), p.vertices().end(), x, Kernel())) {
    case CGAL::ON_BOUNDED_SIDE: return Side::inside;
    case CGAL::ON_BOUNDARY: return Side::on_boundary;
    default: return Side::outside;
  }
}

bool on_boundary(const Polygon& p, const Point& x) { return locate(p, x) == Side::on_boundary; }

namespace {

// Interval enclosures of the squared distance from x to each edge of p (lower
// bounds per edge) and the smallest upper bound over all edges.
struct DistanceBounds {
  std::vector<std::pair<double, std::size_t>> lower;  // (lower bound, edge)
  double best_lower = std::numeric_limits<double>::infinity();  // min over edges of the lower bounds
  double best_upper = std::numeric_limits<double>::infinity();  // min over edges of the upper bounds
};

// Bounds lo <= (squared distance from x to segment [a, b]) <= hi from
// interval coordinates. Precondition: FPU rounding towards +inf
// (Protect_FPU_rounding), as Interval_nt<false> needs.
void edge_distance_bounds(const CGAL::Interval_nt<false>& ax, const CGAL::Interval_nt<false>& ay,
                          const CGAL::Interval_nt<false>& bx, const CGAL::Interval_nt<false>& by,
                          const CGAL::Interval_nt<false>& xx, const CGAL::Interval_nt<false>& xy, double& lo,
                          double& hi) {
  using I = CGAL::Interval_nt<false>;
  const I ux = bx - ax, uy = by - ay;  // the edge a -> b
  const I wx = xx - ax, wy = xy - ay;  // a -> x
  const I vx = xx - bx, vy = xy - by;  // b -> x
  const I da = CGAL::square(wx) + CGAL::square(wy), db = CGAL::square(vx) + CGAL::square(vy);
  const I len2 = CGAL::square(ux) + CGAL::square(uy);
  const I t = ux * wx + uy * wy;  // projection of x on the edge's line, times len2
  const I line = CGAL::square(ux * wy - uy * wx) / len2;  // squared distance to the line
  // Always valid: at least the distance to the line, at most that to either end.
  lo = std::max(0.0, line.inf()), hi = std::min(da.sup(), db.sup());
  if (t.sup() <= 0) {  // nearest point: a, certainly
    lo = std::max(lo, da.inf()), hi = da.sup();
  } else if ((t - len2).inf() >= 0) {  // nearest point: b
    lo = std::max(lo, db.inf()), hi = db.sup();
  } else if (t.inf() >= 0 && (t - len2).sup() <= 0) {  // the projection, inside the edge
    hi = std::min(hi, line.sup());
  }
  // else undecided: the general bounds above.
}

// Interval filter (CGAL's Interval_nt, the arithmetic behind its filtered
// predicates): each edge's exact squared distance is enclosed in an interval
// computed from the lazy coordinates' own interval approximations with
// outward rounding, so the enclosure holds at any magnitude of the
// coordinates. The exact squared distance to the boundary lies in
// [best_lower, best_upper]. (A double computation with a fixed error margin
// was unsound here: its rounding error grows with the edge's coordinates,
// the margin did not.)
void distance_bounds(const Polygon& p, const Point& x, DistanceBounds& out) {
  using I = CGAL::Interval_nt<false>;
  out.lower.clear();
  out.best_lower = out.best_upper = std::numeric_limits<double>::infinity();
  out.lower.reserve(p.size());
  CGAL::Protect_FPU_rounding<true> rounding;  // Interval_nt<false> needs rounding towards +inf
  const auto& xa = x.approx();
  const I xx = xa.x(), xy = xa.y();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& aa = p.vertex(i).approx();
    const auto& ba = p.vertex(i + 1).approx();
    double lo, hi;
    edge_distance_bounds(aa.x(), aa.y(), ba.x(), ba.y(), xx, xy, lo, hi);
    out.lower.emplace_back(lo, i);
    out.best_lower = std::min(out.best_lower, lo);
    out.best_upper = std::min(out.best_upper, hi);
  }
}

// The exact minimum over the edges the bounds cannot exclude.
FT exact_from_bounds(const Polygon& p, const Point& x, const DistanceBounds& b) {
  FT best_exact = -1;
  for (const auto& [lo, i] : b.lower) {
    if (lo > b.best_upper) continue;  // provably farther than some edge
    const FT e = CGAL::squared_distance(x, p.edge(i));
    if (best_exact < 0 || e < best_exact) best_exact = e;
  }
  JIG_ASSERT(best_exact >= 0, "squared_distance_to_boundary: the interval filter pruned every edge");
  return best_exact;
}

}  // namespace

FT squared_distance_to_boundary(const Polygon& p, const Point& x) {
  // An edge whose lower bound exceeds the smallest upper bound over all edges
  // cannot be the nearest; the others are evaluated exactly.
  DistanceBounds b;
  distance_bounds(p, x, b);
  return exact_from_bounds(p, x, b);
}

FT boundary_squared_distance(const Polygon& p, const Polygon& q) {
  // Boundaries meet or cross => 0; else the minimum is attained at a vertex.
  std::vector<EdgeBox> bp = edge_boxes(p), bq = edge_boxes(q);
  bool meet = false;
  CGAL::box_intersection_d(bp.begin(), bp.end(), bq.begin(), bq.end(), [&](const EdgeBox& a, const EdgeBox& b) {
    if (!meet && CGAL::do_intersect(p.edge(a.handle()), q.edge(b.handle()))) meet = true;
  });
  if (meet) return 0;
  FT best = -1;
  for (const Point& v : p.vertices()) {
    const FT d = squared_distance_to_boundary(q, v);
    if (best < 0 || d < best) best = d;
  }
  for (const Point& v : q.vertices()) {
    const FT d = squared_distance_to_boundary(p, v);
    if (d < best) best = d;
  }
  return best;
}

bool touches(const Polygon& p, const Polygon& q) {
  return boundary_squared_distance(p, q) == 0 && !interiors_overlap(p, q);
}

BoundaryLocation nearest_boundary_location(const Polygon& p, Vec2d x, double vertex_tol) {
  BoundaryLocation loc;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2d a = to_double(p.vertex(i)), b = to_double(p.vertex(i + 1));
    const Vec2d ab = b - a;
    const double s = std::clamp((x - a).dot(ab) / ab.dot(ab), 0.0, 1.0);
    const double d = (x - (a + ab * s)).norm();
    if (d < best) {
      best = d;
      loc.edge = i;
    }
  }
  const Vec2d a = to_double(p.vertex(loc.edge)), b = to_double(p.vertex(loc.edge + 1));
  const double da = (x - a).norm(), db = (x - b).norm();
  if (da <= vertex_tol || db <= vertex_tol) {
    loc.at_vertex = true;
    loc.vertex = da <= db ? loc.edge : (loc.edge + 1) % p.size();
  }
  return loc;
}

Vector edge_outward_normal(const Polygon& p, std::size_t i) {
  const Vector d = p.vertex(i + 1) - p.vertex(i);
  return Vector(d.y(), -d.x());  // CCW polygon: interior on the left
}

Vec2d outward_normal(const Polygon& p, Vec2d x) {
  auto unit = [&](std::size_t i) {
    const Vec2d n = to_double(edge_outward_normal(p, i));
    return n * (1.0 / n.norm());
  };
  const BoundaryLocation loc = nearest_boundary_location(p, x);
  if (!loc.at_vertex) return unit(loc.edge);
  const std::size_t prev = (loc.vertex + p.size() - 1) % p.size();
  const Vec2d s = unit(prev) + unit(loc.vertex);
  const double len = s.norm();
  if (len == 0) return unit(loc.vertex);  // a zero-angle spike cannot occur in a simple polygon
  return s * (1.0 / len);
}

bool disk_overlaps(const Polygon& p, const Point& c, const FT& r) {
  if (locate(p, c) == Side::inside) return true;
  // Filtered: the exact squared distance lies in [best_lower, best_upper]
  // and r^2 in its interval; only when these intersect is the exact
  // comparison made (same answer as squared_distance_to_boundary < r^2).
  thread_local DistanceBounds b;  // reused: no allocation per call
  distance_bounds(p, c, b);
  const CGAL::Interval_nt<true> ri(r.approx().inf(), r.approx().sup());  // rounds safely by itself
  const CGAL::Interval_nt<true> r2 = CGAL::square(ri);
  if (b.best_upper < r2.inf()) return true;
  if (b.best_lower >= r2.sup()) return false;
  return exact_from_bounds(p, c, b) < r * r;
}

// ---- DiskIndex ----------------------------------------------------------

DiskIndex::DiskIndex(const Polygon& p, double cell) : p_(&p) {
  JIG_ASSERT(cell > 0 && std::isfinite(cell), "DiskIndex: cell must be > 0");
  const std::size_t n = p.size();
  vxlo_.resize(n), vxhi_.resize(n), vylo_.resize(n), vyhi_.resize(n);
  double xlo = std::numeric_limits<double>::infinity(), ylo = xlo, xhi = -xlo, yhi = -xlo;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& a = p.vertex(i).approx();
    vxlo_[i] = a.x().inf(), vxhi_[i] = a.x().sup(), vylo_[i] = a.y().inf(), vyhi_[i] = a.y().sup();
    xlo = std::min(xlo, vxlo_[i]), xhi = std::max(xhi, vxhi_[i]);
    ylo = std::min(ylo, vylo_[i]), yhi = std::max(yhi, vyhi_[i]);
  }
  // At most ~4 cells per edge: a coarser grid for a sparse outline.
  const double area = std::max(xhi - xlo, cell) * std::max(yhi - ylo, cell);
  h_ = std::max(cell, std::sqrt(area / (4.0 * static_cast<double>(n))));
  x0_ = xlo, y0_ = ylo;
  nx_ = std::max(1L, static_cast<long>(std::floor((xhi - xlo) / h_)) + 1);
  ny_ = std::max(1L, static_cast<long>(std::floor((yhi - ylo) / h_)) + 1);
  std::vector<std::uint32_t> count(static_cast<std::size_t>(nx_ * ny_) + 1, 0);
  auto for_cells = [&](std::size_t e, auto&& f) {
    const std::size_t j = (e + 1) % n;
    const long ix0 = cell_x(std::min(vxlo_[e], vxlo_[j])), ix1 = cell_x(std::max(vxhi_[e], vxhi_[j]));
    const long iy0 = cell_y(std::min(vylo_[e], vylo_[j])), iy1 = cell_y(std::max(vyhi_[e], vyhi_[j]));
    for (long iy = iy0; iy <= iy1; ++iy)
      for (long ix = ix0; ix <= ix1; ++ix) f(static_cast<std::size_t>(iy * nx_ + ix));
  };
  for (std::size_t e = 0; e < n; ++e) for_cells(e, [&](std::size_t k) { ++count[k + 1]; });
  for (std::size_t k = 1; k < count.size(); ++k) count[k] += count[k - 1];
  start_ = count;
  edges_.resize(start_.back());
  for (std::size_t e = 0; e < n; ++e)
    for_cells(e, [&](std::size_t k) { edges_[count[k]++] = static_cast<std::uint32_t>(e); });
  stamp_.assign(n, 0);
}

long DiskIndex::cell_x(double x) const {
  return std::clamp(static_cast<long>(std::floor((x - x0_) / h_)), 0L, nx_ - 1);
}
long DiskIndex::cell_y(double y) const {
  return std::clamp(static_cast<long>(std::floor((y - y0_) / h_)), 0L, ny_ - 1);
}

bool DiskIndex::overlaps(const Point& c, const FT& r) {
  using I = CGAL::Interval_nt<false>;
  const Polygon& p = *p_;
  const std::size_t n = p.size();
  const CGAL::Interval_nt<true> ri(r.approx().inf(), r.approx().sup());
  const CGAL::Interval_nt<true> r2 = CGAL::square(ri);
  if (!(r2.inf() > 0)) return disk_overlaps(p, c, r);  // r = 0 (or nearly): the plain test
  if (++tick_ == 0) {  // wrapped: clear the stamps
    std::fill(stamp_.begin(), stamp_.end(), 0);
    tick_ = 1;
  }
  const auto& ca = c.approx();
  // Edges whose boxes meet the square of half-side R around c: every other
  // edge is farther than r from c. The cell of a coordinate is monotone in
  // it (floor of rounded monotone operations), so an edge box meeting the
  // square has a cell in the square's cell range; the slack covers the
  // rounding of the square's own bounds.
  const double R = ri.sup();
  const auto slack = [&](double v) { return 1e-12 * (1 + std::abs(v) + R); };
  const double sx0 = ca.x().inf() - R, sx1 = ca.x().sup() + R, sy0 = ca.y().inf() - R, sy1 = ca.y().sup() + R;
  const long ix0 = cell_x(sx0 - slack(sx0)), ix1 = cell_x(sx1 + slack(sx1));
  const long iy0 = cell_y(sy0 - slack(sy0)), iy1 = cell_y(sy1 + slack(sy1));
  near_.clear();
  for (long iy = iy0; iy <= iy1; ++iy)
    for (long ix = ix0; ix <= ix1; ++ix) {
      const auto k = static_cast<std::size_t>(iy * nx_ + ix);
      for (std::uint32_t q = start_[k]; q < start_[k + 1]; ++q) {
        const std::uint32_t e = edges_[q];
        if (stamp_[e] == tick_) continue;
        stamp_[e] = tick_;
        near_.push_back(e);
      }
    }
  if (!near_.empty()) {
    thread_local DistanceBounds b;
    b.lower.clear();
    b.best_lower = b.best_upper = std::numeric_limits<double>::infinity();
    {
      CGAL::Protect_FPU_rounding<true> rounding;
      const I xx = ca.x(), xy = ca.y();
      for (const std::uint32_t e : near_) {
        const std::size_t j = (e + 1) % n;
        const I ax(vxlo_[e], vxhi_[e]), ay(vylo_[e], vyhi_[e]), bx(vxlo_[j], vxhi_[j]), by(vylo_[j], vyhi_[j]);
        double lo, hi;
        edge_distance_bounds(ax, ay, bx, by, xx, xy, lo, hi);
        b.lower.emplace_back(lo, e);
        b.best_lower = std::min(b.best_lower, lo);
        b.best_upper = std::min(b.best_upper, hi);
      }
    }
    if (b.best_upper < r2.inf()) return true;  // some edge nearer than r
    if (b.best_lower < r2.sup() && exact_from_bounds(p, c, b) < r * r) return true;
  }
  // No edge nearer than r (so c is off the boundary): overlap iff c is
  // inside. Crossings of the ray from c towards +x, counted over the edges
  // of c's cell rows from c's column on (half-open rule on y, exact tests).
  // A crossing edge spans c's y and reaches right of c, so (cells monotone
  // in the coordinates, vertex intervals enclosing the vertices) it is
  // registered in one of rows cell_y(c.y inf)..cell_y(c.y sup), at a column
  // >= cell_x(c.x inf).
  const long iy = cell_y(ca.y().inf());
  const long iy_hi = cell_y(ca.y().sup());
  const long ixc = cell_x(ca.x().inf());
  if (++tick_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    tick_ = 1;
  }
  bool inside = false;
  for (long row = iy; row <= iy_hi; ++row)
    for (long ix = ixc; ix < nx_; ++ix) {
      const auto k = static_cast<std::size_t>(row * nx_ + ix);
      for (std::uint32_t q = start_[k]; q < start_[k + 1]; ++q) {
        const std::uint32_t e = edges_[q];
        if (stamp_[e] == tick_) continue;
        stamp_[e] = tick_;
        const std::size_t j = (e + 1) % n;
        // The vertices' intervals decide most edges without exact arithmetic:
        // both ends on one side of c's line, or the edge wholly left of c.
        const double cyl = ca.y().inf(), cyh = ca.y().sup();
        if ((vylo_[e] > cyh && vylo_[j] > cyh) || (vyhi_[e] <= cyl && vyhi_[j] <= cyl)) continue;
        if (vxhi_[e] < ca.x().inf() && vxhi_[j] < ca.x().inf()) continue;
        const Point& a = p.vertex(e);
        const Point& bb = p.vertex(e + 1);
        const bool a_above = CGAL::compare_y(a, c) == CGAL::LARGER, b_above = CGAL::compare_y(bb, c) == CGAL::LARGER;
        if (a_above == b_above) continue;
        const auto o = CGAL::orientation(a, bb, c);
        if (b_above ? o == CGAL::LEFT_TURN : o == CGAL::RIGHT_TURN) inside = !inside;
      }
    }
  return inside;
}

bool disk_overlaps_brute(const Polygon& p, const Point& c, const FT& r) {
  if (locate(p, c) == Side::inside) return true;
  FT best = CGAL::squared_distance(c, p.edge(0));
  for (std::size_t i = 1; i < p.size(); ++i) best = std::min(best, CGAL::squared_distance(c, p.edge(i)));
  return best < r * r;
}

bool swept_disk_overlaps(const Polygon& p, const Point& c0, const Point& c1, const FT& r) {
  if (c0 == c1) return disk_overlaps(p, c0, r);
  if (locate(p, c0) == Side::inside) return true;
  const Segment path(c0, c1);
  const FT r2 = r * r;
  const CGAL::Bbox_2 pb = path.bbox();
  const double rd = CGAL::to_double(r) * (1 + 1e-9) + 1e-9;
  const CGAL::Bbox_2 grown(pb.xmin() - rd, pb.ymin() - rd, pb.xmax() + rd, pb.ymax() + rd);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Segment e = p.edge(i);
    if (!CGAL::do_overlap(grown, e.bbox())) continue;
    if (CGAL::squared_distance(path, e) < r2) return true;
  }
  return false;
}

}  // namespace jig
