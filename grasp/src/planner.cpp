// The recursive assembly planner. See planner.hpp; the steps follow the
// source paper's section IV-D:
//   for each role (fingers on a / on b), for each ranked 3-contact grasp:
//     for each support edge and position along it: place the assembled pair
//       against the support by an exact slide (translate_until_contact); the
//       grasp is viable when its support contact then touches the support;
//       sub-problem: bring the supported object S there (2-finger grasp, slide);
//       then slide the held object H into S (insertion direction search).
//   A step that fails moves on to the next position, edge, grasp, role; an
//   object that blocks S's place or path is first moved out of the way
//   (`clear`, beyond the paper). Each complete plan is validated by the
//   independent checker before it is returned.
#include "jig/grasp/planner.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <set>

#include "jig/core/error.hpp"
#include "jig/geometry/check.hpp"
#include "jig/geometry/contact.hpp"
#include "jig/geometry/predicates.hpp"
#include "jig/geometry/transform.hpp"
#include "jig/grasp/ranker.hpp"

namespace jig::grasp {

void validate(const SearchParams& p) {
  auto bad = [](const char* field, auto value, const char* range) {
    throw InputError(fmt::format("planner search.{} must be {} (got {})", field, range, value));
  };
  for (double u : p.edge_positions)
    if (!(u >= 0 && u <= 1)) bad("edge_positions", u, "in [0, 1]");
  if (p.positions_per_edge < 1 || p.positions_per_edge > static_cast<int>(p.edge_positions.size()))
    bad("positions_per_edge", p.positions_per_edge, fmt::format("1..{}", p.edge_positions.size()).c_str());
  if (!(p.short_edge_fingers >= 0) || !std::isfinite(p.short_edge_fingers))
    bad("short_edge_fingers", p.short_edge_fingers, ">= 0");
  if (p.insert_edge_directions < 0) bad("insert_edge_directions", p.insert_edge_directions, ">= 0");
  if (p.insert_directions < 0) bad("insert_directions", p.insert_directions, ">= 0");
  if (!(p.insert_start_margin >= 0) || !std::isfinite(p.insert_start_margin))
    bad("insert_start_margin", p.insert_start_margin, ">= 0 mm");
  if (p.max_finger_pairs < 1) bad("max_finger_pairs", p.max_finger_pairs, ">= 1");
  if (p.clear_rings < 0) bad("clear_rings", p.clear_rings, ">= 0");
  if (!(p.clear_ring_step > 0) || !std::isfinite(p.clear_ring_step))
    bad("clear_ring_step", p.clear_ring_step, "> 0");
  if (p.clear_directions < 1) bad("clear_directions", p.clear_directions, ">= 1");
  if (p.clear_attempts < 1) bad("clear_attempts", p.clear_attempts, ">= 1");
}

namespace {

constexpr double kPi = std::numbers::pi;
// How close (exactly) the support contact must be to the support's boundary
// after the placement slide for the grasp to count as viable [mm].
constexpr double kViableTolerance = 1e-9;
const FT kTolFT = FT(kSpecLengthTolerance);
// With goal.overlap = false, a goal written in doubles may put H inside S by
// rounding; a slide that meets S no deeper than kGrazeDepth before the goal
// (jig/core/tolerances.hpp) is accepted when its swept overlap area stays
// within the spec's tolerance.

using Clock = std::chrono::steady_clock;

// Failure stages, in the order a search gets further; the deepest names the reason.
enum class Stage { none = 0, no_grasp, no_placement, blocked, unreachable };
const char* reason(Stage s) {
  switch (s) {
    case Stage::no_grasp: return "no closed grasp";
    case Stage::no_placement: return "no support placement";
    case Stage::blocked: return "blocked";
    case Stage::unreachable: return "unreachable";
    default: return "no closed grasp";
  }
}


struct BodyState {
  std::string id;
  bool fixed = false;
  Polygon base;                // as written in the scene
  Transform X;                 // current placement
  Polygon now;                 // X(base)
  std::uint64_t version = 0;   // unique per placement set (set_pose): keys caches of X-dependent values
  std::vector<Vec2d> now_d;    // now's vertices in doubles [mm] (for the double filters)
  CGAL::Bbox_2 now_box;        // encloses now exactly (from the coordinates' intervals)
};

struct Finger {
  Vec2d point;   // contact point at pick [mm]
  Vec2d centre;  // finger centre at pick [mm]
};

struct Planner {
  const Scene& scene;
  const PlannerOptions& opt;
  const SearchParams& sp;  // opt.search
  const GraspProblem& gp;
  Clock::time_point start;
  std::vector<BodyState> bodies;  // fixed first, then objects
  PlanStats stats;
  Stage deepest = Stage::none;
  bool timed_out = false;

  // A placement of the assembled pair: (role, support sample, support body,
  // edge, position along it). What depends only on it is cached by it.
  using PhaseKey = std::tuple<Role, std::uint32_t, std::size_t, std::size_t, int>;

  void reach(Stage s) { deepest = std::max(deepest, s); }
  bool expired() {
    if (std::chrono::duration<double>(Clock::now() - start).count() > opt.time_limit_s) timed_out = true;
    return timed_out;
  }

  int index(const std::string& id) const {
    for (std::size_t i = 0; i < bodies.size(); ++i)
      if (bodies[i].id == id) return static_cast<int>(i);
    return -1;
  }
  // The grasp problem's pose of its object go (0 or 1) as a Transform, made once.
  mutable std::array<std::optional<Transform>, 2> asm_poses;
  const Transform& asm_pose(int go) const {
    auto& t = asm_poses[static_cast<std::size_t>(go)];
    if (!t) t = Transform::from_pose(gp.pose(go));
    return *t;
  }
  std::uint64_t pose_versions = 0;  // set_pose's counter (BodyState::version)
  void set_pose(int i, const Transform& X) {
    bodies[i].X = X;
    bodies[i].now = X.apply(bodies[i].base);
    bodies[i].now_d = bodies[i].now.to_doubles();
    bodies[i].now_box = bodies[i].now.bbox();
    bodies[i].version = ++pose_versions;
  }

  bool in_workspace(Vec2d p) const {
    if (!scene.workspace) return true;
    const double d = (p - scene.workspace->center).norm();
    return d >= scene.workspace->min_radius + kSpecLengthTolerance && d <= scene.workspace->max_radius - kSpecLengthTolerance;
  }

  // The arm can turn its fingers to the line c1-c2 (ArmReach).
  bool yaw_ok(Vec2d c1, Vec2d c2) const {
    if (!opt.arm) return true;
    const Vec2d u = c2 - c1, r = (c1 + c2) * 0.5 - opt.arm->base;
    return std::abs(u.dot(r)) <= std::sin(opt.arm->yaw_tolerance) * u.norm() * r.norm();
  }

  // The grasp point p lies in the arm's ring (ArmReach: a necessary condition).
  bool arm_radius_ok(Vec2d p) const {
    if (!opt.arm) return true;
    const double d = (p - opt.arm->base).norm();
    return d >= opt.arm->min_radius && d <= opt.arm->max_radius;
  }

