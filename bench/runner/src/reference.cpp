// The exhaustive completeness reference (see reference.hpp). Written from the
// spec (planning-model.md sections 3-5), not from the planner: for each choice
// of supported object S and held object H, every pair orientation (each hull
// edge flush with each support edge, plus a uniform set), every position along
// every support edge (a slide into contact), every support contact, every
// closed 3-contact grasp, every insertion direction, then every 2-finger grasp
// and direction of S's support move. A plan it finds is confirmed by check_plan.
#include "jig/bench/reference.hpp"

#include <CGAL/convex_hull_2.h>
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>

#include "jig/geometry/check.hpp"
#include "jig/geometry/contact.hpp"
#include "jig/core/enum_names.hpp"
#include "jig/core/error.hpp"
#include "jig/core/tolerances.hpp"
#include "jig/geometry/predicates.hpp"
#include "jig/geometry/transform.hpp"

namespace jig::bench {

namespace {
constexpr EnumNames<ReferenceStatus, 3> kStatusNames{{{{ReferenceStatus::solvable, "solvable"},
                                                      {ReferenceStatus::unsolvable, "unsolvable"},
                                                      {ReferenceStatus::unknown, "unknown"}}}};
}  // namespace

const char* to_string(ReferenceStatus s) { return kStatusNames.name(s); }

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kPi = std::numbers::pi;
// Finger disks are tested with the radius shrunk by this margin [mm], well
// inside the checker's 1e-6 mm, so that touching is allowed and rounding of
// the written plan is not.
constexpr double kMargin = 1e-7;
// overlap = false: a slide may meet the partner this little before the goal
// (a goal written in doubles): kGrazeDepth (jig/core/tolerances.hpp); its
// swept area is then checked.


struct Sample {
  Vec2d p;      // on the boundary, the object's scene frame [mm]
  Vec2d n_out;  // unit outward normal (spec section 4)
};

// Contact samples at `spacing` along every edge (edge interiors: the vertex rule
// of the normal then never applies, so a finger on a corner is not sampled).
std::vector<Sample> boundary_samples(const Polygon& p, double spacing) {
  std::vector<Sample> out;
  const std::vector<Vec2d> v = p.to_doubles();
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Vec2d a = v[i], b = v[(i + 1) % v.size()];
    const double len = (b - a).norm();
    const int n = std::max(1, static_cast<int>(std::floor(len / spacing)));
    const Vec2d n_out = unit(to_double(edge_outward_normal(p, i)));
    for (int k = 0; k < n; ++k) out.push_back({a + (b - a) * ((k + 0.5) / n), n_out});
  }
  return out;
}

struct FingerPair {
  std::array<Vec2d, 2> p;  // contacts, scene frame [mm]
  std::array<Vec2d, 2> c;  // finger centres, scene frame [mm]
  std::array<Vec2d, 2> n;  // unit outward normals at p
};

// Every closed 2-finger grasp of polygon `o` (scene frame) on its samples whose
// opening fits and whose finger disks stay off `o` itself.
std::vector<FingerPair> closed_pairs(const Polygon& o, const std::vector<Sample>& smp, const Gripper& g) {
  const double r = g.finger_radius;
  std::vector<char> free(smp.size());
  for (std::size_t i = 0; i < smp.size(); ++i)
    free[i] = !disk_overlaps(o, to_exact(smp[i].p + smp[i].n_out * r), FT(r - kMargin));
  std::vector<FingerPair> out;
  for (std::size_t i = 0; i < smp.size(); ++i) {
    if (!free[i]) continue;
    for (std::size_t j = i + 1; j < smp.size(); ++j) {
      if (!free[j]) continue;
      const Vec2d ci = smp[i].p + smp[i].n_out * r, cj = smp[j].p + smp[j].n_out * r;
      const double open = (ci - cj).norm();
      if (open < g.min_opening || open > g.max_opening) continue;
      if (!antipodal_closed({smp[i].p, smp[i].n_out * -1.0, g.friction}, {smp[j].p, smp[j].n_out * -1.0, g.friction}))
        continue;
      out.push_back({{smp[i].p, smp[j].p}, {ci, cj}, {smp[i].n_out, smp[j].n_out}});
    }
  }
  return out;
}

