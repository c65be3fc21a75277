// Labelled grasps from the analytic quality; scenes from real outlines;
// camera-like contour noise on the features.
#include "jig/grasp/labelling.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "jig/geometry/contact.hpp"
#include "jig/core/error.hpp"
#include "jig/geometry/polygon.hpp"
#include "jig/geometry/transform.hpp"
#include "jig/grasp/ranker.hpp"
#include "smoothing.hpp"

namespace jig::grasp {
namespace {

// Douglas-Peucker on a closed ring: the vertices kept are within `tol` [mm]
// of the dropped ones' chain. Hand-written because a jittered dense ring often
// crosses itself, and CGAL's simplifier (geometry/simplify.hpp, which vision
// uses on its contours) needs a simple polygon; measuring needs no simplicity.
// Not boost::geometry::simplify either: it cannot give the same output. On a
// ring (Boost 1.74, simplify_ring) it starts at the vertex farthest from
// vertex 0 and splits its closed chain at the vertex farthest from that one,
// so vertex 0 need not be kept, while this one always keeps vertex 0 and its
// farthest vertex (the two anchors below); Boost also retries other starting
// points, or returns an empty ring, when the simplified area changes sign,
// where this one returns the input when fewer than 3 vertices remain. The
// kept vertices, and so the noisy contours, the labels and the models
// trained on them, would change.
void dp_chain(const std::vector<Vec2d>& p, std::size_t i, std::size_t j, double tol, std::vector<char>& keep) {
  const std::size_t n = p.size();
  const Vec2d a = p[i % n], b = p[j % n];
  const Vec2d ab = b - a;
  const double l = ab.norm();
  double worst = -1;
  std::size_t w = i;
  for (std::size_t k = i + 1; k < j; ++k) {
    const Vec2d ak = p[k % n] - a;
    const double d = l > 0 ? std::abs(ab.cross(ak)) / l : ak.norm();
    if (d > worst) worst = d, w = k;
  }
  if (worst > tol) {
    keep[w % n] = 1;
    dp_chain(p, i, w, tol, keep);
    dp_chain(p, w, j, tol, keep);
  }
}

std::vector<Vec2d> simplify_ring(const std::vector<Vec2d>& p, double tol) {
  const std::size_t n = p.size();
  if (n < 4) return p;
  // Anchors: vertex 0 and the vertex farthest from it; each half simplified.
  std::size_t far = 0;
  for (std::size_t k = 1; k < n; ++k)
    if ((p[k] - p[0]).norm() > (p[far] - p[0]).norm()) far = k;
  std::vector<char> keep(n, 0);
  keep[0] = keep[far] = 1;
  dp_chain(p, 0, far, tol, keep);
  dp_chain(p, far, n, tol, keep);
  std::vector<Vec2d> out;
  for (std::size_t k = 0; k < n; ++k)
    if (keep[k]) out.push_back(p[k]);
  return out.size() >= 3 ? out : p;
}

// A noisy dense copy of a CCW boundary (as a camera contour would give):
// resampled every `step` mm, each point moved by N(0, sigma) in x and y.
struct NoisyContour {
  std::vector<Vec2d> pts;
  std::vector<double> start;     // arc length at each vertex
  std::vector<Vec2d> unit_in;    // inward unit normal of each edge
  double perimeter = 0;

  NoisyContour(const std::vector<Vec2d>& ccw, double step, double sigma, double simplify, std::mt19937_64& rng) {
    std::normal_distribution<double> noise(0.0, sigma);
    for (std::size_t i = 0; i < ccw.size(); ++i) {
      const Vec2d a = ccw[i], b = ccw[(i + 1) % ccw.size()];
      const double len = (b - a).norm();
      const int k = std::max(1, static_cast<int>(std::ceil(len / step)));
      for (int j = 0; j < k; ++j) {
        const Vec2d p = a + (b - a) * (static_cast<double>(j) / k);
        pts.push_back({p.x + noise(rng), p.y + noise(rng)});
      }
    }
    if (simplify > 0) pts = simplify_ring(pts, simplify);
    finish();
  }