  // A transform in doubles for the arm's double filters: its rotation lies
  // within kRotationTolerance of the nominal angle per composed transform, so
  // for points and translations within kReach the images are within far less
  // than kSlack of the exact ones rounded.
  struct ApproxTransform {
    static constexpr double kSlack = 1e-6;  // [mm] per point (a pair's difference: 2 kSlack)
    static constexpr double kReach = 1e4;   // [mm] the filters only apply within this
    double c = 1, s = 0, tx = 0, ty = 0;
    ApproxTransform() = default;  // the identity
    explicit ApproxTransform(const Transform& X) {
      const Pose2d P = X.to_pose();
      c = std::cos(P.theta), s = std::sin(P.theta), tx = P.tx, ty = P.ty;
    }
    Vec2d operator()(Vec2d p) const { return {c * p.x - s * p.y + tx, s * p.x + c * p.y + ty}; }
    bool covers(Vec2d p0, Vec2d p1) const { return std::max({p0.norm(), p1.norm(), std::hypot(tx, ty)}) < kReach; }
  };
  // Whether arm_cheap_ok surely fails at the exact images of p0, p1 under the
  // transform T approximates (false beyond T's reach).
  bool arm_filter_refuses(const ApproxTransform& T, Vec2d p0, Vec2d p1, Vec2d shift = {0, 0}) const {
    return T.covers(p0, p1) &&
           arm_surely_fails(T(p0) + shift, T(p1) + shift, ApproxTransform::kSlack, 2 * ApproxTransform::kSlack);
  }

  // Whether arm_cheap_ok fails for every c1', c2' whose midpoint lies within
  // mid_slack of (c1 + c2) / 2 and whose difference c2' - c1' lies within
  // dir_slack of c2 - c1 [mm] (a double filter for the exact tests' points).
  bool arm_surely_fails(Vec2d c1, Vec2d c2, double mid_slack, double dir_slack) const {
    if (!opt.arm) return false;
    const Vec2d r = (c1 + c2) * 0.5 - opt.arm->base, w = c2 - c1;
    const double d = r.norm(), wn = w.norm();
    if (d + mid_slack < opt.arm->min_radius || d - mid_slack > opt.arm->max_radius) return true;  // arm_radius_ok fails
    if (d <= mid_slack || wn <= dir_slack) return false;
    // yaw_ok: the finger line within yaw_tolerance of perpendicular to r;
    // moving r by <= mid_slack turns it by <= asin(mid_slack / d), w likewise.
    constexpr double kAngleSlack = 1e-9;  // [rad] above the rounding of asin
    const double off = std::asin(std::min(1.0, std::abs(w.dot(r)) / (wn * d)));
    return off > opt.arm->yaw_tolerance + std::asin(mid_slack / d) + std::asin(dir_slack / wn) + kAngleSlack;
  }

  // The arm's cheap tests at one finger placement c1, c2 of body `o` (yaw and
  // ring, ArmReach), the last refusal kept (as numbers: formatted only for
  // the infeasible plan's detail).
  struct CheapRefusal {
    int body = -1;
    MoveRole role = MoveRole::support;
    const char* where = "";
    bool yaw = false;        // yaw (else radius)
    double value = 0, limit = 0, limit2 = 0;  // [deg] yaw off, tolerance; [mm] radius, ring
  } cheap_refusal;
  bool arm_cheap_ok(int o, MoveRole role, const char* where, Vec2d c1, Vec2d c2) {
    if (!opt.arm) return true;
    if (!arm_radius_ok((c1 + c2) * 0.5)) {
      cheap_refusal = {o, role, where, false, ((c1 + c2) * 0.5 - opt.arm->base).norm(), opt.arm->min_radius,
                       opt.arm->max_radius};
      reach(Stage::unreachable);
      return false;
    }
    if (!yaw_ok(c1, c2)) {
      const Vec2d u = c2 - c1, r = (c1 + c2) * 0.5 - opt.arm->base;
      const double off = std::asin(std::min(1.0, std::abs(u.dot(r)) / (u.norm() * r.norm())));
      cheap_refusal = {o, role, where, true, off * 180 / kPi, opt.arm->yaw_tolerance * 180 / kPi, 0};
      reach(Stage::unreachable);
      return false;
    }
    return true;
  }
  std::string cheap_refusal_text() const {
    const CheapRefusal& c = cheap_refusal;
    if (c.body < 0) return {};
    const std::string who = fmt::format("{} ({}), {}", bodies[static_cast<std::size_t>(c.body)].id, to_string(c.role), c.where);
    if (c.yaw)
      return fmt::format("unreachable by the arm: {}: the finger line is {:.1f} deg off the arm's (tolerance {:.1f} deg, no wrist roll)",
                         who, c.value, c.limit);
    return fmt::format("unreachable by the arm: {}: grasp point {:.1f} mm from the base, outside its reach {:.1f}..{:.1f} mm",
                       who, c.value, c.limit, c.limit2);
  }

  // The arm's own check of a whole candidate move (ArmReach::check_move);
  // a refusal is counted and remembered for the infeasible plan's detail.
  std::string arm_detail;
  bool arm_accepts(const Move& m) {
    if (!opt.arm || !opt.arm->check_move) return true;
    const std::string why = opt.arm->check_move(m);
    if (why.empty()) return true;
    ++stats.arm_rejections;
    reach(Stage::unreachable);
    arm_detail = fmt::format("unreachable by the arm: {} ({}), {}", m.object, to_string(m.role), why);
    return false;
  }

  // Box of the points within r of segment c0-c1 [mm] (r a bit above the disk
  // tests' radius): a body whose box misses it is clear of the disk or capsule.
  CGAL::Bbox_2 disk_box(Vec2d c0, Vec2d c1) const {
    const double r = scene.gripper.finger_radius * (1 + 1e-9) + 1e-9;
    return {std::min(c0.x, c1.x) - r, std::min(c0.y, c1.y) - r, std::max(c0.x, c1.x) + r, std::max(c0.y, c1.y) + r};
  }
  // Disk (finger) of radius r at c is clear of every body except `skip`.
  bool disk_clear(Vec2d c, int skip) const {
    const FT r = FT(scene.gripper.finger_radius) - kTolFT;
    const CGAL::Bbox_2 box = disk_box(c, c);
    for (std::size_t i = 0; i < bodies.size(); ++i)
      if (static_cast<int>(i) != skip && CGAL::do_overlap(box, bodies[i].now_box) &&
          disk_overlaps(bodies[i].now, to_exact(c), r))
        return false;
    return true;
  }
  int capsule_blocker(Vec2d c0, Vec2d c1, int skip) const {
    const FT r = FT(scene.gripper.finger_radius) - kTolFT;
    const CGAL::Bbox_2 box = disk_box(c0, c1);
    for (std::size_t i = 0; i < bodies.size(); ++i)
      if (static_cast<int>(i) != skip && CGAL::do_overlap(box, bodies[i].now_box) &&
          swept_disk_overlaps(bodies[i].now, to_exact(c0), to_exact(c1), r))
        return static_cast<int>(i);
    return -1;
  }

  // The first body (other than `skip`, and other than `exempt`) that polygon
  // p overlaps, or that p sweeps over when translated by v; -1 if none.
  // movable_only: the fixed bodies are known clear (the caller proved it).
  int polygon_blocker(const Polygon& p, const Vector& v, int skip, int exempt = -1, bool movable_only = false) const {
    const bool still = v == CGAL::NULL_VECTOR;
    const CGAL::Bbox_2 pb = p.bbox();
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const int k = static_cast<int>(i);
      if (k == skip || k == exempt || (movable_only && bodies[i].fixed)) continue;
      if (still ? CGAL::do_overlap(pb, bodies[i].now_box) && interiors_overlap(p, bodies[i].now)  // boxes apart: no overlap
                : swept_polygon_overlaps(p, v, bodies[i].now))
        return k;
    }
    return -1;
  }