Vec2d centroid(const Polygon& p) {
  Vec2d c{0, 0};
  const auto v = p.to_doubles();
  for (const Vec2d& x : v) c = c + x;
  return c * (1.0 / static_cast<double>(v.size()));
}

double diagonal(const Polygon& p) {
  const CGAL::Bbox_2 b = p.bbox();
  return std::hypot(b.xmax() - b.xmin(), b.ymax() - b.ymin());
}

struct Search {
  const Scene& scene;
  const ReferenceOptions& opt;
  Clock::time_point start;
  ReferenceResult result;
  std::vector<Polygon> fixed;         // table frame
  std::vector<Polygon> objects;       // scene poses (= table frame)
  std::vector<std::string> fixed_ids, object_ids;
  int ia = -1, ib = -1;               // goal objects
  int support = -1;                   // named support (index into fixed), or -1
  bool expired = false;

  bool out_of_time() {
    if (!expired && std::chrono::duration<double>(Clock::now() - start).count() > opt.time_limit_s) expired = true;
    return expired;
  }

  bool in_workspace(Vec2d x) const {
    if (!scene.workspace) return true;
    const double d = (x - scene.workspace->center).norm();
    return d >= scene.workspace->min_radius - kSpecLengthTolerance && d <= scene.workspace->max_radius + kSpecLengthTolerance;
  }

  // The bodies other than object `self` during a move: fixed bodies, then the
  // other objects as placed in `now` (polygons in the table frame).
  static std::vector<const Polygon*> others(const std::vector<Polygon>& fixed_polys, const std::vector<Polygon>& now,
                                            int self) {
    std::vector<const Polygon*> out;
    for (const Polygon& f : fixed_polys) out.push_back(&f);
    for (std::size_t i = 0; i < now.size(); ++i)
      if (static_cast<int>(i) != self) out.push_back(&now[i]);
    return out;
  }

  bool disk_clear(const std::vector<const Polygon*>& bodies, Vec2d c) const {
    const FT r(scene.gripper.finger_radius - kMargin);
    const double rd = scene.gripper.finger_radius;
    for (const Polygon* b : bodies) {
      const CGAL::Bbox_2 bb = b->bbox();  // (doubles) a disk clear of the box is clear of the body
      if (c.x + rd < bb.xmin() - kSpecLengthTolerance || c.x - rd > bb.xmax() + kSpecLengthTolerance ||
          c.y + rd < bb.ymin() - kSpecLengthTolerance || c.y - rd > bb.ymax() + kSpecLengthTolerance)
        continue;
      if (disk_overlaps(*b, to_exact(c), r)) return false;
    }
    return true;
  }

  struct Slide {
    Vec2d d;      // unit direction
    double L;     // [mm] distance
    Vector v;     // L * d, exactly
  };
  // A slide of a body to `to_poly` by v (pre = to_poly - v), the body's part of
  // rules 2-3 of spec section 5 against `bodies`: `exempt` may be swept over
  // (insert with overlap, or a grazing slide whose swept area is then bounded).
  bool body_slide_ok(const std::vector<const Polygon*>& bodies, const Polygon& to_poly, const Vector& v,
                     const Polygon* exempt, bool graze) {
    ++result.moves_tested;
    const Polygon pre = to_poly.translated(-v);
    for (const Polygon* b : bodies) {
      if (interiors_overlap(pre, *b)) return false;
      if (b == exempt) {
        if (graze && CGAL::to_double(swept_intersection_area(pre, v, *b)) > kSpecAreaTolerance / 10) return false;
        continue;
      }
      if (swept_polygon_overlaps(pre, v, *b)) return false;
    }
    return true;
  }
  // The fingers' part of rules 2-3: disks at pre and along the slide (never exempt).
  bool fingers_slide_ok(const std::vector<const Polygon*>& bodies, const std::array<Point, 2>& c_to, const Vector& v) const {
    const FT r(scene.gripper.finger_radius - kMargin);
    for (const Polygon* b : bodies)
      for (int f = 0; f < 2; ++f)
        if (disk_overlaps(*b, c_to[f] - v, r) || swept_disk_overlaps(*b, c_to[f] - v, c_to[f], r)) return false;
    return true;
  }