  // An outline measured elsewhere (a camera), used as it is.
  explicit NoisyContour(std::vector<Vec2d> ring) : pts(std::move(ring)) { finish(); }

  void finish() {
    start.assign(pts.size() + 1, 0.0);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Vec2d d = pts[(i + 1) % pts.size()] - pts[i];
      start[i + 1] = start[i] + d.norm();
      const double l = d.norm();
      unit_in.push_back(l > 0 ? Vec2d{-d.y / l, d.x / l} : Vec2d{0, 0});
    }
    perimeter = start.back();
  }

  // Nearest point on the contour to x, with its normal (edge or smoothed over +-radius of arc).
  std::pair<Vec2d, Vec2d> measure(Vec2d x, double radius) const {
    double best = INFINITY, best_arc = 0;
    std::size_t best_e = 0;
    Vec2d best_p{};
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Vec2d a = pts[i], b = pts[(i + 1) % pts.size()];
      const Vec2d ab = b - a;
      const double l2 = ab.dot(ab);
      const double t = l2 > 0 ? std::clamp((x - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
      const Vec2d q = a + ab * t;
      const double d = (x - q).norm();
      if (d < best) best = d, best_e = i, best_p = q, best_arc = start[i] + t * std::sqrt(l2);
    }
    if (radius <= 0) return {best_p, unit_in[best_e]};
    const Vec2d acc = detail::smoothed_normal_sum(start, unit_in, best_arc, radius);
    const double l = acc.norm();
    return {best_p, l > 0 ? Vec2d{acc.x / l, acc.y / l} : unit_in[best_e]};
  }
};

}  // namespace

std::vector<LabelledGrasp> label_scene(const Scene& scene, const LabelOptions& o, LabelStats* stats) {
  GraspOptions go;
  go.sampling.spacing = o.spacing;
  // Labels compare a clean and a noisy contour sample by sample: only the
  // boundary samples, which both have (hull vertices move with the noise).
  go.hull_vertex_supports = false;
  const GraspProblem g = GraspProblem::from_scene(scene, go);
  std::mt19937_64 rng(o.seed);
  // Separate stream for the noise: the same seed labels the same triples with or without noise.
  std::mt19937_64 noise_rng(o.seed ^ 0x6a09e667f3bcc909ULL);
  std::vector<NoisyContour> noisy;
  const bool measured = !o.measured[0].empty() || !o.measured[1].empty();
  if (measured) {
    if (o.noise_sigma > 0) throw InputError("labels: measured outlines and contour noise are exclusive");
    for (int ob = 0; ob < 2; ++ob) {
      if (o.measured[ob].size() < 3)
        throw InputError(fmt::format("labels: measured outline of object {} has {} points (needs >= 3)", ob,
                                     o.measured[ob].size()));
      noisy.emplace_back(o.measured[ob]);
    }
  } else if (o.noise_sigma > 0)
    for (int ob = 0; ob < 2; ++ob) noisy.emplace_back(g.polygon(ob), o.noise_step, o.noise_sigma, o.simplify_tolerance, noise_rng);
  std::array<std::vector<std::uint32_t>, 2> free, reach;
  for (int ob = 0; ob < 2; ++ob)
    for (std::uint32_t i = 0; i < g.samples(ob).size(); ++i) {
      if (g.finger_free(ob, i)) free[ob].push_back(i);
      if (g.support_reachable(ob, i)) reach[ob].push_back(i);
    }
  const std::size_t quota = static_cast<std::size_t>(std::max(1, o.per_scene / 2));
  std::size_t good = 0, bad = 0, tried = 0;
  std::vector<LabelledGrasp> out;
  const std::size_t max_tries = 400 * static_cast<std::size_t>(std::max(1, o.per_scene));
  for (std::size_t attempt = 0; attempt < max_tries && (good < quota || bad < quota); ++attempt) {
    const Role role = static_cast<Role>(rng() % 2);
    const int h = GraspProblem::held_object(role), s = GraspProblem::supported_object(role);
    if (free[h].size() < 2 || reach[s].empty()) continue;
    std::uint32_t i = free[h][rng() % free[h].size()], j = free[h][rng() % free[h].size()];
    if (i == j) continue;
    if (i > j) std::swap(i, j);
    if (!g.opening_ok(h, i, j)) continue;
    const std::uint32_t k = reach[s][rng() % reach[s].size()];
    if (!g.fingers_clear_of_support(h, i, j, k)) continue;
    const Triple t{i, j, k};
    ++tried;
    const bool ok = g.force_closed(role, t) && g.epsilon(role, t) >= o.epsilon_min;
    if (ok ? good >= quota : bad >= quota) continue;
    LabelledGrasp r{g.grasp(role, t), ok ? 1 : -1};
    if (!noisy.empty()) {
      const int owners[3] = {h, h, s};
      for (int c = 0; c < 3; ++c) {
        const auto [p, n] = noisy[owners[c]].measure(r.grasp.p[c], o.smoothing_radius);
        r.grasp.p[c] = p;
        r.grasp.n[c] = n;
      }
      if (r.grasp.p[0] == r.grasp.p[1] || r.grasp.p[1] == r.grasp.p[2] || r.grasp.p[0] == r.grasp.p[2]) continue;
    }
    (ok ? good : bad)++;
    out.push_back(r);
  }
  if (stats) stats->good += good, stats->bad += bad, stats->tried += tried;
  return out;
}

namespace {
// Puts one candidate first: score 1 for (role, triple), 0 for every other.
class PinnedRanker final : public Ranker {
 public:
  PinnedRanker(Role role, Triple t) : role_(role), t_(t) {}
  std::vector<double> score(const GraspProblem&, Role role, std::span<const Triple> triples) const override {
    std::vector<double> s(triples.size(), 0.0);
    if (role == role_)
      for (std::size_t i = 0; i < triples.size(); ++i)
        if (triples[i] == t_) s[i] = kPinnedScore;
    return s;
  }
  std::string name() const override { return "pinned"; }
  static constexpr double kPinnedScore = 1.0;