  // The finger pairs of body `o` in the body frame, in preference order: they
  // depend on the body and `go` only, so they are made once per (o, go)
  // (two_finger runs once per placement tried).
  struct FingerPairs {
    std::vector<Vec2d> pts, nin;  // contact points and inward normals, body frame
    std::vector<std::pair<std::size_t, std::size_t>> pairs;
    std::vector<std::size_t> order;  // into pairs
    // The contact points at the body's current placement (version), each
    // computed when first needed: the same exact transform and rounding.
    std::uint64_t pick_version = std::numeric_limits<std::uint64_t>::max();
    std::vector<Vec2d> pick;
    std::vector<char> pick_known;
  };
  std::map<std::pair<int, int>, FingerPairs> finger_pairs_cache;
  FingerPairs& finger_pairs(int o, int go) {
    const auto cache_key = std::make_pair(o, go);
    if (const auto it = finger_pairs_cache.find(cache_key); it != finger_pairs_cache.end()) return it->second;
    FingerPairs& fp = finger_pairs_cache[cache_key];
    const BodyState& b = bodies[o];
    auto& pts = fp.pts;
    auto& nin = fp.nin;
    auto& pairs = fp.pairs;
    // Candidate contacts in the body frame (scene coordinates at identity).
    if (go >= 0) {
      const Transform asm_inv = asm_pose(go).inverse();
      const auto& s = gp.samples(go);
      for (const ContactSample& c : s) {
        pts.push_back(to_double(asm_inv.apply(to_exact(c.point))));
        nin.push_back(to_double(asm_inv.apply(to_exact_vector(c.normal_in))));
      }
      for (std::size_t i = 0; i < s.size(); ++i)
        for (std::size_t j = i + 1; j < s.size(); ++j)
          if (gp.finger_pair_ok(go, i, j)) pairs.emplace_back(i, j);
    } else {
      // A distractor: edge midpoints, antipodal pairs by the same Nguyen test.
      for (std::size_t e = 0; e < b.base.size(); ++e) {
        const Vec2d p = to_double(CGAL::midpoint(b.base.vertex(e), b.base.vertex(e + 1)));
        const Vec2d n = unit(to_double(edge_outward_normal(b.base, e))) * -1.0;
        pts.push_back(p);
        nin.push_back(n);
      }
      for (std::size_t i = 0; i < pts.size(); ++i)
        for (std::size_t j = i + 1; j < pts.size(); ++j) {
          const PointContact ci{pts[i], nin[i], scene.gripper.friction}, cj{pts[j], nin[j], scene.gripper.friction};
          const Vec2d ctr_i = pts[i] - nin[i] * scene.gripper.finger_radius, ctr_j = pts[j] - nin[j] * scene.gripper.finger_radius;
          const double w = (ctr_i - ctr_j).norm();
          if (w < scene.gripper.min_opening || w > scene.gripper.max_opening) continue;
          if (two_finger_closed(ci, cj)) pairs.emplace_back(i, j);
        }
    }
    if (pairs.empty()) return fp;
    // Prefer grasps whose midpoint is near the body's vertex centroid (stable, central).
    Vec2d ctr{0, 0};
    for (const Vec2d& p : b.base.to_doubles()) ctr = ctr + p;
    ctr = ctr * (1.0 / static_cast<double>(b.base.size()));
    std::vector<double> key(pairs.size());
    // Rounded to kPairKeyQuantum: mirror-image pairs of a symmetric body have
    // equal distances whose doubles differ in the last bits depending on how
    // far the lazy kernel refined the points before; rounded, they tie and the
    // sample index decides (the same order whatever was evaluated earlier).
    constexpr double kPairKeyQuantum = 1e-9;  // [mm]
    for (std::size_t k = 0; k < pairs.size(); ++k)
      key[k] = std::round(((pts[pairs[k].first] + pts[pairs[k].second]) * 0.5 - ctr).norm() / kPairKeyQuantum);
    std::vector<std::size_t>& order = fp.order;
    order.resize(pairs.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return key[x] < key[y]; });
    return fp;
  }

  // A closed 2-finger grasp of body `o` for a move from its current pose to
  // pre (X_pre) and on to `to` (X_to) by the exact slide v. Fingers come from
  // the grasp problem's samples of goal object `go`; a body that is not a goal
  // object (go = -1) is gripped at its edge midpoints.
  // Returns the pick contact points, or the blocking body through `blocker`.
  std::optional<std::array<Vec2d, 2>> two_finger(int o, int go, MoveRole role, const Transform& X_pre, const Vector& v,
                                                 int& blocker) {
    blocker = -1;
    const BodyState& b = bodies[o];
    FingerPairs& fp = finger_pairs(o, go);
    if (fp.pairs.empty()) return std::nullopt;
    if (fp.pick_version != b.version) {
      fp.pick_version = b.version;
      fp.pick.assign(fp.pts.size(), Vec2d{});
      fp.pick_known.assign(fp.pts.size(), 0);
    }
    const auto pick_of = [&](std::size_t i) {
      if (!fp.pick_known[i]) fp.pick[i] = to_double(b.X.apply(to_exact(fp.pts[i]))), fp.pick_known[i] = 1;
      return fp.pick[i];
    };
    const auto& pts = fp.pts;
    const auto& nin = fp.nin;
    const auto& pairs = fp.pairs;
    const auto& order = fp.order;
    const double r = scene.gripper.finger_radius;
    int tried = 0;
    const Transform pick_to_pre = X_pre.compose(b.X.inverse());
    const auto to_pre = [&](Vec2d p) { return to_double(pick_to_pre.apply(to_exact(p))); };
    const ApproxTransform approx_pre(pick_to_pre);
    const Vec2d vd = to_double(v);
    for (std::size_t k : order) {
      if (++tried > sp.max_finger_pairs || expired()) break;
      const auto [i, j] = pairs[k];
      const std::array<Vec2d, 2> pick{pick_of(i), pick_of(j)};
      // The arm's cheap tests first (double arithmetic; the disk tests below are exact).
      // Yaw at pick and at both ends of the slide: along a straight slide the
      // radial line turns monotonically, so both ends within tolerance means
      // every point between is (the arm executes the whole slide).
      if (opt.arm) {
        if (!arm_cheap_ok(o, role, "pick", pick[0], pick[1])) continue;
        // pre and the slide end in doubles first: a pair refused there by more
        // than the rounding is refused without the exact transforms (the
        // refusal recorded from the double points).
        if (opt.arm_filters && (arm_filter_refuses(approx_pre, pick[0], pick[1]) ||
                                arm_filter_refuses(approx_pre, pick[0], pick[1], vd))) {
          const std::array<Vec2d, 2> a_pre{approx_pre(pick[0]), approx_pre(pick[1])};
          if (arm_cheap_ok(o, role, "pre", a_pre[0], a_pre[1])) arm_cheap_ok(o, role, "slide end", a_pre[0] + vd, a_pre[1] + vd);
          continue;
        }
        const std::array<Vec2d, 2> f_pre{to_pre(pick[0]), to_pre(pick[1])};
        if (!arm_cheap_ok(o, role, "pre", f_pre[0], f_pre[1]) ||
            !arm_cheap_ok(o, role, "slide end", f_pre[0] + vd, f_pre[1] + vd))
          continue;
      }
      bool ok = true;
      for (int f = 0; f < 2 && ok; ++f) {
        const std::size_t s = f == 0 ? i : j;
        const Vec2d c_body = pts[s] - nin[s] * r;  // finger centre, body frame
        const Vec2d c_pick = to_double(b.X.apply(to_exact(c_body)));
        const Vec2d c_pre = to_double(X_pre.apply(to_exact(c_body)));
        const Vec2d c_to = c_pre + vd;
        // Clear of its own body (concave places) and of every other body.
        if (disk_overlaps(b.now, to_exact(c_pick), FT(r) - kTolFT)) ok = false;
        else if (!disk_clear(c_pick, o) || !disk_clear(c_pre, o)) ok = false;
        else if (const int k2 = capsule_blocker(c_pre, c_to, o); k2 >= 0) {
          ok = false;
          if (!bodies[k2].fixed) blocker = k2;
        }
      }
      if (!ok) continue;
      const Vec2d mid_pick = (pick[0] + pick[1]) * 0.5, mid_pre = to_pre(mid_pick), mid_to = mid_pre + vd;
      // With an arm, its fingers must also reach the pre-placement.
      if (!in_workspace(mid_pick) || !in_workspace(mid_to) || (opt.arm && !in_workspace(mid_pre))) {
        reach(Stage::unreachable);
        continue;
      }
      // The arm's own check of the whole move (role and contact do not matter to it).
      if (opt.arm && !arm_accepts(make_move(o, role, pick, Transform::translation(v).compose(X_pre), v, std::nullopt)))
        continue;
      return pick;
    }
    return std::nullopt;
  }