  Move make_move(const std::string& id, MoveRole role, const FingerPair& fp, const Transform& X_to, Vec2d d, double L,
                 const PlanContact& contact) const {
    Move m;
    m.object = id;
    m.role = role;
    m.fingers = fp.p;
    m.from = Pose2d{0, 0, 0};
    m.to = X_to.to_pose();
    m.direction = d;
    m.distance = L;
    m.pre = {m.to.tx - L * d.x, m.to.ty - L * d.y, m.to.theta};
    m.contact = contact;
    return m;
  }

  // Slide directions: the natural ones first, then a uniform set.
  std::vector<Vec2d> directions(std::initializer_list<Vec2d> natural) const {
    std::vector<Vec2d> out;
    for (Vec2d d : natural)
      if (d.norm() > 1e-9) out.push_back(unit(d));
    for (int k = 0; k < opt.directions; ++k) out.push_back({std::cos(2 * kPi * k / opt.directions), std::sin(2 * kPi * k / opt.directions)});
    return out;
  }

  // What one role choice (S supported, H held) fixes before any placement.
  struct Role {
    int si = -1, hi = -1;                  // indices into `objects`
    const std::vector<FingerPair>* s_pairs = nullptr;
    const std::vector<FingerPair>* h_pairs = nullptr;
    Transform R_H;                         // H's scene frame -> pair frame (= S's scene frame)
    std::vector<char> s_pick_ok;           // S's grasp free at pick (rules 1, 5)
    std::vector<char> h_static_ok;         // H's grasp off S at the goal, free of the still bodies at pick
    // Closing H grasps per support contact in the pair frame (positions along
    // an edge only translate the pair: the same contact recurs).
    std::map<std::array<long long, 4>, std::vector<std::size_t>> closing;
  };

  std::optional<Plan> run();
  // The pair placed by X (S touching fixed bodies at `rs`'s features, after a
  // slide along -n_e): a checked plan with this placement, if any.
  std::optional<Plan> at_placement(Role& role, const Transform& X, const ContactResult& rs, Vec2d n_e);
};

