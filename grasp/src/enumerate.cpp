// Contact sampling on exact polygons and the 3-contact candidate enumeration
// (indexed with a CGAL kd-tree and per-finger bit rows for the support
// condition, and the brute-force reference). The one
// CGAL-kernel-heavy translation unit of jig::grasp.
#include "jig/grasp/enumerate.hpp"

#include <CGAL/Kd_tree.h>
#include <CGAL/Search_traits.h>
#include <CGAL/Convex_hull_traits_adapter_2.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/property_map.h>
#include <fmt/core.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <numbers>
#include <numeric>
#include <utility>

#if defined(__linux__)
#include <sys/mman.h>  // madvise (advise_huge_pages)
#endif

#include "closure_core.hpp"
#include "smoothing.hpp"
#include "jig/geometry/check.hpp"
#include "jig/core/assert.hpp"
#include "jig/core/error.hpp"
#include "jig/geometry/polygon.hpp"
#include "jig/geometry/predicates.hpp"
#include "jig/geometry/transform.hpp"

namespace jig::grasp {

static_assert(std::is_same_v<FT::ET, detail::Q>, "kernel exact type and closure rational must agree");

namespace {

// A hull vertex where the pair's hull turns by at least this [rad] gets a
// support sample of its own even when its edges have samples on the hull.
constexpr double kCornerTurn = 10.0 * std::numbers::pi / 180.0;

// Samples of one exact CCW polygon, with the exact point on the edge and the
// exact inward normal used by the closure tests.
struct ExactSamples {
  std::vector<ContactSample> samples;
  std::vector<Point> exact_points;
  std::vector<std::pair<detail::Q, detail::Q>> normals;  // inward, exact (any length)
};

void check_sampling(const SamplingOptions& o) {
  if (!(o.spacing >= kMinSampleSpacing) || !std::isfinite(o.spacing))
    throw InputError(fmt::format("sampling spacing {} mm: must be a finite number >= {} mm (kMinSampleSpacing)",
                                 o.spacing, kMinSampleSpacing));
  if (!(o.corner_angle >= 0) || !(o.corner_angle <= std::numbers::pi))
    throw InputError(fmt::format("sampling corner angle {} rad: must be in [0, pi]", o.corner_angle));
  if (!(o.smoothing_radius >= 0) || !(o.smoothing_radius <= kMaxSmoothingRadius))
    throw InputError(fmt::format("smoothing radius {} mm: must be in [0, {}] mm (kMaxSmoothingRadius)",
                                 o.smoothing_radius, kMaxSmoothingRadius));
}

// The exact edge vectors of X(src) straight in rationals: X's rotation
// (c, s) applied to src's edge vectors (the translation cancels). The same
// rationals as the transformed polygon's lazy edge vectors give, without
// evaluating its lazy vertices (a once-flag and a futex call per node).
struct EdgeVectors {
  const Polygon* src = nullptr;  // nullptr: use the lazy kernel (the code as it was)
  detail::Q c = 1, s = 0;
  static detail::Q coord(const FT& v) {
    const auto a = v.approx();
    return a.inf() == a.sup() ? detail::Q(a.inf()) : detail::Q(CGAL::exact(v));  // a double: exactly that
  }
  std::pair<detail::Q, detail::Q> at(std::size_t e) const {
    const Point& a = src->vertex(e);
    const Point& b = src->vertex(e + 1);
    const detail::Q dx = coord(b.x()) - coord(a.x()), dy = coord(b.y()) - coord(a.y());
    return {c * dx - s * dy, s * dx + c * dy};
  }
};

// `ev`: where the exact edge normals come from (see EdgeVectors).
ExactSamples sample_exact(const Polygon& poly, const SamplingOptions& o, const EdgeVectors& ev = {}) {
  check_sampling(o);
  const std::size_t m = poly.size();
  std::vector<double> len(m), start(m + 1, 0.0);
  std::vector<Vec2d> unit_in(m);
  for (std::size_t e = 0; e < m; ++e) {
    const Vec2d a = to_double(poly.vertex(e)), b = to_double(poly.vertex(e + 1));
    len[e] = (b - a).norm();
    start[e + 1] = start[e] + len[e];
    const Vector d = poly.vertex(e + 1) - poly.vertex(e);
    unit_in[e] = unit(to_double(Vector(-d.y(), d.x())));
  }
  const double perimeter = start[m];
  // (edge, local distance) positions; arc samples then midpoints, merged in order.
  std::vector<std::pair<std::size_t, double>> pos;
  if (!std::isfinite(perimeter) || perimeter / o.spacing > static_cast<double>(kMaxSamplesPerObject))
    throw InputError(fmt::format("sampling spacing {} mm gives {:.0f} samples on an outline of {} mm, more than {} "
                                 "(kMaxSamplesPerObject): use a larger spacing",
                                 o.spacing, perimeter / o.spacing, perimeter, kMaxSamplesPerObject));
  const auto n_arc = static_cast<std::size_t>(std::floor(perimeter / o.spacing));
  std::size_t e = 0;
  for (std::size_t k = 0; k <= n_arc; ++k) {
    const double s = static_cast<double>(k) * o.spacing;
    if (s >= perimeter) break;
    while (e + 1 < m && s >= start[e + 1]) ++e;
    const double u = s - start[e];
    if (u < kSpecLengthTolerance || len[e] - u < kSpecLengthTolerance) continue;
    pos.emplace_back(e, u);
  }
  if (o.edge_midpoints) {
    // The midpoint of an edge the arc samples do not represent (see
    // SamplingOptions::corner_angle): one at least `spacing` long, or one
    // whose normal turns by corner_angle or more from the last represented
    // edge before it. Arc-sampled edges are represented; edge m - 1 starts
    // the walk. So the count is bounded by perimeter / spacing plus total
    // turning / corner_angle, not by the vertex count (issue 20).
    std::vector<char> has_arc(m, 0);
    for (const auto& [edge, u] : pos) has_arc[edge] = 1;
    const double cos_corner = std::cos(o.corner_angle);
    Vec2d ref = unit_in[m - 1];
    for (std::size_t k = 0; k < m; ++k) {
      const bool turns = o.corner_angle <= 0 || ref.dot(unit_in[k]) < cos_corner;
      if (len[k] >= o.spacing || turns) {
        pos.emplace_back(k, len[k] / 2);
        ref = unit_in[k];
      } else if (has_arc[k]) {
        ref = unit_in[k];
      }
    }
  }
  std::sort(pos.begin(), pos.end());
  pos.erase(std::unique(pos.begin(), pos.end(),
                        [](const auto& x, const auto& y) { return x.first == y.first && std::abs(x.second - y.second) < 1e-9; }),
            pos.end());

  ExactSamples out;
  out.samples.reserve(pos.size());
  for (const auto& [edge, u] : pos) {
    ContactSample c;
    c.edge = edge;
    c.t = u / len[edge];
    c.arc = start[edge] + u;
    const Point& a = poly.vertex(edge);
    const Vector d = poly.vertex(edge + 1) - a;
    const Point q = a + d * FT(c.t);
    c.point = to_double(q);
    if (o.smoothing_radius > 0) {
      // Length-weighted mean of the unit edge normals within +-R of arc length.
      const Vec2d acc = detail::smoothed_normal_sum(start, unit_in, c.arc, o.smoothing_radius);
      c.normal_in = acc.norm() > 0 ? unit(acc) : unit_in[edge];
      out.normals.emplace_back(detail::Q(c.normal_in.x), detail::Q(c.normal_in.y));
    } else if (!ev.src) {
      c.normal_in = unit_in[edge];
      out.normals.emplace_back(CGAL::exact(-d.y()), CGAL::exact(d.x()));
    } else {
      c.normal_in = unit_in[edge];
      auto [dx, dy] = ev.at(edge);
      out.normals.emplace_back(-dy, std::move(dx));
    }
    out.samples.push_back(c);
    out.exact_points.push_back(q);
  }
  return out;
}

// ---- kd-tree over (px, py, nx, ny) ---------------------------------------
struct P4 {
  std::array<double, 4> c{};
  std::uint32_t id = 0;
  bool operator==(const P4& o) const { return c == o.c && id == o.id; }
};
struct P4Coords {
  using result_type = const double*;
  const double* operator()(const P4& p) const { return p.c.data(); }
  const double* operator()(const P4& p, int) const { return p.c.data() + 4; }
};
using Traits4 = CGAL::Search_traits<double, P4, const double*, P4Coords, CGAL::Dimension_tag<4>>;
using Tree4 = CGAL::Kd_tree<Traits4>;
// Closed axis-aligned box query (a FuzzyQueryItem for Kd_tree::search;
// CGAL's Fuzzy_iso_box needs traits with an Iso_box_d, which user point types lack).
struct Box4 {
  using Point_d = P4;
  using FT = double;
  using Dimension = CGAL::Dimension_tag<4>;
  std::array<double, 4> lo, hi;
  bool contains(const P4& p) const {
    for (int i = 0; i < 4; ++i)
      if (p.c[i] < lo[i] || p.c[i] > hi[i]) return false;
    return true;
  }
  bool inner_range_intersects(const CGAL::Kd_tree_rectangle<double, Dimension>& r) const {
    for (int i = 0; i < 4; ++i)
      if (hi[i] < r.min_coord(i) || lo[i] > r.max_coord(i)) return false;
    return true;
  }
  bool outer_range_contains(const CGAL::Kd_tree_rectangle<double, Dimension>& r) const {
    for (int i = 0; i < 4; ++i)
      if (hi[i] < r.max_coord(i) || lo[i] > r.min_coord(i)) return false;
    return true;
  }
};

// Bounding box of the unit directions at angles [c - h, c + h] (h < pi), scaled by r.
void arc_bbox(double c, double h, double r, double& xlo, double& xhi, double& ylo, double& yhi) {
  xlo = std::min(std::cos(c - h), std::cos(c + h)) * r;
  xhi = std::max(std::cos(c - h), std::cos(c + h)) * r;
  ylo = std::min(std::sin(c - h), std::sin(c + h)) * r;
  yhi = std::max(std::sin(c - h), std::sin(c + h)) * r;
  // Axis directions inside the arc extend the box.
  const double pi = std::numbers::pi;
  for (int k = 0; k < 4; ++k) {
    const double phi = k * pi / 2;
    double diff = std::remainder(phi - c, 2 * pi);
    if (std::abs(diff) <= h) {
      if (k == 0) xhi = r;
      if (k == 1) yhi = r;
      if (k == 2) xlo = -r;
      if (k == 3) ylo = -r;
    }
  }
}

}  // namespace

std::vector<ContactSample> sample_boundary(const std::vector<Vec2d>& polygon, const SamplingOptions& options) {
  check_sampling(options);
  return sample_exact(Polygon::from_points(polygon, "polygon"), options).samples;
}

struct GraspProblem::Impl {
  Scene scene;
  std::array<std::string, 2> ids;
  std::array<Pose2d, 2> poses;
  std::array<Polygon, 2> polys;
  std::array<Polygon, 2> src;     // the outlines as read (polys[o] = X[o](src[o]))
  std::array<Transform, 2> X;     // identity, T_rel
  std::array<ExactSamples, 2> ex;
  std::array<std::vector<detail::XContact>, 2> finger_x, support_x;
  std::array<std::vector<char>, 2> free, reach;
  std::array<std::vector<int>, 2> hull_edge;  // hull edge through a reachable sample, else -1
  std::vector<Vec2d> hull_in;                 // inward unit normal of hull edge k
  std::vector<double> hull_off;               // hull_in[k] . (a point of edge k)
  std::array<std::vector<std::vector<std::uint32_t>>, 2> by_hull_edge;  // reachable samples per hull edge
  double finger_r = 0;
  std::array<std::vector<Vec2d>, 2> centres;  // finger centres [mm]
  Vec2d centroid{0, 0};
  double torque_scale = 1.0;
  double lo2 = 0, hi2 = 0;  // squared opening bounds with tolerance
  Deadline deadline;        // GraspOptions::deadline