  Move make_move(int o, MoveRole role, const std::array<Vec2d, 2>& fingers, const Transform& X_to, const Vector& v,
                 const std::optional<PlanContact>& contact) const {
    Move m;
    m.object = bodies[o].id;
    m.role = role;
    m.fingers = fingers;
    m.from = bodies[o].X.to_pose();
    m.to = X_to.to_pose();
    const Vec2d vd = to_double(v);
    m.distance = vd.norm();
    m.direction = m.distance > 0 ? vd * (1.0 / m.distance) : Vec2d{1, 0};
    m.pre = {m.to.tx - m.distance * m.direction.x, m.to.ty - m.distance * m.direction.y, m.to.theta};
    m.contact = contact;
    return m;
  }

  // Relocates movable body `o` out of the way of `keep_out` polygons: a clear
  // move (pick and place, no slide). Appends the move and updates the state.
  bool clear(int o, const std::vector<Polygon>& keep_out, std::vector<Move>& moves) {
    const BodyState& b = bodies[o];
    const CGAL::Bbox_2 bb = b.now.bbox();
    const double size = std::hypot(bb.xmax() - bb.xmin(), bb.ymax() - bb.ymin());
    Vec2d ctr{0, 0};
    for (const Vec2d& v : b.now.to_doubles()) ctr = ctr + v;
    ctr = ctr * (1.0 / static_cast<double>(b.now.size()));
    for (int step = 1; step <= sp.clear_rings; ++step)
      for (int k = 0; k < sp.clear_directions; ++k) {
        if (expired()) return false;
        const double ang = k * (2 * kPi) / sp.clear_directions, dist = step * sp.clear_ring_step * size;
        const Vector shift(std::round(std::cos(ang) * dist), std::round(std::sin(ang) * dist));
        if (scene.workspace && !in_workspace(ctr + to_double(shift))) continue;  // its grasp would be out of reach
        const Transform X_spot = Transform::translation(shift).compose(b.X);
        const Polygon spot = X_spot.apply(b.base);
        if (polygon_blocker(spot, CGAL::NULL_VECTOR, o) >= 0) continue;
        bool free = true;
        for (const Polygon& p : keep_out) free = free && !interiors_overlap(spot, p);
        if (!free) continue;
        int blocker = -1;
        const int go = b.id == scene.goal.a ? 0 : (b.id == scene.goal.b ? 1 : -1);
        const auto fingers = two_finger(o, go, MoveRole::clear, X_spot, Vector(0, 0), blocker);
        if (!fingers) continue;
        moves.push_back(make_move(o, MoveRole::clear, *fingers, X_spot, Vector(0, 0), std::nullopt));
        set_pose(o, X_spot);
        return true;
      }
    return false;
  }