std::optional<Plan> Search::run() {
  const Gripper& g = scene.gripper;
  const Transform rel = Transform::from_pose(goal_relative(scene));
  // Closed 2-finger grasps of each goal object (scene frame), and whether each
  // is free of the other bodies at pick in the initial scene.
  std::array<std::vector<FingerPair>, 2> pairs;
  const std::array<int, 2> goal_idx{ia, ib};
  for (int k = 0; k < 2; ++k)
    pairs[k] = closed_pairs(objects[goal_idx[k]], boundary_samples(objects[goal_idx[k]], opt.spacing), g);

  for (int role = 0; role < 2; ++role) {
    // role 0: S = a is supported, H = b held; role 1: S = b, H = a.
    Role rd;
    rd.si = goal_idx[role], rd.hi = goal_idx[1 - role];
    rd.s_pairs = &pairs[role], rd.h_pairs = &pairs[1 - role];
    if (rd.s_pairs->empty() || rd.h_pairs->empty()) continue;
    rd.R_H = role == 0 ? rel : rel.inverse();
    const int si = rd.si, hi = rd.hi;
    const Polygon& P_S = objects[si];
    const Polygon P_H = rd.R_H.apply(objects[hi]);
    // The pair's convex hull (pair frame): flush orientations.
    std::vector<Point> all(P_S.vertices());
    all.insert(all.end(), P_H.vertices().begin(), P_H.vertices().end());
    std::vector<Point> hull;
    CGAL::convex_hull_2(all.begin(), all.end(), std::back_inserter(hull));
    // Pick-time finger disks of S in the initial scene (rule 1, support move).
    const std::vector<const Polygon*> s_pick_others = others(fixed, objects, si);
    for (const FingerPair& sp : *rd.s_pairs)
      rd.s_pick_ok.push_back(disk_clear(s_pick_others, sp.c[0]) && disk_clear(s_pick_others, sp.c[1]) &&
                             in_workspace((sp.p[0] + sp.p[1]) * 0.5));
    // H's fingers at the goal must stay off S: fixed in the pair frame. H's pick
    // disks against the bodies that stay put (fixed and other objects).
    std::vector<const Polygon*> h_static_others;
    for (const Polygon& f : fixed) h_static_others.push_back(&f);
    for (std::size_t j = 0; j < objects.size(); ++j)
      if (static_cast<int>(j) != si && static_cast<int>(j) != hi) h_static_others.push_back(&objects[j]);
    for (const FingerPair& hp : *rd.h_pairs)
      rd.h_static_ok.push_back(disk_clear({&P_S}, to_double(rd.R_H.apply(to_exact(hp.c[0])))) &&
                               disk_clear({&P_S}, to_double(rd.R_H.apply(to_exact(hp.c[1])))) &&
                               disk_clear(h_static_others, hp.c[0]) && disk_clear(h_static_others, hp.c[1]) &&
                               in_workspace((hp.p[0] + hp.p[1]) * 0.5));
    if (std::count(rd.h_static_ok.begin(), rd.h_static_ok.end(), 1) == 0) continue;

    for (std::size_t fi = 0; fi < fixed.size(); ++fi) {
      if (support >= 0 && static_cast<int>(fi) != support) continue;
      const Polygon& F = fixed[fi];
      for (std::size_t e = 0; e < F.size(); ++e) {
        const Vec2d e0 = to_double(F.vertex(e)), e1 = to_double(F.vertex(e + 1));
        const Vec2d t_e = unit(e1 - e0), n_e = unit(to_double(edge_outward_normal(F, e)));
        std::vector<double> thetas;
        for (std::size_t k = 0; k < hull.size(); ++k) {
          const Vec2d h0 = to_double(hull[k]), h1 = to_double(hull[(k + 1) % hull.size()]);
          const Vec2d m{(h1 - h0).y, -(h1 - h0).x};  // outward (CCW hull)
          thetas.push_back(std::atan2(-n_e.y, -n_e.x) - std::atan2(m.y, m.x));
        }
        // Each hull vertex resting on the edge, its normal (bisector of the two
        // hull edges' normals, the spec's vertex rule) against the support's.
        for (std::size_t k = 0; k < hull.size(); ++k) {
          const Vec2d hp = to_double(hull[(k + hull.size() - 1) % hull.size()]), h0 = to_double(hull[k]),
                      h1 = to_double(hull[(k + 1) % hull.size()]);
          const Vec2d m = unit(Vec2d{(h0 - hp).y, -(h0 - hp).x}) + unit(Vec2d{(h1 - h0).y, -(h1 - h0).x});
          thetas.push_back(std::atan2(-n_e.y, -n_e.x) - std::atan2(m.y, m.x));
        }
        for (int k = 0; k < opt.angle_steps; ++k) thetas.push_back(2 * kPi * k / opt.angle_steps);
        for (const double theta : thetas) {
          const Transform Rt = Transform::from_pose({0, 0, theta});
          const Polygon S_t = Rt.apply(P_S), H_t = Rt.apply(P_H);
          double lo_t = 1e300, hi_t = -1e300, lo_n = 1e300;
          for (const Polygon* q : {&S_t, &H_t})
            for (const Vec2d x : q->to_doubles()) {
              lo_t = std::min(lo_t, t_e.dot(x)), hi_t = std::max(hi_t, t_e.dot(x)), lo_n = std::min(lo_n, n_e.dot(x));
            }
          const double from = t_e.dot(e0) - hi_t, to = t_e.dot(e1) - lo_t;
          const int steps = std::max(1, static_cast<int>(std::ceil((to - from) / opt.position_step)));
          for (int k = 0; k <= steps; ++k) {
            if (out_of_time()) return std::nullopt;
            const double o = from + (to - from) * k / steps;
            const Vec2d shift = t_e * o + n_e * (n_e.dot(e0) - lo_n + 1.0);
            const Vector sh(shift.x, shift.y), down(-n_e.x, -n_e.y);
            const Polygon S0 = S_t.translated(sh), H0 = H_t.translated(sh);
            const ContactResult rs = translate_until_contact(S0, fixed, down);
            const ContactResult rh = translate_until_contact(H0, fixed, down);
            if (rs.status != ContactStatus::contact || rh.status == ContactStatus::overlap_at_start) continue;
            if (rh.status == ContactStatus::contact && rh.t < rs.t) continue;  // H lands first: S does not touch
            const Transform X = Transform::translation(sh + rs.t * down).compose(Rt);
            if (auto plan = at_placement(rd, X, rs, n_e)) return plan;
            if (expired) return std::nullopt;
          }
        }
      }
    }
  }
  return std::nullopt;
}

