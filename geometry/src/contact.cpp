// translate_until_contact: exact first contact of a translating polygon.
//
// Along the ray, whether the interiors overlap can only change at an *event*:
// a time when a vertex of one polygon lies on an edge of the other. The events
// are collected exactly (vertex ray against edge), sorted, and the open
// intervals between them are probed in order at their midpoints; the first
// interval that overlaps starts at the contact time. The indexed version finds
// the vertex-edge pairs whose ray can meet by box intersection in a frame where
// the direction is the x axis (an affine map: ray parameters are preserved);
// the brute-force version tries every pair.
//
// To keep the indexed version output-sensitive on outlines whose rays cross
// many edges, an upper bound on the contact time comes first: each vertex's
// first edge along its ray (CGAL AABB tree, in doubles, z = 0) is re-checked
// exactly; a vertex that enters an edge's interior from outside proves overlap
// just after that time. Rays are then clipped at the bound.
#include "jig/geometry/contact.hpp"

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <optional>
#include <cmath>
#include <stdexcept>

#include "jig/core/assert.hpp"
#include "jig/geometry/predicates.hpp"

namespace jig {

namespace {

struct Event {
  FT t;
  ContactFeature feature;
};

// Times t >= 0 at which point v + t*d lies on segment [a, b] (one, or the two
// ends of a collinear overlap).
void ray_segment_times(const Point& v, const Vector& d, const Point& a, const Point& b, std::vector<FT>& out) {
  const Vector ab = b - a;
  const FT den = CGAL::determinant(d, ab);
  const Vector av = a - v;
  if (den != 0) {
    const FT t = CGAL::determinant(av, ab) / den;
    if (t < 0) return;
    const FT s = CGAL::determinant(av, d) / den;
    if (s < 0 || s > 1) return;
    out.push_back(t);
    return;
  }
  if (CGAL::determinant(av, d) != 0) return;  // parallel, not collinear
  const FT dd = d * d;
  for (const Point& x : {a, b}) {
    const FT t = ((x - v) * d) / dd;
    if (t >= 0) out.push_back(t);
  }
}

// Exact time at which v + t*d enters the interior of edge [a, b] of a CCW
// polygon from outside (crossing inside the edge, moving against its outward
// normal): overlap is certain just after it.
std::optional<FT> entering_time(const Point& v, const Vector& d, const Point& a, const Point& b) {
  const Vector ab = b - a;
  const FT den = CGAL::determinant(d, ab);  // = d . outward normal of [a, b]
  if (den >= 0) return std::nullopt;
  const Vector av = a - v;
  const FT t = CGAL::determinant(av, ab) / den;
  if (t < 0) return std::nullopt;
  const FT s = CGAL::determinant(av, d) / den;
  if (s <= 0 || s >= 1) return std::nullopt;
  return t;
}

namespace approx {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Segments = std::vector<K::Segment_3>;
using Primitive = CGAL::AABB_segment_primitive<K, Segments::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
}  // namespace approx

// Smallest entering time over the first few edges met by each vertex ray of
// `from` (direction `dir`) against `to`, or none.
void entering_bound(const Polygon& from, const Polygon& to, const Vector& dir, std::optional<FT>& bound) {
  // In the frame u = A p (A d = (|d|^2, 0)) the rays run along +x: CGAL's
  // ray-segment construction in doubles is reliable there (z = 0 throughout).
  const Vec2d dd = to_double(dir);
  auto map = [&](const Point& p) {
    const Vec2d q = to_double(p);
    return approx::K::Point_3(dd.x * q.x + dd.y * q.y, -dd.y * q.x + dd.x * q.y, 0);
  };
  approx::Segments segs;
  segs.reserve(to.size());
  for (std::size_t j = 0; j < to.size(); ++j) segs.emplace_back(map(to.vertex(j)), map(to.vertex(j + 1)));
  const approx::Tree tree(segs.begin(), segs.end());
  const approx::K::Vector_3 d3(1, 0, 0);
  constexpr int kTries = 3;  // edges examined per ray before giving up on it
  for (std::size_t i = 0; i < from.size(); ++i) {
    const approx::K::Ray_3 ray(map(from.vertex(i)), d3);
    std::vector<approx::Segments::const_iterator> skipped;
    for (int k = 0; k < kTries; ++k) {
      const auto hit = tree.first_intersected_primitive(
          ray, [&](approx::Segments::const_iterator id) { return std::find(skipped.begin(), skipped.end(), id) != skipped.end(); });
      if (!hit) break;
      const std::size_t j = static_cast<std::size_t>(*hit - segs.begin());
      const auto t = entering_time(from.vertex(i), dir, to.vertex(j), to.vertex(j + 1));
      if (t) {
        if (!bound || *t < *bound) bound = *t;
        break;
      }
      skipped.push_back(*hit);
    }
  }
}

using Box = CGAL::Box_intersection_d::Box_with_handle_d<double, 2, std::size_t, CGAL::Box_intersection_d::ID_EXPLICIT>;

// Candidate (vertex of `from`, edge of `to`) pairs whose rays v + t*dir, t >= 0,
// may meet the edge. In the frame u = A p with A d = (|d|^2, 0) the rays are
// horizontal; boxes are computed in doubles and widened by `eps` so that no
// pair is missed (the exact test decides).
template <class Visit>
void candidate_pairs(const Polygon& from, const Polygon& to, const Vector& dir, const std::optional<FT>& bound,
                     Visit&& visit) {
  const double dx = CGAL::to_double(dir.x()), dy = CGAL::to_double(dir.y());
  auto map = [&](const Point& p) {
    const double x = CGAL::to_double(p.x()), y = CGAL::to_double(p.y());
    return Vec2d{dx * x + dy * y, -dy * x + dx * y};
  };
  double scale = 1.0;
  std::vector<Vec2d> uf, ut;
  uf.reserve(from.size());
  ut.reserve(to.size());
  for (const Point& p : from.vertices()) uf.push_back(map(p));
  for (const Point& p : to.vertices()) ut.push_back(map(p));
  for (const Vec2d& u : uf) scale = std::max({scale, std::abs(u.x), std::abs(u.y)});
  for (const Vec2d& u : ut) scale = std::max({scale, std::abs(u.x), std::abs(u.y)});
  const double eps = 1e-9 * scale;
  double to_xmax = -std::numeric_limits<double>::infinity();
  for (const Vec2d& u : ut) to_xmax = std::max(to_xmax, u.x);
  // Length of a ray clipped at the bound, in the mapped frame (speed |d|^2).
  const double reach = bound ? CGAL::to_double(*bound) * (dx * dx + dy * dy) * (1 + 1e-9) + eps
                             : std::numeric_limits<double>::infinity();
  std::vector<Box> rays, edges;
  rays.reserve(from.size());
  for (std::size_t i = 0; i < uf.size(); ++i) {
    if (uf[i].x > to_xmax + eps) continue;  // the ray starts past the whole obstacle
    const double end = std::min(to_xmax, uf[i].x + reach) + eps;
    rays.emplace_back(CGAL::Bbox_2(uf[i].x - eps, uf[i].y - eps, end, uf[i].y + eps), i);
  }
  edges.reserve(to.size());
  for (std::size_t j = 0; j < ut.size(); ++j) {
    const Vec2d a = ut[j], b = ut[(j + 1) % ut.size()];
    edges.emplace_back(CGAL::Bbox_2(std::min(a.x, b.x) - eps, std::min(a.y, b.y) - eps, std::max(a.x, b.x) + eps,
                                    std::max(a.y, b.y) + eps),
                       j);
  }
  CGAL::box_intersection_d(rays.begin(), rays.end(), edges.begin(), edges.end(),
                           [&](const Box& r, const Box& e) { visit(r.handle(), e.handle()); });
}

template <bool Indexed>
void collect_events(const Polygon& m, const Polygon& o, std::size_t k, const Vector& d, const std::optional<FT>& bound,
                    std::vector<Event>& events) {
  std::vector<FT> ts;
  auto moving_vertex = [&](std::size_t i, std::size_t j) {
    ts.clear();
    ray_segment_times(m.vertex(i), d, o.vertex(j), o.vertex(j + 1), ts);
    for (const FT& t : ts) events.push_back({t, {k, true, i, j, m.vertex(i) + t * d}});
  };
  auto obstacle_vertex = [&](std::size_t j, std::size_t i) {
    ts.clear();
    ray_segment_times(o.vertex(j), -d, m.vertex(i), m.vertex(i + 1), ts);
    for (const FT& t : ts) events.push_back({t, {k, false, j, i, o.vertex(j)}});
  };
  if constexpr (Indexed) {
    candidate_pairs(m, o, d, bound, moving_vertex);
    candidate_pairs(o, m, -d, bound, obstacle_vertex);
  } else {
    for (std::size_t i = 0; i < m.size(); ++i)
      for (std::size_t j = 0; j < o.size(); ++j) {
        moving_vertex(i, j);
        obstacle_vertex(j, i);
      }
  }
}

template <bool Indexed>
bool overlap(const Polygon& p, const Polygon& q) {
  if constexpr (Indexed) return interiors_overlap(p, q);
  else return interiors_overlap_brute(p, q);
}

// Contact with one obstacle: status and time.
template <bool Indexed>
ContactResult contact_with(const Polygon& m, const Polygon& o, std::size_t k, const Vector& d) {
  ContactResult r;
  if (overlap<Indexed>(m, o)) {
    r.status = ContactStatus::overlap_at_start;
    r.obstacle = k;
    return r;
  }
  std::optional<FT> bound;
  if constexpr (Indexed) {
    entering_bound(m, o, d, bound);
    entering_bound(o, m, -d, bound);
  }
  std::vector<Event> events;
  collect_events<Indexed>(m, o, k, d, bound, events);
  std::vector<FT> times;
  times.reserve(events.size() + 1);
  times.push_back(FT(0));
  for (const Event& e : events)
    if (!bound || e.t <= *bound) times.push_back(e.t);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  std::optional<FT> hit;
  for (std::size_t i = 0; i < times.size() && !hit; ++i) {
    if (bound && times[i] == *bound) {
      hit = times[i];  // overlap is certain just after the bound
      break;
    }
    const FT probe = (i + 1 < times.size()) ? (times[i] + times[i + 1]) / 2 : times[i] + 1;
    if (overlap<Indexed>(m.translated(probe * d), o)) hit = times[i];
  }
  if (!hit) return r;  // free
  r.status = ContactStatus::contact;
  r.t = *hit;
  r.obstacle = k;
  for (const Event& e : events)
    if (e.t == *hit) r.features.push_back(e.feature);
  return r;
}

// Whether polygons in boxes mb (moving) and ob can never share interior
// points while mb translates along +-(dx, dy) (doubles of the direction): their
// projections on the direction's normal are apart by more than a rounding
// slack, so the moving polygon's sweep stays in a slab that misses ob.
bool slab_disjoint(const CGAL::Bbox_2& mb, const CGAL::Bbox_2& ob, double dx, double dy) {
  const double nx = -dy, ny = dx;
  const auto lo = [&](const CGAL::Bbox_2& b) { return std::min(nx * b.xmin(), nx * b.xmax()) + std::min(ny * b.ymin(), ny * b.ymax()); };
  const auto hi = [&](const CGAL::Bbox_2& b) { return std::max(nx * b.xmin(), nx * b.xmax()) + std::max(ny * b.ymin(), ny * b.ymax()); };
  const double m_lo = lo(mb), m_hi = hi(mb), o_lo = lo(ob), o_hi = hi(ob);
  const double slack = 1e-9 * (std::abs(m_lo) + std::abs(m_hi) + std::abs(o_lo) + std::abs(o_hi) + 1.0);
  return m_hi < o_lo - slack || o_hi < m_lo - slack;
}

template <bool Indexed>
ContactResult translate(const Polygon& moving, std::span<const Polygon> obstacles, const Vector& direction) {
  JIG_ASSERT(direction != CGAL::NULL_VECTOR, "translate_until_contact: zero direction");
  ContactResult best;
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    if constexpr (Indexed) {
      // An obstacle whose box the moving box never reaches cannot be hit: skip
      // it when it lies entirely behind the start (cheap half-plane test).
      const CGAL::Bbox_2 ob = obstacles[k].bbox();
      const double dx = CGAL::to_double(direction.x()), dy = CGAL::to_double(direction.y());
      const CGAL::Bbox_2 mb = moving.bbox();
      const double ob_max = std::max(dx * ob.xmin(), dx * ob.xmax()) + std::max(dy * ob.ymin(), dy * ob.ymax());
      const double mb_min = std::min(dx * mb.xmin(), dx * mb.xmax()) + std::min(dy * mb.ymin(), dy * mb.ymax());
      const double slack = 1e-9 * (std::abs(ob_max) + std::abs(mb_min) + 1.0);
      if (ob_max < mb_min - slack) continue;
      if (slab_disjoint(mb, ob, dx, dy)) continue;  // the sweep passes beside it
    }
    ContactResult r = contact_with<Indexed>(moving, obstacles[k], k, direction);
    if (r.status == ContactStatus::overlap_at_start) return r;
    if (r.status != ContactStatus::contact) continue;
    if (best.status != ContactStatus::contact || r.t < best.t) {
      best = std::move(r);
    } else if (r.t == best.t) {
      best.features.insert(best.features.end(), r.features.begin(), r.features.end());
    }
  }
  return best;
}

}  // namespace