  // Candidate insertion directions (unit) for H at X_H towards S at X_S.
  // With PlannerOptions::insert_cone_margin > 0 and `support_in` (the
  // support's inward unit normal at the support contact): that normal first,
  // and only the directions inside the support's friction cone narrowed by
  // the margin (in_insert_cone).
  std::vector<Vec2d> insertion_directions(const Polygon& h, const Polygon& s,
                                          const std::optional<Vec2d>& support_in = std::nullopt) const {
    if (opt.insert_cone_margin > 0 && support_in) {
      std::vector<Vec2d> dirs{*support_in};
      for (const Vec2d& d : insertion_directions(h, s))
        if (in_insert_cone(d, *support_in)) dirs.push_back(d);
      return dirs;
    }
    std::vector<Vec2d> dirs;
    auto centroid = [](const Polygon& p) {
      Vec2d c{0, 0};
      for (const Vec2d& v : p.to_doubles()) c = c + v;
      return c * (1.0 / static_cast<double>(p.size()));
    };
    const Vec2d towards = centroid(s) - centroid(h);
    if (towards.norm() > 1e-9) dirs.push_back(unit(towards));
    // H's longest edges, both ways (a pen's axis).
    std::vector<std::pair<double, Vec2d>> edges;
    for (std::size_t i = 0; i < h.size(); ++i) {
      const Vec2d e = to_double(h.vertex(i + 1)) - to_double(h.vertex(i));
      edges.emplace_back(-e.norm(), e);
    }
    std::sort(edges.begin(), edges.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    for (std::size_t i = 0; i < std::min<std::size_t>(static_cast<std::size_t>(sp.insert_edge_directions), edges.size()); ++i) {
      const Vec2d e = unit(edges[i].second);
      dirs.push_back(e.dot(towards) >= 0 ? e : e * -1.0);
    }
    const int n = sp.insert_directions;
    for (int k = 0; k < n; ++k) dirs.push_back({std::cos(k * (2 * kPi) / n), std::sin(k * (2 * kPi) / n)});
    return dirs;
  }

  // Whether pushing the supported object along unit d presses it into the
  // support inside the support contact's friction cone narrowed by
  // insert_cone_margin: angle(d, support_in) <= atan(margin * support_friction).
  bool in_insert_cone(Vec2d d, Vec2d support_in) const {
    const double half = std::atan(opt.insert_cone_margin * scene.support_friction);
    return d.dot(support_in) >= std::cos(half) - kConeSlack;
  }
  static constexpr double kConeSlack = 1e-12;  // [cos] so that the inward normal itself always passes

  // What insert() computes at one placement that does not depend on the
  // grasp's fingers: H's goal polygon, the insertion directions and, per
  // direction (when first reached), the slide and the body tests of its
  // pre-placement. The bodies' state at a placement is the cached support
  // phase's, so this is a function of the PhaseKey (computed lazily in the
  // same order as before: the same answers, each exact slide once).
  struct InsertDir {
    bool usable = false;   // no overlap at start, and H does not hit S before the goal
    Vector v{0, 0};        // the slide
    bool grazes = false;   // overlap = false, and H reaches S only by rounding of the goal
    int bodies_ok = -1;    // pre free of other bodies, the slide too, graze area within tolerance (-1: not yet)
    Polygon pre;
  };
  struct InsertGeometry {
    bool built = false;
    Polygon goal;
    FT far = 0;
    std::vector<Vec2d> dirs;
    std::vector<std::optional<InsertDir>> per_dir;
  };
  std::map<PhaseKey, InsertGeometry> insert_cache;

  InsertDir insert_dir(int h, int s, const InsertGeometry& ig, Vec2d dd) const {
    InsertDir out;
    const Vector d(dd.x, dd.y);
    const std::vector<Polygon> partner{bodies[s].now};
    const ContactResult rc = translate_until_contact(ig.goal.translated(-ig.far * d), partner, d);
    if (rc.status == ContactStatus::overlap_at_start) return out;
    FT depth = 0;  // how far H is inside S's reach along -d at the goal
    if (rc.status == ContactStatus::contact && rc.t < ig.far) {
      if (scene.goal.overlap) {
        depth = ig.far - rc.t;
      } else {
        if (ig.far - rc.t > FT(kGrazeDepth)) return out;  // would hit S before the goal
        out.grazes = true;
      }
    }
    (void)h;
    const FT len = depth + FT(scene.clearance);
    out.v = len * d;
    out.usable = true;
    return out;
  }

  // The insert move of held object h to X_H with fingers at pick `fingers`.
  std::optional<Move> insert(int h, int s, const Transform& X_H, const std::array<Vec2d, 2>& fingers,
                             const PlanContact& contact, InsertGeometry& ig) {
    const BodyState& hb = bodies[h];
    const double r = scene.gripper.finger_radius;
    // The arm's cheap tests first (the disk tests below are exact): at pick
    // before anything is transformed (a support phase that cleared H out of
    // the way leaves it where its fingers may be out of reach).
    if (!arm_cheap_ok(h, MoveRole::insert, "pick", fingers[0], fingers[1])) return std::nullopt;
    const Transform carry = X_H.compose(hb.X.inverse());  // pick frame -> goal frame
    const Vec2d mid_pick = (fingers[0] + fingers[1]) * 0.5;
    const Vec2d mid_goal = to_double(carry.apply(to_exact(mid_pick)));
    const std::array<Vec2d, 2> f_goal{to_double(carry.apply(to_exact(fingers[0]))),
                                      to_double(carry.apply(to_exact(fingers[1])))};  // contacts at the goal
    if (!arm_cheap_ok(h, MoveRole::insert, "goal", f_goal[0], f_goal[1])) return std::nullopt;
    std::array<Vec2d, 2> c_goal{};
    for (int f = 0; f < 2; ++f) {
      const Vec2d n_out = outward_normal(hb.now, fingers[f]);
      const Vec2d c_pick = fingers[f] + n_out * r;
      if (!disk_clear(c_pick, h) || disk_overlaps(hb.now, to_exact(c_pick), FT(r) - kTolFT)) return std::nullopt;
      c_goal[f] = to_double(carry.apply(to_exact(c_pick)));
    }
    if (!in_workspace(mid_pick) || !in_workspace(mid_goal)) {
      reach(Stage::unreachable);
      return std::nullopt;
    }
    // The insertion directions (exact) once per placement, when first needed.
    if (!ig.built) {
      ig.goal = X_H.apply(hb.base);
      const CGAL::Bbox_2 hb_box = ig.goal.bbox(), sb = bodies[s].now_box;
      ig.far = FT(std::hypot(hb_box.xmax() - hb_box.xmin(), hb_box.ymax() - hb_box.ymin()) +
                  std::hypot(sb.xmax() - sb.xmin(), sb.ymax() - sb.ymin()) + scene.clearance + sp.insert_start_margin);
      std::optional<Vec2d> support_in;
      if (opt.insert_cone_margin > 0)
        if (const int sup = index(contact.body); sup >= 0)
          support_in = outward_normal(bodies[static_cast<std::size_t>(sup)].now, contact.point) * -1.0;
      ig.dirs = insertion_directions(ig.goal, bodies[s].now, support_in);
      ig.per_dir.assign(ig.dirs.size(), std::nullopt);
      ig.built = true;
    }
    for (std::size_t k = 0; k < ig.dirs.size(); ++k) {
      if (expired()) return std::nullopt;
      if (!ig.per_dir[k]) ig.per_dir[k] = insert_dir(h, s, ig, ig.dirs[k]);
      InsertDir& dir = *ig.per_dir[k];
      if (!dir.usable) continue;
      const Vector& v = dir.v;
      // With an arm: the fingers reach pre, and keep their yaw at pre too (the
      // slide's other end, the goal, was checked above).
      if (opt.arm && !arm_cheap_ok(h, MoveRole::insert, "pre", f_goal[0] - to_double(v), f_goal[1] - to_double(v)))
        continue;
      if (opt.arm && !in_workspace(mid_goal - to_double(v))) {
        reach(Stage::unreachable);
        continue;
      }
      if (dir.bodies_ok < 0) {
        dir.pre = ig.goal.translated(-v);
        bool ok = polygon_blocker(dir.pre, CGAL::NULL_VECTOR, h) < 0 &&
                  polygon_blocker(dir.pre, v, h, scene.goal.overlap || dir.grazes ? s : -1) < 0;
        // A grazing slide sweeps over S by at most kGrazeDepth: within the spec's area tolerance?
        if (ok && dir.grazes && CGAL::to_double(swept_intersection_area(dir.pre, v, bodies[s].now)) > kSpecAreaTolerance / 10)
          ok = false;
        dir.bodies_ok = ok ? 1 : 0;
      }
      if (dir.bodies_ok == 0) continue;
      bool fingers_ok = true;
      for (int f = 0; f < 2 && fingers_ok; ++f) {
        const Vec2d c0 = c_goal[f] - to_double(v);
        fingers_ok = disk_clear(c0, h) && capsule_blocker(c0, c_goal[f], h) < 0;
      }
      if (!fingers_ok) continue;
      Move m = make_move(h, MoveRole::insert, fingers, X_H, v, contact);
      if (!arm_accepts(m)) continue;
      return m;
    }
    return std::nullopt;
  }

  // The support phase at one placement does not depend on the held object's
  // fingers: it is computed once per (role, support sample, edge, position).
  struct SupportPhase {
    bool ok = false;
    std::vector<Move> moves;
    std::vector<BodyState> after;
  };
  std::map<PhaseKey, SupportPhase> phase_cache;

  // One placement X of the assembled pair (S touching support at sX): the
  // support move of S (with a clear move first if needed), then the insert.
  std::optional<std::vector<Move>> at_placement(Role role, const Triple& t, const Grasp3& g, const Transform& X,
                                                const Vector& slide, int support, const Point& sX,
                                                const PhaseKey& key) {
    // With an arm: the held object's fingers at the goal (X of the grasp's
    // finger points, whatever the support phase does) must pass the arm's
    // cheap tests, as insert() requires: test it before the support phase.
    if (opt.arm && !arm_cheap_ok(index(gp.object_id(GraspProblem::held_object(role))), MoveRole::insert, "goal",
                                 to_double(X.apply(to_exact(g.p[0]))), to_double(X.apply(to_exact(g.p[1])))))
      return std::nullopt;
    const std::vector<BodyState> initial = bodies;
    auto [it, fresh] = phase_cache.try_emplace(key);
    if (fresh) {
      auto moves = support_phase(role, X, slide, support, sX);
      it->second.ok = moves.has_value();
      if (moves) {
        it->second.moves = *moves;
        it->second.after = bodies;
      }
      bodies = initial;
    }
    if (!it->second.ok) return std::nullopt;
    bodies = it->second.after;
    const int held_go = GraspProblem::held_object(role);
    const int h = index(gp.object_id(held_go));
    // insert()'s first test, the arm at H's pick, in doubles first: a support
    // phase that cleared H out of the way may have left it out of reach.
    if (opt.arm && opt.arm_filters && pick_refused_in_doubles(pick_frame(moved_pick_frames[role_index(role)], role, h), g, h)) {
      reach(Stage::blocked);  // as when insert() fails
      bodies = initial;
      return std::nullopt;
    }
    std::vector<Move> moves = it->second.moves;
    const Transform X_H = X.compose(asm_pose(held_go));
    const PlanContact contact{bodies[support].id, to_double(sX)};
    // Insert move of H with the grasp's fingers, mapped to H's pick pose.
    const Transform pick = bodies[h].X.compose(X_H.inverse());  // goal frame -> pick frame
    const std::array<Vec2d, 2> fingers_pick{to_double(pick.apply(X.apply(to_exact(g.p[0])))),
                                            to_double(pick.apply(X.apply(to_exact(g.p[1]))))};
    auto ins = insert(h, index(gp.object_id(GraspProblem::supported_object(role))), X_H, fingers_pick, contact,
                      insert_cache[key]);
    (void)t;
    if (!ins) {
      reach(Stage::blocked);
      bodies = initial;
      return std::nullopt;
    }
    moves.push_back(*ins);
    set_pose(h, X_H);
    return moves;
  }

  // The support move of S to X_S (after clearing what lies in the pair's way).
  // Precondition: (X, slide) is a place_at placement (S's slide there is free
  // of the fixed bodies).
  std::optional<std::vector<Move>> support_phase(Role role, const Transform& X, const Vector& slide, int support,
                                                 const Point& sX) {
    const int held_go = GraspProblem::held_object(role), sup_go = GraspProblem::supported_object(role);
    const int h = index(gp.object_id(held_go)), s = index(gp.object_id(sup_go));
    const Transform X_S = X.compose(asm_pose(sup_go));
    const Transform X_H = X.compose(asm_pose(held_go));
    const Transform X_S_pre = Transform::translation(-slide).compose(X_S);
    const std::vector<BodyState> saved = bodies;
    std::vector<Move> moves;
    const PlanContact contact{bodies[support].id, to_double(sX)};
    // Other objects lying where the assembled pair goes are cleared first.
    const Polygon s_goal = X_S.apply(bodies[s].base), h_goal = X_H.apply(bodies[h].base);
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const int k = static_cast<int>(i);
      if (bodies[i].fixed || k == s || k == h) continue;
      if (!interiors_overlap(bodies[i].now, s_goal) && !interiors_overlap(bodies[i].now, h_goal)) continue;
      reach(Stage::blocked);
      if (!opt.allow_clear || !clear(k, {s_goal, h_goal, X_S_pre.apply(bodies[s].base)}, moves)) {
        bodies = saved;
        return std::nullopt;
      }
    }
    for (int attempt = 0; attempt < sp.clear_attempts; ++attempt) {
      // Support move of S: pre, slide, and fingers.
      const Polygon s_pre = X_S_pre.apply(bodies[s].base);
      // The fixed bodies are clear of S at pre and along the slide: place_at's
      // slide of the same polygon (s_pre is its start) met them at the slide's
      // end at the earliest, with no overlap at the start.
      int blocker = polygon_blocker(s_pre, CGAL::NULL_VECTOR, s, -1, true);
      if (blocker < 0) blocker = polygon_blocker(s_pre, slide, s, -1, true);
      std::optional<std::array<Vec2d, 2>> fingers;
      if (blocker < 0) {
        int finger_blocker = -1;
        fingers = two_finger(s, sup_go, MoveRole::support, X_S_pre, slide, finger_blocker);
        if (!fingers) blocker = finger_blocker;
      }
      if (fingers) {
        moves.push_back(make_move(s, MoveRole::support, *fingers, X_S, slide, contact));
        set_pose(s, X_S);
        break;
      }
      reach(Stage::blocked);
      if (blocker < 0 || bodies[blocker].fixed || !opt.allow_clear || blocker == s) {
        bodies = saved;
        return std::nullopt;
      }
      // Clear the blocker out of S's way (and out of H's goal when it is not H).
      std::vector<Polygon> keep_out{s_pre, X_S.apply(bodies[s].base)};
      if (blocker != h) keep_out.push_back(X_H.apply(bodies[h].base));
      if (!clear(blocker, keep_out, moves)) {
        bodies = saved;
        return std::nullopt;
      }
    }
    if (moves.empty() || moves.back().role != MoveRole::support) {
      bodies = saved;
      return std::nullopt;
    }
    return moves;
  }