std::optional<Plan> Search::at_placement(Role& role, const Transform& X, const ContactResult& rs, Vec2d n_e) {
  const Gripper& g = scene.gripper;
  const int si = role.si, hi = role.hi;
  const std::vector<FingerPair>& s_pairs = *role.s_pairs;
  const std::vector<FingerPair>& h_pairs = *role.h_pairs;
  const Transform& R_H = role.R_H;
  const std::vector<char>& s_pick_ok = role.s_pick_ok;
  const std::vector<char>& h_static_ok = role.h_static_ok;
  auto& closing_cache = role.closing;
  const Transform X_S = X, X_H = X.compose(R_H);
  const Polygon S_X = X_S.apply(objects[si]), H_X = X_H.apply(objects[hi]);
  // No clear moves here: the assembled pair must not cover another object.
  bool covered = false;
  for (std::size_t j = 0; j < objects.size() && !covered; ++j)
    if (static_cast<int>(j) != si && static_cast<int>(j) != hi)
      covered = interiors_overlap(objects[j], S_X) || interiors_overlap(objects[j], H_X);
  if (covered) return std::nullopt;
  // Support contacts: S's contact points with a support, and midpoints of flush contacts.
  std::vector<std::pair<Point, std::size_t>> contacts;  // point, fixed index
  for (const ContactFeature& cf : rs.features)
    if (support < 0 || static_cast<int>(cf.obstacle) == support) contacts.emplace_back(cf.point, cf.obstacle);
  const std::size_t n_feat = contacts.size();
  for (std::size_t x = 0; x < n_feat; ++x)
    for (std::size_t y = x + 1; y < n_feat; ++y) {
      if (contacts[x].second != contacts[y].second) continue;
      const Point mid = CGAL::midpoint(contacts[x].first, contacts[y].first);
      if (on_boundary(S_X, mid) && on_boundary(fixed[contacts[x].second], mid)) contacts.emplace_back(mid, contacts[x].second);
    }
  if (contacts.empty()) return std::nullopt;
  ++result.placements;
  // Bodies during the insert (S placed) and the support move (H at pick).
  std::vector<Polygon> now_ins = objects;
  now_ins[si] = S_X;
  const std::vector<const Polygon*> ins_others = others(fixed, now_ins, hi);
  const std::vector<const Polygon*> sup_others = others(fixed, objects, si);
  // Grasps usable here, before any slide: H's pick disks off S placed, its
  // goal disks and midpoint; S's goal disks (H still at pick) and midpoint.
  std::vector<char> h_ok(h_pairs.size());
  std::vector<std::array<Point, 2>> h_to(h_pairs.size());
  bool any_h = false;
  for (std::size_t k = 0; k < h_pairs.size(); ++k) {
    if (!h_static_ok[k]) continue;
    const FingerPair& hp = h_pairs[k];
    if (!disk_clear({&now_ins[si]}, hp.c[0]) || !disk_clear({&now_ins[si]}, hp.c[1])) continue;
    if (!in_workspace(to_double(X_H.apply(to_exact((hp.p[0] + hp.p[1]) * 0.5))))) continue;
    h_to[k] = {X_H.apply(to_exact(hp.c[0])), X_H.apply(to_exact(hp.c[1]))};
    if (!disk_clear(ins_others, to_double(h_to[k][0])) || !disk_clear(ins_others, to_double(h_to[k][1]))) continue;
    h_ok[k] = 1, any_h = true;
  }
  if (!any_h) return std::nullopt;
  std::vector<std::size_t> s_ok;
  std::vector<std::array<Point, 2>> s_to(s_pairs.size());
  for (std::size_t q = 0; q < s_pairs.size(); ++q) {
    if (!s_pick_ok[q]) continue;
    const FingerPair& sp = s_pairs[q];
    if (!in_workspace(to_double(X_S.apply(to_exact((sp.p[0] + sp.p[1]) * 0.5))))) continue;
    s_to[q] = {X_S.apply(to_exact(sp.c[0])), X_S.apply(to_exact(sp.c[1]))};
    if (!disk_clear(sup_others, to_double(s_to[q][0])) || !disk_clear(sup_others, to_double(s_to[q][1]))) continue;
    s_ok.push_back(q);
  }
  if (s_ok.empty()) return std::nullopt;
  // The bodies' slides do not depend on the grasp: once per placement.
  std::vector<Slide> ins_slides, sup_slides;
  const double far = diagonal(H_X) + diagonal(S_X) + scene.clearance + 1;
  for (const Vec2d d : directions({centroid(S_X) - centroid(H_X), n_e * -1.0})) {
    if (out_of_time()) return std::nullopt;
    const Vector dv(d.x, d.y);
    const std::vector<Polygon> partner{S_X};
    const ContactResult rc = translate_until_contact(H_X.translated(-FT(far) * dv), partner, dv);
    if (rc.status == ContactStatus::overlap_at_start) continue;
    FT depth = 0;
    bool grazes = false;
    if (rc.status == ContactStatus::contact && rc.t < FT(far)) {
      if (scene.goal.overlap) {
        depth = FT(far) - rc.t;
      } else {
        if (FT(far) - rc.t > FT(kGrazeDepth)) continue;
        grazes = true;
      }
    }
    const double L = CGAL::to_double(depth) + scene.clearance;
    const Vector v = FT(L) * dv;
    const Polygon* exempt = scene.goal.overlap || grazes ? &now_ins[si] : nullptr;
    if (body_slide_ok(ins_others, H_X, v, exempt, grazes)) ins_slides.push_back({d, L, v});
  }
  if (ins_slides.empty()) return std::nullopt;
  for (const Vec2d d : directions({n_e * -1.0})) {
    if (out_of_time()) return std::nullopt;
    const Vector v = FT(scene.clearance) * Vector(d.x, d.y);
    if (body_slide_ok(sup_others, S_X, v, nullptr, false)) sup_slides.push_back({d, scene.clearance, v});
  }
  if (sup_slides.empty()) return std::nullopt;
  // S's support move: the first grasp and slide that work.
  std::optional<std::pair<std::size_t, Slide>> sup_move;
  for (const std::size_t q : s_ok) {
    for (const Slide& sl : sup_slides)
      if (fingers_slide_ok(sup_others, s_to[q], sl.v)) {
        sup_move.emplace(q, sl);
        break;
      }
    if (sup_move) break;
  }
  if (!sup_move) return std::nullopt;
  const Transform X_S_inv = X_S.inverse();
  for (const auto& [s_pt, s_body] : contacts) {
    const Vec2d s = to_double(s_pt);
    const Polygon& Fs = fixed[s_body];
    const BoundaryLocation loc = nearest_boundary_location(Fs, s);
    const Vec2d n_force = loc.at_vertex ? outward_normal(S_X, s) * -1.0
                                        : unit(to_double(edge_outward_normal(Fs, loc.edge)));
    // Pair-frame key of this contact.
    const Vec2d s_pair = to_double(X_S_inv.apply(s_pt));
    const Vec2d n_pair = to_double(X_S_inv.apply(Vector(n_force.x, n_force.y)));
    const std::array<long long, 4> key{std::llround(s_pair.x * 1e6), std::llround(s_pair.y * 1e6),
                                       std::llround(n_pair.x * 1e6), std::llround(n_pair.y * 1e6)};
    auto [it, fresh] = closing_cache.try_emplace(key);
    if (fresh) {
      for (std::size_t k = 0; k < h_pairs.size(); ++k) {
        const FingerPair& hp = h_pairs[k];
        std::vector<PlanarContact> cs;
        for (int f = 0; f < 2; ++f) {
          const Vec2d p = to_double(R_H.apply(to_exact(hp.p[f])));
          const Vec2d n = to_double(R_H.apply(Vector(hp.n[f].x, hp.n[f].y)));
          cs.push_back({p, n * -1.0, g.friction});
        }
        cs.push_back({s_pair, n_pair, scene.support_friction});
        if (force_closure_exact(cs)) it->second.push_back(k);
      }
    }
    result.grasps += static_cast<long long>(it->second.size());
    const PlanContact contact{fixed_ids[s_body], s};
    for (const std::size_t k : it->second) {
      if (out_of_time()) return std::nullopt;
      if (!h_ok[k]) continue;  // rules 1 and 5 at pick and goal (above)
      const FingerPair& hp = h_pairs[k];
      const std::array<Point, 2>& c_to = h_to[k];
      for (const Slide& sl : ins_slides) {
        if (!fingers_slide_ok(ins_others, c_to, sl.v)) continue;
        Plan plan;
        plan.solved = true;
        plan.moves = {make_move(object_ids[si], MoveRole::support, s_pairs[sup_move->first], X_S, sup_move->second.d,
                                sup_move->second.L, contact),
                      make_move(object_ids[hi], MoveRole::insert, hp, X_H, sl.d, sl.L, contact)};
        for (std::size_t j = 0; j < objects.size(); ++j) plan.final_poses[object_ids[j]] = Pose2d{0, 0, 0};
        plan.final_poses[object_ids[si]] = plan.moves[0].to;
        plan.final_poses[object_ids[hi]] = plan.moves[1].to;
        if (check_plan(scene, plan).valid()) return plan;
        ++result.checker_rejected;
      }
    }
  }
  return std::nullopt;
}

}  // namespace