ContactResult translate_until_contact(const Polygon& moving, std::span<const Polygon> obstacles,
                                      const Vector& direction) {
  return translate<true>(moving, obstacles, direction);
}

ContactResult translate_until_contact_brute(const Polygon& moving, std::span<const Polygon> obstacles,
                                            const Vector& direction) {
  return translate<false>(moving, obstacles, direction);
}

bool swept_polygon_overlaps(const Polygon& moving, const Vector& v, const Polygon& q) {
  if (v == CGAL::NULL_VECTOR) return interiors_overlap(moving, q);
  // The sweep over t in [0, 1] stays in the box hull of the moving box at both
  // ends: when that misses q's box (beyond a rounding slack), nothing overlaps.
  const CGAL::Bbox_2 mb = moving.bbox(), qb = q.bbox();
  const auto [vx_lo, vx_hi] = CGAL::to_interval(v.x());  // encloses v exactly (to_double may compute it exactly)
  const auto [vy_lo, vy_hi] = CGAL::to_interval(v.y());
  const double slack = 1e-9 * (std::abs(mb.xmin()) + std::abs(mb.xmax()) + std::abs(mb.ymin()) + std::abs(mb.ymax()) +
                               std::abs(vx_lo) + std::abs(vx_hi) + std::abs(vy_lo) + std::abs(vy_hi) + 1.0);
  const CGAL::Bbox_2 sweep(std::min(mb.xmin(), mb.xmin() + vx_lo) - slack, std::min(mb.ymin(), mb.ymin() + vy_lo) - slack,
                           std::max(mb.xmax(), mb.xmax() + vx_hi) + slack, std::max(mb.ymax(), mb.ymax() + vy_hi) + slack);
  if (!CGAL::do_overlap(sweep, qb)) return false;
  const ContactResult r = translate_until_contact(moving, std::span<const Polygon>(&q, 1), v);
  return r.status == ContactStatus::overlap_at_start || (r.status == ContactStatus::contact && r.t < 1);
}

}  // namespace jig