  // The pair in its assembled frame (held and supported object), placed
  // against the fixed bodies only: movable objects in the way are cleared
  // afterwards (at_placement).
  struct PairShape {
    Polygon h_asm, s_asm;             // the assembled pair at the grasp problem's frame
    std::vector<Polygon> obstacles;   // every fixed body, now
  };

  // Support edge e of `sup` for grasp g: the rotation R that turns the grasp's
  // support normal against the edge's outward normal n_e, and the slide d = -n_e.
  struct EdgeFrame {
    Vec2d n_e;           // unit outward normal of the edge
    Transform R;         // rotation of the pair about the origin
    ApproxTransform R_d; // R in doubles
    Point Rs;            // R(support contact)
    Vector d;            // slide direction, towards the edge
    bool short_edge;     // shorter than short_edge_fingers finger radii: the middle only
    int positions;       // positions tried along it
  };
  EdgeFrame edge_frame(const BodyState& sup, std::size_t e, const Grasp3& g) const {
    EdgeFrame f;
    f.n_e = unit(to_double(edge_outward_normal(sup.now, e)));
    const double theta = std::atan2(f.n_e.y, f.n_e.x) - std::atan2(g.n[2].y, g.n[2].x);
    f.R = Transform::from_pose({0, 0, theta});
    f.R_d = ApproxTransform(f.R);
    f.Rs = f.R.apply(to_exact(g.p[2]));
    f.d = Vector(-f.n_e.x, -f.n_e.y);
    // positions_per_edge positions along a long edge; the middle only on a
    // short one (a traced outline has many).
    const double edge_len = std::sqrt(CGAL::to_double(CGAL::squared_distance(sup.now.vertex(e), sup.now.vertex(e + 1))));
    f.short_edge = edge_len < sp.short_edge_fingers * scene.gripper.finger_radius;
    f.positions = f.short_edge ? 1 : sp.positions_per_edge;
    return f;
  }