  bool opening(int o, std::size_t i, std::size_t j) const {
    const Vec2d d = centres[o][i] - centres[o][j];
    const double d2 = d.x * d.x + d.y * d.y;
    return d2 >= lo2 && d2 <= hi2;
  }
  bool pair_ok(int o, std::size_t i, std::size_t j) const {
    if (!opening(o, i, j)) return false;
    return detail::two_finger_closed(finger_x[o][i], finger_x[o][j]);
  }
  // Condition 5: both finger centres at least r - tol inside the support line
  // (the hull edge k), i.e. the fingers stay out of the support's half-plane.
  // (The test is per finger: candidates() tabulates finger_clear per finger.)
  bool finger_clear(int o, std::size_t i, int k) const {
    const double lim = finger_r - kSpecLengthTolerance;
    return hull_in[k].dot(centres[o][i]) - hull_off[k] >= lim;
  }
  bool clear_of_support(int o, std::size_t i, std::size_t j, int k) const {
    return finger_clear(o, i, k) && finger_clear(o, j, k);
  }
};

GraspProblem::GraspProblem(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
GraspProblem::GraspProblem(GraspProblem&&) noexcept = default;
GraspProblem& GraspProblem::operator=(GraspProblem&&) noexcept = default;
GraspProblem::~GraspProblem() = default;

namespace {

using Impl = GraspProblem::Impl;

// Step 1: the goal pair in its assembled state (a at identity, b at T_rel).
// Throws InputError for missing or equal ids, or an overlapping pair with
// goal.overlap = false.
void assemble_pair(Impl& m, const Scene& scene) {
  m.scene = scene;
  m.ids = {scene.goal.a, scene.goal.b};
  std::array<const Body*, 2> bodies{};
  for (int o = 0; o < 2; ++o) {
    for (const Body& b : scene.objects)
      if (b.id == m.ids[o]) bodies[o] = &b;
    if (!bodies[o])
      throw InputError(fmt::format("goal.{}: \"{}\" is not an object of the scene", o == 0 ? "a" : "b", m.ids[o]));
  }
  if (m.ids[0] == m.ids[1]) throw InputError(fmt::format("goal: a and b are the same object \"{}\"", m.ids[0]));
  const Pose2d rel = goal_relative(scene);
  m.poses = {Pose2d{}, rel};
  m.src = {Polygon::from_points(bodies[0]->polygon, m.ids[0]), Polygon::from_points(bodies[1]->polygon, m.ids[1])};
  m.X = {Transform(), Transform::from_pose(rel)};
  m.polys[0] = m.src[0];
  m.polys[1] = m.X[1].apply(m.src[1]);
  // The spec (section 5) counts areas within 1e-6 mm^2 as no overlap: a pair
  // written in doubles whose mating edges cross by rounding is still assembled.
  if (!scene.goal.overlap && interiors_overlap(m.polys[0], m.polys[1])) {
    const double area = CGAL::to_double(intersection_area(m.polys[0], m.polys[1]));
    if (area > kSpecAreaTolerance)
      throw InputError(fmt::format(
          "goal: \"{}\" and \"{}\" overlap by {:g} mm^2 once assembled (at relative [{:g}, {:g}, {:g}]) "
          "but goal.overlap is false: the pair cannot be assembled",
          m.ids[0], m.ids[1], area, rel.tx, rel.ty, rel.theta));
  }
}

// The convex hull of the assembled pair (CCW) and its vertices sorted by (x, y).
struct PairHull {
  std::vector<Point> hull;
  std::vector<std::size_t> by_xy;  // hull indices sorted by (x, y)
  std::vector<std::size_t> from;   // hull point k is vertex from[k] of a, or from[k] - |a| of b
};

// Step 2: the pair's convex hull, where a flat support face can touch it; its
// edges' support lines go to m.hull_in / m.hull_off.
PairHull pair_hull(Impl& m) {
  PairHull ph;
  std::vector<Point>& hull = ph.hull;
  std::vector<Point> all(m.polys[0].vertices());
  all.insert(all.end(), m.polys[1].vertices().begin(), m.polys[1].vertices().end());
  // On indices (CGAL's adapter: the same algorithm on the same points), so
  // that each hull point's polygon vertex is known (PairHull::from).
  std::vector<std::size_t> idx(all.size()), hull_idx;
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  const auto pmap = CGAL::make_property_map(std::as_const(all));
  using Adapter = CGAL::Convex_hull_traits_adapter_2<Kernel, std::remove_const_t<decltype(pmap)>>;
  CGAL::convex_hull_2(idx.begin(), idx.end(), std::back_inserter(hull_idx), Adapter(pmap));
  for (const std::size_t i : hull_idx) hull.push_back(all[i]);
  ph.from = std::move(hull_idx);
  // Hull indices sorted by (x, y): which polygon vertices are hull vertices.
  ph.by_xy.resize(hull.size());
  std::iota(ph.by_xy.begin(), ph.by_xy.end(), std::size_t{0});
  std::sort(ph.by_xy.begin(), ph.by_xy.end(),
            [&](std::size_t x, std::size_t y) { return CGAL::compare_xy(hull[x], hull[y]) == CGAL::SMALLER; });
  for (std::size_t k = 0; k < hull.size(); ++k) {
    const Vec2d h0 = to_double(hull[k]), h1 = to_double(hull[(k + 1) % hull.size()]);
    const Vec2d in = unit(Vec2d{-(h1 - h0).y, (h1 - h0).x});  // CCW hull: inside is on the left
    m.hull_in.push_back(in);
    m.hull_off.push_back(in.dot(h0));
  }
  return ph;
}

// Step 3: the area centroid (a and b's areas added) and the torque scale.
void centroid_and_scale(Impl& m) {
  double area = 0;
  Vec2d acc{0, 0};
  for (const Polygon& p : m.polys) {
    const auto v = p.to_doubles();
    for (std::size_t i = 0; i < v.size(); ++i) {
      const Vec2d a = v[i], b = v[(i + 1) % v.size()];
      const double cr = a.cross(b);
      area += cr / 2;
      acc = acc + (a + b) * (cr / 6);
    }
  }
  m.centroid = acc * (1.0 / area);
  m.torque_scale = 0;
  for (const Polygon& p : m.polys)
    for (const Vec2d v : p.to_doubles()) m.torque_scale = std::max(m.torque_scale, (v - m.centroid).norm());
  // Grasp quality divides torques by this scale (ferrari_canny's precondition):
  // outlines whose size does not survive doubles are bad input, said here.
  if (!(m.torque_scale > 0) || !std::isfinite(m.torque_scale) || !std::isfinite(m.centroid.x) ||
      !std::isfinite(m.centroid.y))
    throw InputError(fmt::format("the goal pair's outlines have no finite size in doubles (area {} mm^2, largest "
                                 "centroid-vertex distance {} mm): coordinates too large or degenerate",
                                 area, m.torque_scale));
}

// Step 4: the boundary samples of object o with their contacts, the
// finger-free test (condition 1, disk of radius r_eff) and hull reachability
// (condition 4: the sample lies on a hull edge).
void sample_object(Impl& m, int o, const GraspOptions& options, const PairHull& ph, const FT& r_eff,
                   std::array<DiskIndex, 2>& disks) {
  const Gripper& g = m.scene.gripper;
  const std::vector<Point>& hull = ph.hull;
  SamplingOptions so = options.sampling;
  if (options.samples_per_object > kMaxSamplesPerObject)
    throw InputError(fmt::format("samples per object {}: more than {} (kMaxSamplesPerObject)",
                                 options.samples_per_object, kMaxSamplesPerObject));
  if (options.samples_per_object > 0) {
    double per = 0;
    const auto v = m.polys[o].to_doubles();
    for (std::size_t i = 0; i < v.size(); ++i) per += (v[(i + 1) % v.size()] - v[i]).norm();
    so.spacing = per / options.samples_per_object;
  }
  EdgeVectors ev;
  if (!options.unindexed_free_test) {
    ev.src = &m.src[o];
    ev.c = CGAL::exact(m.X[o].cos()), ev.s = CGAL::exact(m.X[o].sin());
  }
  m.ex[o] = sample_exact(m.polys[o], so, ev);
  const auto& S = m.ex[o];
  const std::size_t n = S.samples.size();
  m.free[o].assign(n, 0);
  m.reach[o].assign(n, 0);
  m.hull_edge[o].assign(n, -1);
  m.by_hull_edge[o].assign(hull.size(), {});
  m.centres[o].resize(n);
  m.finger_x[o].reserve(n + m.polys[o].size());  // + hull vertex supports (no copies of the rationals on growth)
  m.support_x[o].reserve(n + m.polys[o].size());
  std::vector<Vec2d> hd(hull.size());
  double coord_max = 0;
  for (std::size_t k = 0; k < hull.size(); ++k) {
    hd[k] = to_double(hull[k]);
    coord_max = std::max({coord_max, std::abs(hd[k].x), std::abs(hd[k].y)});
  }
  // Hull edge of each polygon edge (-2: not yet known, -1: none). A sample q
  // strictly inside edge (a, b) lies on hull edge [h0, h1] iff a and b both
  // lie on its line: the pair is on one side of that line, so an edge meeting
  // it at an interior point lies on it, and the hull's extreme vertices h0,
  // h1 (no collinear ones) enclose every pair vertex on that line. So the
  // answer is one per polygon edge, and at most one hull edge has it.
  std::vector<int> edge_hull(m.polys[o].size(), -2);
  // Vertex v of this polygon on the line of hull edge k; an end point of the
  // edge itself needs no arithmetic (exactly collinear: the interval filter
  // could not say so, the exact evaluation would).
  const std::size_t base = o == 0 ? 0 : m.polys[0].size();
  const auto on_line = [&](std::size_t k, std::size_t v) {
    const std::size_t k1 = (k + 1) % hull.size(), g = base + v % m.polys[o].size();
    return ph.from[k] == g || ph.from[k1] == g || CGAL::collinear(hull[k], hull[k1], m.polys[o].vertex(v));
  };
  std::size_t polls = 0;
  for (std::size_t i = 0; i < n; ++i) {
    m.deadline.check_every(polls, 64);
    const ContactSample& c = S.samples[i];
    m.finger_x[o].push_back(detail::make_contact(c.point.x, c.point.y, S.normals[i].first, S.normals[i].second, g.friction));
    if (options.unindexed_free_test) {
      m.support_x[o].push_back(
          detail::make_contact(c.point.x, c.point.y, S.normals[i].first, S.normals[i].second, m.scene.support_friction));
    } else {  // the same contact but for its friction (no second conversion of the rationals)
      m.support_x[o].push_back(m.finger_x[o].back());
      m.support_x[o].back().mu = m.scene.support_friction;
    }
    m.centres[o][i] = c.point - c.normal_in * g.finger_radius;
    const Point centre = to_exact(m.centres[o][i]);
    if (options.unindexed_free_test) {
      // The test as it was before the grid: locate, then the distance to the boundary.
      auto overlaps = [&](const Polygon& p) {
        return locate(p, centre) == Side::inside || squared_distance_to_boundary(p, centre) < r_eff * r_eff;
      };
      m.free[o][i] = !overlaps(m.polys[0]) && !overlaps(m.polys[1]);
    } else {
      m.free[o][i] = !disks[0].overlaps(centre, r_eff) && !disks[1].overlaps(centre, r_eff);
    }
    const Point& q = S.exact_points[i];
    const Vec2d qd = c.point;
    const auto on_hull_edge = [&](std::size_t k) {
      m.reach[o][i] = 1;
      m.hull_edge[o][i] = static_cast<int>(k);
      m.by_hull_edge[o][k].push_back(static_cast<std::uint32_t>(i));
    };
    if (!options.unindexed_free_test && edge_hull[c.edge] != -2) {
      if (edge_hull[c.edge] >= 0) on_hull_edge(static_cast<std::size_t>(edge_hull[c.edge]));
      continue;
    }
    if (!options.unindexed_free_test) edge_hull[c.edge] = -1;
    for (std::size_t k = 0; k < hull.size(); ++k) {
      // Double filter: a point clearly off the hull edge's line cannot be on it
      // (the bound exceeds the rounding of the cross product by orders of
      // magnitude); the exact tests decide the rest.
      const Vec2d u = hd[(k + 1) % hull.size()] - hd[k], w = qd - hd[k];
      const double mag = std::abs(u.x) + std::abs(u.y) + std::abs(w.x) + std::abs(w.y) + coord_max;
      if (!options.unindexed_free_test && std::abs(u.cross(w)) > 1e-9 * mag * mag) continue;
      const Point& h0 = hull[k];
      const Point& h1 = hull[(k + 1) % hull.size()];
      if (options.unindexed_free_test) {  // the test as it was: on the sample point itself
        if (CGAL::collinear(h0, h1, q) && CGAL::collinear_are_ordered_along_line(h0, q, h1)) {
          on_hull_edge(k);
          break;
        }
      } else if (on_line(k, c.edge) && on_line(k, c.edge + 1)) {
        edge_hull[c.edge] = static_cast<int>(k);
        on_hull_edge(k);
        break;
      }
    }
  }
}

// Step 5: support-only samples at the object's vertices that are vertices of
// the pair's hull: a pair resting on a corner touches the support there, and
// the samples above never lie on a vertex. Only at a corner of the hull (it
// turns by kCornerTurn or more), or where neither adjacent edge has a
// sample on the hull: elsewhere resting on the vertex is nearly resting
// flush on an edge, and a densely sampled convex outline (every vertex on
// the hull) would multiply the candidates. Normal: the spec's vertex rule
// (normalised sum of the two edge normals); no finger there (free = 0);
// each has its own support line, perpendicular to that normal, for 5.
// Runs right after sample_object(m, o, ...).
void add_hull_vertex_supports(Impl& m, int o, const PairHull& ph) {
  const Gripper& g = m.scene.gripper;
  const std::vector<Point>& hull = ph.hull;
  const std::vector<std::size_t>& hull_by_xy = ph.by_xy;
  ExactSamples& X = m.ex[o];
  const std::size_t n = X.samples.size();  // the boundary samples
  const std::size_t nv = m.polys[o].size();
  std::vector<char> edge_on_hull(nv, 0);
  const std::size_t base = o == 0 ? 0 : m.polys[0].size();
  std::vector<int> hull_of(m.polys[0].size() + m.polys[1].size(), -1);  // vertex (index into a then b) -> hull point
  for (std::size_t k = 0; k < ph.from.size(); ++k) hull_of[ph.from[k]] = static_cast<int>(k);
  for (std::size_t i = 0; i < n; ++i)
    if (m.reach[o][i]) edge_on_hull[X.samples[i].edge] = 1;
  double arc = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    const Point& q = m.polys[o].vertex(v);
    const Vector dp = q - m.polys[o].vertex(v + nv - 1), dn = m.polys[o].vertex(v + 1) - q;
    const double arc_v = arc;
    arc += std::sqrt(CGAL::to_double(dn.squared_length()));
    std::size_t hk = 0;
    if (const int known = hull_of[base + v]; known >= 0) {
      hk = static_cast<std::size_t>(known);  // the hull point made from this vertex: equal, no arithmetic
    } else {  // a hull point equal to q made from another vertex (coincident vertices)
      const auto hv = std::lower_bound(hull_by_xy.begin(), hull_by_xy.end(), q, [&](std::size_t k, const Point& x) {
        return CGAL::compare_xy(hull[k], x) == CGAL::SMALLER;
      });
      if (hv == hull_by_xy.end() || hull[*hv] != q) continue;
      hk = *hv;
    }
    const Vec2d hin = to_double(hull[hk]) - to_double(hull[(hk + hull.size() - 1) % hull.size()]),
                hout = to_double(hull[(hk + 1) % hull.size()]) - to_double(hull[hk]);
    const double turn = std::atan2(hin.cross(hout), hin.dot(hout));  // the hull turns by this at q
    if (turn < kCornerTurn && (edge_on_hull[v] || edge_on_hull[(v + nv - 1) % nv])) continue;
    const Vec2d n_in = unit(unit(to_double(Vector(-dp.y(), dp.x()))) + unit(to_double(Vector(-dn.y(), dn.x()))));
    ContactSample c;
    c.point = to_double(q);
    c.normal_in = n_in;
    c.edge = v;
    c.t = 0;
    c.arc = arc_v;
    const auto i = static_cast<std::uint32_t>(X.samples.size());
    X.samples.push_back(c);
    X.normals.emplace_back(detail::Q(n_in.x), detail::Q(n_in.y));
    X.exact_points.push_back(q);
    m.finger_x[o].push_back(detail::make_contact(c.point.x, c.point.y, X.normals.back().first, X.normals.back().second, g.friction));
    m.support_x[o].push_back(detail::make_contact(c.point.x, c.point.y, X.normals.back().first, X.normals.back().second,
                                                  m.scene.support_friction));
    m.centres[o].push_back(c.point - n_in * g.finger_radius);
    m.free[o].push_back(0);
    m.reach[o].push_back(1);
    const int k = static_cast<int>(m.hull_in.size());
    m.hull_in.push_back(n_in);
    m.hull_off.push_back(n_in.dot(c.point));
    m.hull_edge[o].push_back(k);
    m.by_hull_edge[o].resize(static_cast<std::size_t>(k) + 1);
    m.by_hull_edge[o][static_cast<std::size_t>(k)].push_back(i);
  }
}

}  // namespace

GraspProblem GraspProblem::from_scene(const Scene& scene, const GraspOptions& options) {
  check_sampling(options.sampling);
  auto impl = std::make_unique<Impl>();
  Impl& m = *impl;
  m.deadline = options.deadline;
  m.deadline.check();
  assemble_pair(m, scene);
  const Gripper& g = scene.gripper;
  const double lo = std::max(0.0, g.min_opening - kSpecLengthTolerance), hi = g.max_opening + kSpecLengthTolerance;
  m.lo2 = lo * lo;
  m.hi2 = hi * hi;
  const FT r_eff = FT(std::max(0.0, g.finger_radius - kSpecLengthTolerance));
  m.deadline.check();
  const PairHull ph = pair_hull(m);
  m.deadline.check();
  m.finger_r = g.finger_radius;
  centroid_and_scale(m);
  // The finger-free test (disk against both outlines) through a grid of the
  // edges (same answers as disk_overlaps at any cell size). Cell: a quarter
  // of the finger's radius, so that a query visits the edges near the disk
  // rather than those of a few finger-sized cells (DiskIndex coarsens it for
  // a sparse outline: at most ~4 cells per edge).
  const double cell = std::max(g.finger_radius / 4, kMinSampleSpacing);
  std::array<DiskIndex, 2> disks{DiskIndex(m.polys[0], cell), DiskIndex(m.polys[1], cell)};
  for (int o = 0; o < 2; ++o) {
    sample_object(m, o, options, ph, r_eff, disks);
    m.deadline.check();
    if (options.hull_vertex_supports) add_hull_vertex_supports(m, o, ph);
    m.deadline.check();
  }
  return GraspProblem(std::move(impl));
}

const std::string& GraspProblem::object_id(int o) const { return impl_->ids.at(o); }
Pose2d GraspProblem::pose(int o) const { return impl_->poses.at(o); }
std::vector<Vec2d> GraspProblem::polygon(int o) const { return impl_->polys.at(o).to_doubles(); }
const std::vector<ContactSample>& GraspProblem::samples(int o) const { return impl_->ex.at(o).samples; }
bool GraspProblem::finger_free(int o, std::size_t i) const { return impl_->free.at(o).at(i); }
bool GraspProblem::support_reachable(int o, std::size_t i) const { return impl_->reach.at(o).at(i); }
bool GraspProblem::finger_pair_ok(int o, std::size_t i, std::size_t j) const {
  JIG_ASSERT(i < samples(o).size() && j < samples(o).size(), "finger_pair_ok: sample index");
  return impl_->pair_ok(o, i, j);
}
bool GraspProblem::fingers_clear_of_support(int held, std::size_t i, std::size_t j, std::size_t s) const {
  const int k = impl_->hull_edge.at(1 - held).at(s);
  JIG_ASSERT(k >= 0, "fingers_clear_of_support: sample is not support-reachable");
  return impl_->clear_of_support(held, i, j, k);
}
bool GraspProblem::opening_ok(int o, std::size_t i, std::size_t j) const {
  JIG_ASSERT(i < samples(o).size() && j < samples(o).size(), "opening_ok: sample index");
  return impl_->opening(o, i, j);
}
Vec2d GraspProblem::centroid() const { return impl_->centroid; }
double GraspProblem::torque_scale() const { return impl_->torque_scale; }
const Scene& GraspProblem::scene() const { return impl_->scene; }

namespace {
std::vector<std::pair<std::uint32_t, std::uint32_t>> indexed_pairs(const GraspProblem::Impl& m, int o) {
  const auto& S = m.ex[o].samples;
  std::vector<P4> pts;
  for (std::size_t i = 0; i < S.size(); ++i)
    if (m.free[o][i])
      pts.push_back(P4{{S[i].point.x, S[i].point.y, S[i].normal_in.x, S[i].normal_in.y}, static_cast<std::uint32_t>(i)});
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  if (pts.size() < 2) return pairs;
  Tree4 tree(pts.begin(), pts.end());
  tree.build();
  const Gripper& g = m.scene.gripper;
  const double alpha = std::atan(g.friction);
  // Margins make the box a superset of what the exact tests accept.
  constexpr double kPosMargin = 1e-6;  // [mm]
  constexpr double kDirMargin = 1e-9;  // unit-normal coordinates
  const double reach = g.max_opening + kSpecLengthTolerance + 2 * g.finger_radius + kPosMargin;
  std::vector<P4> found;
  std::size_t polls = 0;
  for (const P4& p : pts) {
    m.deadline.check_every(polls, 256);
    const double theta = std::atan2(p.c[3], p.c[2]);
    double xlo, xhi, ylo, yhi, nxlo, nxhi, nylo, nyhi;
    arc_bbox(theta, alpha, reach, xlo, xhi, ylo, yhi);
    xlo = std::min(xlo, 0.0), ylo = std::min(ylo, 0.0), xhi = std::max(xhi, 0.0), yhi = std::max(yhi, 0.0);
    arc_bbox(theta + std::numbers::pi, std::min(2 * alpha, std::numbers::pi), 1.0, nxlo, nxhi, nylo, nyhi);
    const Box4 box{{p.c[0] + xlo - kPosMargin, p.c[1] + ylo - kPosMargin, nxlo - kDirMargin, nylo - kDirMargin},
                   {p.c[0] + xhi + kPosMargin, p.c[1] + yhi + kPosMargin, nxhi + kDirMargin, nyhi + kDirMargin}};
    found.clear();
    tree.search(std::back_inserter(found), box);
    for (const P4& q : found) {
      if (q.id <= p.id) continue;
      if (m.pair_ok(o, p.id, q.id)) pairs.emplace_back(p.id, q.id);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}
}  // namespace

std::size_t GraspProblem::finger_pair_count(Role role) const {
  JIG_ASSERT(role == Role::fingers_on_a || role == Role::fingers_on_b, "finger_pair_count: role out of range");
  return indexed_pairs(*impl_, held_object(role)).size();
}

namespace {
// Outputs of at least this many bytes ask the kernel for transparent huge
// pages: a role's candidates can take hundreds of MB, written once, and at
// 4 KiB pages the page faults cost more than the writes (perf on
// bench_speed's BM_Enumerate: 27% of the time in the fault handler).
constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;  // x86-64 PMD huge page
constexpr std::size_t kHugePageMinOutput = 4 * kHugePageBytes;

// madvise(MADV_HUGEPAGE) on the huge-page-aligned part of [p, p + bytes):
// advisory only (no effect where THP is off or the call fails; the contents
// and the allocation are not changed). Linux-only; nothing elsewhere.
void advise_huge_pages([[maybe_unused]] void* p, [[maybe_unused]] std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (bytes < kHugePageMinOutput) return;
  const auto b = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t lo = (b + kHugePageBytes - 1) & ~(kHugePageBytes - 1);
  const std::uintptr_t hi = (b + bytes) & ~(kHugePageBytes - 1);
  if (hi > lo) (void)::madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
#endif
}
}  // namespace

std::vector<Triple> GraspProblem::candidates(Role role) const {
  JIG_ASSERT(role == Role::fingers_on_a || role == Role::fingers_on_b, "candidates: role out of range");
  const Impl& m = *impl_;
  const int h = held_object(role), s = supported_object(role);
  const auto pairs = indexed_pairs(m, h);
  if (pairs.empty()) return {};
  // Condition 5 is an AND of one test per finger (Impl::clear_of_support), so
  // each free finger sample gets a bit row over the supported object's
  // reachable samples (ascending index): bit q is finger_clear against q's
  // support line. A pair's candidates are then the set bits of the AND of
  // its two rows, in ascending q: the sorted order, with the same predicate.
  std::vector<std::uint32_t> reach;  // reachable support samples, ascending
  for (std::uint32_t q = 0; q < m.hull_edge[s].size(); ++q)
    if (m.hull_edge[s][q] >= 0) reach.push_back(q);
  if (reach.empty()) return {};
  constexpr std::size_t kBits = 64;
  const std::size_t words = (reach.size() + kBits - 1) / kBits;
  const std::size_t nh = m.ex[h].samples.size();
  const std::size_t ng = m.by_hull_edge[s].size();  // support lines (hull edges and hull-vertex lines)
  std::vector<std::uint64_t> rows(nh * words, 0);
  std::vector<char> clear(ng, 0);
  std::size_t polls = 0;
  for (std::size_t i = 0; i < nh; ++i) {
    if (!m.free[h][i]) continue;  // never in a pair
    m.deadline.check_every(polls, 64);
    for (std::size_t k = 0; k < ng; ++k)
      clear[k] = !m.by_hull_edge[s][k].empty() && m.finger_clear(h, i, static_cast<int>(k));
    std::uint64_t* row = rows.data() + i * words;
    for (std::size_t r = 0; r < reach.size(); ++r)
      if (clear[static_cast<std::size_t>(m.hull_edge[s][reach[r]])]) row[r / kBits] |= std::uint64_t{1} << (r % kBits);
  }
  // Two passes: the output size, then the output written once into reserved
  // memory (no reallocation copies).
  std::size_t total = 0;
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    m.deadline.check_every(polls, 4096);
    const std::uint64_t* ri = rows.data() + pairs[p].first * words;
    const std::uint64_t* rj = rows.data() + pairs[p].second * words;
    for (std::size_t w = 0; w < words; ++w) total += static_cast<std::size_t>(std::popcount(ri[w] & rj[w]));
  }
  std::vector<Triple> out;
  out.reserve(total);
  advise_huge_pages(out.data(), total * sizeof(Triple));
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    m.deadline.check_every(polls, 4096);
    const auto [i, j] = pairs[p];
    const std::uint64_t* ri = rows.data() + i * words;
    const std::uint64_t* rj = rows.data() + j * words;
    for (std::size_t w = 0; w < words; ++w) {
      const std::uint32_t* base = reach.data() + w * kBits;
      for (std::uint64_t bits = ri[w] & rj[w]; bits != 0; bits &= bits - 1)
        out.push_back(Triple{i, j, base[std::countr_zero(bits)]});
    }
  }
  return out;  // sorted: pairs sorted, bits in ascending q
}

std::vector<Triple> GraspProblem::candidates_brute(Role role, std::span<const std::uint32_t> supports) const {
  JIG_ASSERT(role == Role::fingers_on_a || role == Role::fingers_on_b, "candidates_brute: role out of range");
  const Impl& m = *impl_;
  const int h = held_object(role), s = supported_object(role);
  const auto nh = static_cast<std::uint32_t>(m.ex[h].samples.size());
  std::vector<std::uint32_t> all;
  if (supports.empty()) {
    for (std::uint32_t k = 0; k < m.ex[s].samples.size(); ++k) all.push_back(k);
    supports = all;
  }
  std::vector<Triple> out;
  for (const std::uint32_t k : supports) {
    m.deadline.check();
    JIG_ASSERT(k < m.ex[s].samples.size(), "candidates_brute: support index");
    for (std::uint32_t i = 0; i < nh; ++i)
      for (std::uint32_t j = i + 1; j < nh; ++j)
        if (m.free[h][i] && m.free[h][j] && m.pair_ok(h, i, j) && m.reach[s][k] &&
            m.clear_of_support(h, i, j, m.hull_edge[s][k]))
          out.push_back(Triple{i, j, k});
  }
  std::sort(out.begin(), out.end());
  return out;
}

Grasp3 GraspProblem::grasp(Role role, const Triple& t) const {
  const int h = held_object(role), s = supported_object(role);
  const auto& H = samples(h);
  const auto& S = samples(s);
  const auto& a = H.at(t.f1);
  const auto& b = H.at(t.f2);
  const auto& c = S.at(t.s);
  return Grasp3{{a.point, b.point, c.point}, {a.normal_in, b.normal_in, c.normal_in}};
}

std::array<PointContact, 3> GraspProblem::contacts(Role role, const Triple& t) const {
  const Grasp3 g = grasp(role, t);
  const auto& gr = impl_->scene.gripper;
  return {PointContact{g.p[0], g.n[0], gr.friction}, PointContact{g.p[1], g.n[1], gr.friction},
          PointContact{g.p[2], g.n[2], impl_->scene.support_friction}};
}

bool GraspProblem::force_closed(Role role, const Triple& t) const {
  const Impl& m = *impl_;
  const int h = held_object(role), s = supported_object(role);
  const detail::XContact& f1 = m.finger_x[h].at(t.f1);
  const detail::XContact& f2 = m.finger_x[h].at(t.f2);
  // Nguyen: closed fingers alone positively span the wrench space, so any third
  // contact keeps force closure (exact, and cheap: candidates always take this path).
  if (detail::two_finger_closed(f1, f2)) return true;
  return detail::force_closed({&f1, &f2, &m.support_x[s].at(t.s)});
}

double GraspProblem::epsilon(Role role, const Triple& t) const {
  return ferrari_canny(contacts(role, t), impl_->centroid, impl_->torque_scale);
}

GraspCounts count_grasps(const GraspProblem& problem, bool brute) {
  GraspCounts c;
  using clock = std::chrono::steady_clock;
  for (const Role role : kRoles) {
    const auto t0 = clock::now();
    const std::vector<Triple> cand = brute ? problem.candidates_brute(role) : problem.candidates(role);
    const auto t1 = clock::now();
    std::size_t closed = 0;
    for (const Triple& t : cand) closed += problem.force_closed(role, t);
    const auto t2 = clock::now();
    c.per_role[role_index(role)] = cand.size();
    c.closed_per_role[role_index(role)] = closed;
    c.candidates += cand.size();
    c.closed += closed;
    c.enumerate_ms += std::chrono::duration<double, std::milli>(t1 - t0).count();
    c.closure_ms += std::chrono::duration<double, std::milli>(t2 - t1).count();
  }
  return c;
}

}  // namespace jig::grasp