ReferenceResult reference_solve(const Scene& scene, const ReferenceOptions& options) {
  Search s{scene, options, Clock::now(), {}, {}, {}, {}, {}, -1, -1, -1, false};
  for (const Body& b : scene.fixed) {
    s.fixed.push_back(Polygon::from_points(b.polygon, b.id));
    s.fixed_ids.push_back(b.id);
    if (scene.support && b.id == *scene.support) s.support = static_cast<int>(s.fixed.size()) - 1;
  }
  for (const Body& b : scene.objects) {
    if (b.id == scene.goal.a) s.ia = static_cast<int>(s.objects.size());
    if (b.id == scene.goal.b) s.ib = static_cast<int>(s.objects.size());
    s.objects.push_back(Polygon::from_points(b.polygon, b.id));
    s.object_ids.push_back(b.id);
  }
  if (s.ia < 0 || s.ib < 0) throw InputError(fmt::format("goal: \"{}\" or \"{}\" is not an object of the scene", scene.goal.a, scene.goal.b));
  {
    const Polygon b_asm = Transform::from_pose(goal_relative(scene)).apply(s.objects[s.ib]);
    if (!scene.goal.overlap && interiors_overlap(s.objects[s.ia], b_asm) &&
        CGAL::to_double(intersection_area(s.objects[s.ia], b_asm)) > kSpecAreaTolerance)
      throw InputError(fmt::format("goal: \"{}\" and \"{}\" overlap once assembled but goal.overlap is false",
                                   scene.goal.a, scene.goal.b));
  }
  std::optional<Plan> plan = s.run();
  s.result.time_ms = std::chrono::duration<double, std::milli>(Clock::now() - s.start).count();
  if (plan) {
    s.result.status = ReferenceStatus::solvable;
    s.result.plan = std::move(plan);
  } else {
    s.result.status = s.expired ? ReferenceStatus::unknown : ReferenceStatus::unsolvable;
  }
  return s.result;
}

}  // namespace jig::bench