  // A viable placement X of the pair (support contact sX on the support's boundary).
  struct Placement {
    Transform X;    // assembled frame -> table
    Vector slide;   // the exact slide that brought the pair into contact
    Point sX;       // the support contact, placed
  };
  // Evaluates position `pos` along edge e: the pair is lifted by the
  // clearance off the edge at that point and slid along d until it meets a
  // fixed body; viable when the grasp's support contact then lies on the
  // support's boundary (within kViableTolerance).
  std::optional<Placement> place_at(const BodyState& sup, std::size_t e, const EdgeFrame& f, int pos, const Grasp3& g,
                                    const PairShape& pair) const {
    const double u = f.short_edge ? 0.5 : sp.edge_positions[static_cast<std::size_t>(pos)];
    const Point q = sup.now.vertex(e) + FT(u) * (sup.now.vertex(e + 1) - sup.now.vertex(e));
    const Vector lift(f.n_e.x * scene.clearance, f.n_e.y * scene.clearance);
    const Transform X0 = Transform::translation((q + lift) - f.Rs).compose(f.R);
    const Polygon s0 = X0.apply(pair.s_asm), h0 = X0.apply(pair.h_asm);
    // Not viable unless S's own slide ends in contact: H's slide only then.
    const ContactResult rs = translate_until_contact(s0, pair.obstacles, f.d);
    if (rs.status != ContactStatus::contact) return std::nullopt;
    const ContactResult rh = translate_until_contact(h0, pair.obstacles, f.d);
    if (rh.status == ContactStatus::overlap_at_start) return std::nullopt;
    FT tt = rs.t;
    if (rh.status == ContactStatus::contact && rh.t < tt) tt = rh.t;
    const Transform X = Transform::translation(tt * f.d).compose(X0);
    const Point sX = X.apply(to_exact(g.p[2]));
    if (squared_distance_to_boundary(sup.now, sX) > FT(kViableTolerance) * FT(kViableTolerance)) return std::nullopt;
    return Placement{X, tt * f.d, sX};
  }

  // place_at's result per PhaseKey (nullopt: no viable placement there).
  std::map<PhaseKey, std::optional<Placement>> place_cache;
  std::map<PhaseKey, EdgeFrame> frame_cache;  // edge_frame per (role, sample, body, edge, -1)

  // With an arm: whether at_placement's arm test ("goal": the held object's
  // contact points at X) fails for grasp g wherever the slide of placement
  // (e, pos) can end, so that its exact slide need not be computed for g.
  // A viable placement ends with the support sample within kViableTolerance
  // of the support's boundary after a slide tt in [0, clearance] from the
  // lifted start, i.e. X = X_q + (clearance - tt) n_e where X_q puts the
  // sample on q: the contacts are within `clearance` of their place under X_q.
  // Double arithmetic with that slack (the rounding is ~1e-12 mm).
  bool arm_rejects_placement(const BodyState& sup, std::size_t e, const EdgeFrame& f, int pos, const Grasp3& g) const {
    if (!opt.arm) return false;
    const double u = f.short_edge ? 0.5 : sp.edge_positions[static_cast<std::size_t>(pos)];
    if (!f.R_d.covers(g.p[0], g.p[1]) || g.p[2].norm() >= ApproxTransform::kReach) return false;
    const std::vector<Vec2d>& v = sup.now_d;
    const std::size_t n = v.size();
    const Vec2d a = v[e], b = v[(e + 1) % n];
    const Vec2d q = a + (b - a) * u;
    // Points, R and R(support contact) in doubles: within ApproxTransform::kSlack (in the slack below).
    const Vec2d shift = q - f.R_d(g.p[2]);
    const Vec2d c1 = f.R_d(g.p[0]) + shift, c2 = f.R_d(g.p[1]) + shift;
    // The sample ends on the normal segment q + delta n_e, delta in [0,
    // clearance], within kViableTolerance of the support's boundary. Edge e is
    // delta from it; when every other edge stays kNearEdge from the segment,
    // a viable end has delta <= kNearEdge: the slack shrinks to that.
    constexpr double kNearEdge = 1e-6;  // [mm] far above kViableTolerance and the doubles' rounding
    bool alone = true;
    const Vec2d top = q + f.n_e * scene.clearance;
    for (std::size_t k = 0; k < n && alone; ++k)
      if (k != e) alone = segment_distance(q, top, v[k], v[(k + 1) % n]) > 2 * kNearEdge;
    // c1, c2 each within 2 kSlack of the exact (two points in doubles each).
    const double slack = (alone ? kNearEdge : scene.clearance) + 2 * ApproxTransform::kSlack;
    return arm_surely_fails(c1, c2, slack, 4 * ApproxTransform::kSlack);
  }
  // Distance between segments p0-p1 and q0-q1 [mm] (doubles; 0 when they cross).
  static double segment_distance(Vec2d p0, Vec2d p1, Vec2d q0, Vec2d q1) {
    const auto cross = [](Vec2d u, Vec2d v) { return u.x * v.y - u.y * v.x; };
    const Vec2d r = p1 - p0, t = q1 - q0;
    const double d1 = cross(r, q0 - p0), d2 = cross(r, q1 - p0), d3 = cross(t, p0 - q0), d4 = cross(t, p1 - q0);
    if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return 0.0;
    const auto point_seg = [](Vec2d x, Vec2d s0, Vec2d s1) {
      const Vec2d d = s1 - s0;
      const double l2 = d.dot(d);
      const double w = l2 > 0 ? std::clamp((x - s0).dot(d) / l2, 0.0, 1.0) : 0.0;
      return (x - (s0 + d * w)).norm();
    };
    return std::min({point_seg(p0, q0, q1), point_seg(p1, q0, q1), point_seg(q0, p0, p1), point_seg(q1, p0, p1)});
  }

  // Cheap early test: the held object's fingers at pick must be reachable.
  // The assembled frame -> H's current placement, per role and H's pose version.
  struct PickFrame {
    std::uint64_t version = std::numeric_limits<std::uint64_t>::max();
    Transform X;
    std::optional<ApproxTransform> approx;  // X in doubles (for the arm's double filter)
  };
  std::array<PickFrame, 2> pick_frames;  // per role_index
  // pf made current for H's pose (bodies[h].version).
  const PickFrame& pick_frame(PickFrame& pf, Role role, int h) const {
    if (pf.version != bodies[h].version) {
      pf.X = bodies[h].X.compose(asm_pose(GraspProblem::held_object(role)).inverse());
      pf.approx.emplace(pf.X);
      pf.version = bodies[h].version;
    }
    return pf;
  }
  std::array<PickFrame, 2> moved_pick_frames;  // per role_index: H where a support phase left it
  // The arm's pick test of g's held fingers in doubles (pf current for H):
  // refused by more than the rounding, with the refusal recorded.
  bool pick_refused_in_doubles(const PickFrame& pf, const Grasp3& g, int h) {
    if (!arm_filter_refuses(*pf.approx, g.p[0], g.p[1])) return false;
    arm_cheap_ok(h, MoveRole::insert, "pick", (*pf.approx)(g.p[0]), (*pf.approx)(g.p[1]));
    return true;
  }
  bool held_fingers_reachable(Role role, const Grasp3& g, int h) {
    const PickFrame& pf = pick_frame(pick_frames[role_index(role)], role, h);
    const Transform& pick = pf.X;
    // The arm's test in doubles first, as at the goal.
    if (opt.arm && opt.arm_filters && pick_refused_in_doubles(pf, g, h)) return false;
    const Vec2d f0 = to_double(pick.apply(to_exact(g.p[0]))), f1 = to_double(pick.apply(to_exact(g.p[1])));
    if (!arm_cheap_ok(h, MoveRole::insert, "pick", f0, f1)) return false;
    if (!in_workspace((f0 + f1) * 0.5)) {
      reach(Stage::unreachable);
      return false;
    }
    return true;
  }

  std::array<std::optional<PairShape>, 2> pair_shape_cache;  // per role_index
  PairShape pair_shape(Role role, int h, int s) const {
    PairShape pair;
    pair.h_asm = asm_pose(GraspProblem::held_object(role)).apply(bodies[h].base);
    pair.s_asm = asm_pose(GraspProblem::supported_object(role)).apply(bodies[s].base);
    for (const BodyState& b : bodies)
      if (b.fixed) pair.obstacles.push_back(b.now);
    return pair;
  }