 private:
  Role role_;
  Triple t_;
};
}  // namespace

std::vector<DrawnGrasp> draw_candidates(const Scene& scene, const GraspOptions& options, int count, std::uint64_t seed) {
  const GraspProblem g = GraspProblem::from_scene(scene, options);
  std::array<std::vector<Triple>, 2> left{g.candidates(Role::fingers_on_a), g.candidates(Role::fingers_on_b)};
  std::mt19937_64 rng(seed);
  std::vector<DrawnGrasp> out;
  while (static_cast<int>(out.size()) < count && !(left[0].empty() && left[1].empty())) {
    // A role with candidates left, uniformly; then one of its candidates, without replacement.
    const std::size_t r = left[0].empty() ? 1 : left[1].empty() ? 0 : rng() % 2;
    auto& v = left[r];
    const std::size_t i = rng() % v.size();
    const Role role = kRoles[r];
    out.push_back({role, v[i], g.grasp(role, v[i])});
    v[i] = v.back();
    v.pop_back();
  }
  return out;
}

Plan plan_with_grasp(const Scene& scene, const DrawnGrasp& drawn, const PlannerOptions& options) {
  PlannerOptions o = options;
  o.ranker_instance = std::make_shared<PinnedRanker>(drawn.role, drawn.triple);
  o.max_grasps_per_role = 1;
  const auto outer = options.accept;
  // The first grasp of the other role (tried when that role comes first) has score 0: not this grasp's plan.
  o.accept = [outer](const Plan& p) {
    const bool pinned = !p.moves.empty() && p.moves.back().role == MoveRole::insert && p.moves.back().score &&
                        *p.moves.back().score == PinnedRanker::kPinnedScore;
    return pinned && (!outer || outer(p));
  };
  return plan_assembly(scene, o);
}

std::array<std::vector<Vec2d>, 2> assembled_outlines(const Scene& scene) {
  GraspOptions go;
  go.hull_vertex_supports = false;
  const GraspProblem g = GraspProblem::from_scene(scene, go);
  return {g.polygon(0), g.polygon(1)};
}

std::vector<Scene> scenes_from_outlines(const std::vector<std::vector<Vec2d>>& outlines,
                                        const std::vector<std::string>& names, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Scene> out;
  if (outlines.size() < 2) return out;
  auto normalised = [](const std::vector<Vec2d>& p, double size, Vec2d at) {
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
    for (Vec2d v : p) x0 = std::min(x0, v.x), y0 = std::min(y0, v.y), x1 = std::max(x1, v.x), y1 = std::max(y1, v.y);
    const double s = size / std::max(x1 - x0, y1 - y0);
    std::vector<Vec2d> q;
    for (Vec2d v : p) q.push_back({at.x + (v.x - (x0 + x1) / 2) * s, at.y + (v.y - (y0 + y1) / 2) * s});
    return q;
  };
  for (int attempt = 0; attempt < 20 * count && static_cast<int>(out.size()) < count; ++attempt) {
    const std::size_t ia = rng() % outlines.size();
    std::size_t ib = rng() % outlines.size();
    if (ib == ia) ib = (ib + 1) % outlines.size();
    const double sa = 40 + 60 * u(rng), sb = 40 + 60 * u(rng);
    const Vec2d cb{250, 0};
    const auto pa = normalised(outlines[ia], sa, {0, 0});
    const auto pb = normalised(outlines[ib], sb, cb);
    try {
      const Polygon A = Polygon::from_points(pa, names[ia]);
      const Polygon B = Polygon::from_points(pb, names[ib]);
      // b rotated by theta about its centre, its centre put at distance D along u, then
      // slid back along -u until it touches a, then `depth` further (overlap allowed).
      const double theta = 2 * std::numbers::pi * u(rng), phi = 2 * std::numbers::pi * u(rng);
      const Vec2d dir{std::cos(phi), std::sin(phi)};
      const double D = sa + sb + 20;
      const Pose2d rot{0, 0, theta};
      const Vec2d rc = rot.apply(cb);
      const Pose2d start{dir.x * D - rc.x, dir.y * D - rc.y, theta};
      const Polygon Bs = Transform::from_pose(start).apply(B);
      const std::vector<Polygon> obstacles{A};
      const ContactResult c = translate_until_contact(Bs, obstacles, to_exact_vector(dir * -1.0));
      if (c.status != ContactStatus::contact) continue;
      const double depth = u(rng) < 0.5 ? 0.0 : 0.15 * std::min(sa, sb) * u(rng);
      const double t = CGAL::to_double(c.t) + depth;
      Scene s;
      s.fixed.push_back(Body{"wall", {{-400, -400}, {600, -400}, {600, -385}, {-400, -385}}});
      // Object ids are the outline names ("albano#3", "Bone-1").
      s.objects.push_back(Body{names[ia], A.to_doubles()});
      s.objects.push_back(Body{names[ib], B.to_doubles()});
      s.goal = Goal{names[ia], names[ib], Pose2d{start.tx - dir.x * t, start.ty - dir.y * t, theta}, std::nullopt, true};
      s.support = "wall";
      s.gripper.max_opening = 20 + 50 * u(rng);
      s.gripper.min_opening = 0;
      s.gripper.finger_radius = 2 + 2 * u(rng);
      // One gripper and support material for all scenes (the spec defaults), as
      // with one robot: the labels then depend on the contact geometry only.
      s.gripper.friction = 0.5;
      s.support_friction = 0.4;
      out.push_back(std::move(s));
    } catch (const InvalidPolygon&) {
      continue;  // an outline that is not simple once scaled: skipped
    }
  }
  return out;
}

}  // namespace jig::grasp