  // All viable placements of the pair for grasp g, tried in order: each fixed
  // support body (the scene's support only, when it names one), each of its
  // edges, each position along the edge.
  std::optional<std::vector<Move>> try_grasp(Role role, const Triple& t, double score) {
    const Grasp3 g = gp.grasp(role, t);
    const int h = index(gp.object_id(GraspProblem::held_object(role)));
    const int s = index(gp.object_id(GraspProblem::supported_object(role)));
    if (!held_fingers_reachable(role, g, h)) return std::nullopt;
    // The pair and the fixed bodies never move: one shape per role.
    auto& cached = pair_shape_cache[role_index(role)];
    if (!cached) cached = pair_shape(role, h, s);
    const PairShape& pair = *cached;
    for (std::size_t bi = 0; bi < bodies.size(); ++bi) {
      const BodyState& sup = bodies[bi];
      if (!sup.fixed || (scene.support && sup.id != *scene.support)) continue;
      for (std::size_t e = 0; e < sup.now.size(); ++e) {
        // The frame depends on the support sample (g's support point and
        // normal) and the edge only: made once per (role, sample, body, edge).
        const auto [fit, ffresh] = frame_cache.try_emplace(PhaseKey{role, t.s, bi, e, -1});
        if (ffresh) fit->second = edge_frame(sup, e, g);
        const EdgeFrame& f = fit->second;
        for (int pos = 0; pos < f.positions; ++pos) {
          if (expired()) return std::nullopt;
          // The slide depends only on the pair, the fixed bodies (which never
          // move) and the support sample: computed once per key, as the phase.
          const PhaseKey key{role, t.s, bi, e, pos};
          auto [slot, fresh] = place_cache.try_emplace(key);
          // Arm rules first: a placement the arm rejects for this grasp
          // wherever its slide ends is skipped before the slide is computed
          // (once the search has met the arm's limit, so that the stage it
          // reports is the one it would have reached: unreachable).
          if (fresh && opt.arm_filters && deepest >= Stage::unreachable && arm_rejects_placement(sup, e, f, pos, g)) {
            place_cache.erase(slot);
            continue;
          }
          if (fresh) slot->second = place_at(sup, e, f, pos, g, pair);
          const std::optional<Placement>& pl = slot->second;
          if (!pl) continue;
          reach(Stage::blocked);
          // at_placement's first test (the arm at the goal) in doubles: a
          // grasp refused there by more than the rounding skips the exact
          // transforms (the refusal recorded from the double points).
          if (opt.arm && opt.arm_filters) {
            const ApproxTransform approx_X(pl->X);
            if (arm_filter_refuses(approx_X, g.p[0], g.p[1])) {
              arm_cheap_ok(h, MoveRole::insert, "goal", approx_X(g.p[0]), approx_X(g.p[1]));
              ++stats.backtracks;
              continue;
            }
          }
          auto moves = at_placement(role, t, g, pl->X, pl->slide, static_cast<int>(bi), pl->sX, key);
          if (moves) {
            moves->back().score = score;
            return moves;
          }
          ++stats.backtracks;
        }
      }
    }
    return std::nullopt;
  }
};

}  // namespace

namespace {
Plan plan_within(const Scene& scene, const PlannerOptions& options, Clock::time_point start, const Deadline& deadline) {
  GraspOptions go = options.grasp;
  go.deadline = deadline;
  const GraspProblem gp = GraspProblem::from_scene(scene, go);
  std::shared_ptr<const Ranker> ranker = options.ranker_instance;
  if (!ranker) ranker = make_ranker(options.ranker, options.seed);
  Planner p{scene, options, options.search, gp, start, {}, {}, Stage::none, false, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}};
  for (const Body& b : scene.fixed) {
    BodyState s{b.id, true, Polygon::from_points(b.polygon, b.id), Transform(), {}, 0, {}, {}};
    s.now = s.base;
    s.now_d = s.now.to_doubles();
    s.now_box = s.now.bbox();
    p.bodies.push_back(std::move(s));
  }
  for (const Body& b : scene.objects) {
    BodyState s{b.id, false, Polygon::from_points(b.polygon, b.id), Transform(), {}, 0, {}, {}};
    s.now = s.base;
    s.now_d = s.now.to_doubles();
    s.now_box = s.now.bbox();
    p.bodies.push_back(std::move(s));
  }
  const std::vector<BodyState> initial = p.bodies;
  Plan plan;
  auto finish = [&](Plan& out) {
    out.stats = p.stats;
    out.stats.time_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    return out;
  };
  p.reach(Stage::no_grasp);
  for (const Role role : kRoles) {
    const std::vector<Triple> cands = options.brute ? gp.candidates_brute(role) : gp.candidates(role);
    p.stats.candidates += static_cast<long long>(cands.size());
    if (cands.empty()) continue;
    p.reach(Stage::no_placement);
    // Best first, lazily (score descending, candidate index on ties): only
    // what the grasps tried need is scored, when the ranker can bound its scores.
    RankedOrder order(*ranker, gp, role, cands);
    const auto count_ranked = [&] { p.stats.ranked += static_cast<long long>(order.scored()); };
    int tried = 0;
    while (!order.done()) {
      if (tried++ >= options.max_grasps_per_role || p.expired()) break;
      const auto next = order.next();
      ++p.stats.tried;
      p.bodies = initial;
      auto moves = p.try_grasp(role, cands[next->index], next->score);
      if (!moves) continue;
      Plan candidate;
      candidate.solved = true;
      candidate.moves = *moves;
      for (const BodyState& b : p.bodies)
        if (!b.fixed) candidate.final_poses[b.id] = b.X.to_pose();
      if (check_plan(scene, candidate).valid()) {
        if (options.accept && !options.accept(candidate)) continue;  // the caller's own test (e.g. physics): try on
        plan = std::move(candidate);
        count_ranked();
        return finish(plan);
      }
      ++p.stats.checker_rejections;  // rejected by the independent checker (e.g. after rounding): try on
    }
    count_ranked();
    if (p.timed_out) break;
  }
  plan.solved = false;
  plan.reason = p.timed_out ? "time limit" : reason(p.deepest);
  if (!p.timed_out && p.deepest == Stage::unreachable) {
    // The arm's full check says the most; else its last cheap refusal.
    const std::string d = p.arm_detail.empty() ? p.cheap_refusal_text() : p.arm_detail;
    if (!d.empty()) plan.detail = d;
  }
  return finish(plan);
}
}  // namespace

Plan plan_assembly(const Scene& scene, const PlannerOptions& options) {
  const auto start = Clock::now();
  validate(options.search);
  if (!(options.time_limit_s > 0) || !std::isfinite(options.time_limit_s) || options.time_limit_s > 1e9)
    throw InputError(fmt::format("planner time_limit_s must be in (0, 1e9] s (got {})", options.time_limit_s));
  if (!(options.insert_cone_margin >= 0 && options.insert_cone_margin <= 1))
    throw InputError(fmt::format("planner insert_cone_margin must be in [0, 1] (got {})", options.insert_cone_margin));
  // The limit also holds inside the long steps (sampling, enumeration): they
  // poll the deadline and unwind with DeadlineExceeded.
  const Deadline deadline = Deadline::after(options.time_limit_s, start);
  try {
    return plan_within(scene, options, start, deadline);
  } catch (const DeadlineExceeded&) {
    Plan plan;
    plan.solved = false;
    plan.reason = "time limit";
    plan.stats.time_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    return plan;
  }
}

}  // namespace jig::grasp
