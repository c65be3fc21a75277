#include "jig/pair/pair.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>

#include "jig/core/deadline.hpp"
#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"
#include "jig/core/json_fields.hpp"
#include "jig/geometry/scene_io.hpp"
#include "match.hpp"
#include "verify.hpp"

namespace jig::pair {
namespace {

using detail::Piece;
using detail::Score;
using detail::ScoreParams;
using detail::Shape;

constexpr double kPi = std::numbers::pi;
// Overlap area below this counts as none [mm^2] (half the spec's area tolerance, 1e-6 mm^2:
// what rounding the cut parts' vertices to doubles leaves).
constexpr double kNoOverlapArea = 5e-7;
// Two candidate poses closer than these are one [mm], [rad].
constexpr double kSamePoseDistance = 0.3, kSamePoseAngle = 0.01;
// Candidate poses checked exactly per object pair, best score first.
constexpr std::size_t kRefinedPerPair = 4;
// Candidate poses scored in full per object pair, best coarse contact first.
constexpr std::size_t kFullScoredPerPair = 16;
// ... and further ones laying pieces of equal length on each other.
constexpr std::size_t kWholeScoredPerPair = 48;
// Weight of a mate's contact when its worst joint turns by 20 degrees or more.
constexpr double kJointFloor = 0.1;
// Share of a mate's score that the compactness of the union (area / convex hull area) weighs.
constexpr double kCompactWeight = 0.1;
// Distinct mates kept per object pair.
constexpr std::size_t kMatesPerPair = 2;

// Pieces of unequal length within this ratio also propose the midpoint-aligned pose.
constexpr double kNearlyEqual = 0.8;

double angle_of(Vec2d v) { return std::atan2(v.y, v.x); }

Vec2d rotated(double theta, Vec2d v) { return Pose2d{0, 0, theta}.apply(v); }

double wrap_angle(double a) {
  a = std::fmod(a + kPi, 2 * kPi);
  if (a < 0) a += 2 * kPi;
  return a - kPi;
}

// Poses placing b so that b's piece u -> v lies on a's piece p -> q reversed.
void piece_poses(const Piece& pa, const Piece& pb, bool equal, bool traced, std::vector<Pose2d>* out) {
  const double theta = wrap_angle(angle_of(pa.p - pa.q) - angle_of(pb.q - pb.p));
  auto through = [&](Vec2d from_b, Vec2d to_a) {
    const Vec2d r = rotated(theta, from_b);
    out->push_back({to_a.x - r.x, to_a.y - r.y, theta});
  };
  if (equal) {
    through((pb.p + pb.q) * 0.5, (pa.p + pa.q) * 0.5);
  } else {
    through(pb.p, pa.q);  // b's piece start on a's piece end
    through(pb.q, pa.p);
    // Traced outlines (joints judged past the rounded corners): nearly equal pieces, whose ends
    // the tracing rounded off a little each, propose their midpoints' pose too.
    if (traced && std::min(pa.length, pb.length) >= kNearlyEqual * std::max(pa.length, pb.length))
      through((pb.p + pb.q) * 0.5, (pa.p + pa.q) * 0.5);
  }
}

bool same_pose(const Pose2d& x, const Pose2d& y, Vec2d c_b) {
  return std::abs(wrap_angle(x.theta - y.theta)) < kSamePoseAngle && (x.apply(c_b) - y.apply(c_b)).norm() < kSamePoseDistance;
}

std::vector<Vec2d> placed(const Pose2d& X, const std::vector<Vec2d>& ring) {
  std::vector<Vec2d> out;
  out.reserve(ring.size());
  for (Vec2d p : ring) out.push_back(X.apply(p));
  return out;
}

// Area [mm^2] of the convex hull of both rings (Andrew's monotone chain; doubles, for a score).
double hull_area(const std::vector<Vec2d>& r1, const std::vector<Vec2d>& r2) {
  std::vector<Vec2d> p(r1);
  p.insert(p.end(), r2.begin(), r2.end());
  std::sort(p.begin(), p.end(), [](Vec2d a, Vec2d b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  std::vector<Vec2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && (h[k - 1] - h[k - 2]).cross(p[i] - h[k - 2]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && (h[k - 1] - h[k - 2]).cross(p[i - 1] - h[k - 2]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  double a2 = 0;
  for (std::size_t i = 0; i + 1 < k; ++i) a2 += h[i].cross(h[i + 1]);
  return std::abs(a2) / 2;
}

// Mean outward normal of a where b's samples touch it (the way to back b off).
Vec2d contact_normal(const Shape& a, const Shape& b, const Pose2d& X_ab, double tolerance) {
  Vec2d sum{0, 0};
  for (const detail::Sample& s : b.samples) {
    const auto nb = detail::near_boundary(a, X_ab.apply(s.p));
    if (nb && nb->distance <= tolerance) sum = sum + a.normal[nb->edge] * s.weight;
  }
  return sum.norm() > 0 ? unit(sum) : Vec2d{0, 0};
}

// ---- insertion guesses ----------------------------------------------------

struct Axis {
  Vec2d c, u;         // centroid, unit axis [mm]
  double s0 = 0, s1 = 0;  // extent along u (relative to c) [mm]
  double width = 0;   // largest width across the axis [mm]
};

// Total length of the polygon's intersection with the line {x : (x - c).u = s}.
double width_at(const std::vector<Vec2d>& ring, const Axis& ax, double s) {
  const Vec2d w{-ax.u.y, ax.u.x};
  std::vector<double> ts;
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2d p = ring[i] - ax.c, q = ring[(i + 1) % n] - ax.c;
    const double sp = p.dot(ax.u) - s, sq = q.dot(ax.u) - s;
    if ((sp > 0) == (sq > 0)) continue;
    const double t = sp / (sp - sq);
    ts.push_back((p + (q - p) * t).dot(w));
  }
  std::sort(ts.begin(), ts.end());
  double total = 0;
  for (std::size_t k = 0; k + 1 < ts.size(); k += 2) total += ts[k + 1] - ts[k];
  return total;
}

Axis principal_axis(const Shape& s) {
  // Second moments of the area about the centroid (triangle fan from the centroid).
  double ixx = 0, iyy = 0, ixy = 0;
  const std::size_t n = s.ring.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2d p = s.ring[i] - s.centroid, q = s.ring[(i + 1) % n] - s.centroid;
    const double w = p.cross(q);
    ixx += w * (p.y * p.y + p.y * q.y + q.y * q.y);
    iyy += w * (p.x * p.x + p.x * q.x + q.x * q.x);
    ixy += w * (p.x * q.y + 2 * p.x * p.y + 2 * q.x * q.y + q.x * p.y);
  }
  // Direction of the largest spread: the eigenvector of [[iyy, ixy/2],[ixy/2, ixx]] (up to
  // the common factors, which do not change the direction).
  const double a = iyy, b = ixy / 2, d = ixx;
  const double phi = 0.5 * std::atan2(2 * b, a - d);
  Axis ax{s.centroid, {std::cos(phi), std::sin(phi)}};
  ax.s0 = 1e300, ax.s1 = -1e300;
  for (Vec2d p : s.ring) {
    const double t = (p - ax.c).dot(ax.u);
    ax.s0 = std::min(ax.s0, t), ax.s1 = std::max(ax.s1, t);
  }
  for (int k = 1; k < 40; ++k) ax.width = std::max(ax.width, width_at(s.ring, ax, ax.s0 + (ax.s1 - ax.s0) * k / 40.0));
  return ax;
}

struct EndWidth {
  double max = 0, mean = 0;  // over the first `depth` from the end [mm]
};

EndWidth end_width(const std::vector<Vec2d>& ring, const Axis& ax, bool low_end, double depth) {
  EndWidth e;
  const int k = 12;
  for (int i = 1; i <= k; ++i) {
    const double t = depth * i / (k + 1.0);
    const double w = width_at(ring, ax, low_end ? ax.s0 + t : ax.s1 - t);
    e.max = std::max(e.max, w), e.mean += w / k;
  }
  return e;
}

std::optional<Proposal> insertion_guess(const Body& A, const Shape& sa, const Axis& xa, const Body& B, const Shape& sb,
                                        const Axis& xb, const PairOptions& o) {
  const double la = xa.s1 - xa.s0, lb = xb.s1 - xb.s0;
  if (xa.width <= 0 || xb.width <= 0 || la / xa.width < o.min_elongation || lb / xb.width < o.min_elongation)
    return std::nullopt;
  const double depth = o.insert_depth_fraction * la;
  if (depth >= lb) return std::nullopt;
  std::optional<Proposal> best;
  for (bool a_low : {true, false})
    for (bool b_low : {true, false}) {
      const EndWidth wa = end_width(sa.ring, xa, a_low, depth), wb = end_width(sb.ring, xb, b_low, depth);
      if (wa.mean <= 0) continue;
      const double ratio = wb.max / wa.mean;
      if (ratio < o.min_width_ratio || ratio > o.max_width_ratio) continue;
      const double mid = (o.min_width_ratio + o.max_width_ratio) / 2, half = (o.max_width_ratio - o.min_width_ratio) / 2;
      // Fit in (0, 0.6], a receiver shorter than the inserted part 0.3, the narrower end of b 0.1.
      const double score = 0.6 * (1.0 - 0.9 * std::abs(ratio - mid) / half) + (la < lb ? 0.3 : 0.0) +
                           0.1 * std::clamp(1.0 - wb.mean / std::max(wb.max, 1e-12), 0.0, 1.0);
      if (best && score <= best->score) continue;
      // a's end point on its axis and the way into a; b's end point and the way out of b.
      const Vec2d ea = xa.c + xa.u * (a_low ? xa.s0 : xa.s1), into_a = a_low ? xa.u : xa.u * -1.0;
      const Vec2d eb = xb.c + xb.u * (b_low ? xb.s0 : xb.s1), out_b = b_low ? xb.u * -1.0 : xb.u;
      const double theta = wrap_angle(angle_of(into_a) - angle_of(out_b));
      const Vec2d target = ea + into_a * depth, r = rotated(theta, eb);
      Proposal p;
      p.a = A.id, p.b = B.id;
      p.relative = {target.x - r.x, target.y - r.y, theta};
      p.kind = ProposalKind::insertion_guess;
      p.overlap = true;
      p.score = std::clamp(score, 1e-6, 1.0);
      p.note = fmt::format(
          "guess: no mating contour in a top view; {}'s end ({:.1f} mm wide) inserted {:.1f} mm into {}'s end ({:.1f} mm "
          "wide)",
          B.id, wb.max, depth, A.id, wa.mean);
      best = p;
    }
  return best;
}

void check_options(const PairOptions& o) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0) || !std::isfinite(v)) throw InputError(fmt::format("pairing option {} must be > 0, got {}", name, v));
  };
  positive(o.sample_spacing, "sample_spacing");
  positive(o.contact_tolerance, "contact_tolerance");
  positive(o.normal_tolerance, "normal_tolerance");
  positive(o.merge_tolerance, "merge_tolerance");
  positive(o.min_piece_length, "min_piece_length");
  positive(o.min_contact, "min_contact");
  positive(o.min_partial_length, "min_partial_length");
  positive(o.insert_depth_fraction, "insert_depth_fraction");
  positive(o.time_limit_s, "time_limit_s");
  if (!(o.joint_reach >= 0) || !std::isfinite(o.joint_reach))
    throw InputError(fmt::format("pairing option joint_reach must be >= 0, got {}", o.joint_reach));
  if (o.top == 0) throw InputError("pairing option top must be >= 1, got 0");
  if (!(o.min_width_ratio < o.max_width_ratio))
    throw InputError(fmt::format("pairing width ratios: need min < max, got {} and {}", o.min_width_ratio, o.max_width_ratio));
}

}  // namespace

const char* to_string(ProposalKind kind) { return kind == ProposalKind::mate ? "mate" : "insertion_guess"; }

PairResult propose(const std::vector<Body>& objects, const PairOptions& o) {
  check_options(o);
  const auto t0 = std::chrono::steady_clock::now();
  const Deadline deadline = Deadline::after(o.time_limit_s, t0);
  PairResult result;
  PairStats& st = result.stats;
  st.objects = objects.size();
  std::vector<Shape> shapes;
  shapes.reserve(objects.size());
  for (const Body& b : objects) {
    shapes.push_back(detail::make_shape(b.polygon, o.sample_spacing, o.merge_tolerance, 2 * o.contact_tolerance));
    st.vertices += b.polygon.size();
    for (const Piece& p : shapes.back().pieces) st.pieces += p.length >= o.min_piece_length ? 1 : 0;
  }
  ScoreParams coarse;
  coarse.tolerance = o.contact_tolerance;
  coarse.cos_opposed = std::cos(o.normal_tolerance);
  coarse.joint_reach = o.joint_reach;

  // The pieces that propose poses: long enough, the longest kMaxPiecesPerObject of each object.
  // The single edges of merged pieces propose too: a cut that ends a hair from a vertex of the
  // outline is merged with the hair-long edge, and only the edge itself lies exactly on its mate.
  std::vector<std::vector<const Piece*>> proposing(shapes.size());
  std::vector<std::vector<Piece>> edge_pieces(shapes.size());
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    const Shape& sh = shapes[i];
    const std::size_t n = sh.ring.size();
    for (std::size_t e = 0; e < n; ++e) {
      const Piece& whole = sh.pieces[sh.piece_of_edge[e]];
      const Vec2d p = sh.ring[e], q = sh.ring[(e + 1) % n];
      if (whole.first == whole.last || (whole.first == e && whole.last == (e + 1) % n)) continue;  // the piece is this edge
      if ((q - p).norm() >= o.min_piece_length) edge_pieces[i].push_back({e, (e + 1) % n, p, q, (q - p).norm()});
    }
    for (const Piece& p : sh.pieces)
      if (p.length >= o.min_piece_length) proposing[i].push_back(&p);
    for (const Piece& p : edge_pieces[i]) proposing[i].push_back(&p);
    std::stable_sort(proposing[i].begin(), proposing[i].end(), [](const Piece* x, const Piece* y) { return x->length > y->length; });
    if (proposing[i].size() > kMaxPiecesPerObject) proposing[i].resize(kMaxPiecesPerObject);
  }
  std::vector<Proposal> mates;
  for (std::size_t i = 0; i < objects.size() && !st.timed_out; ++i)
    for (std::size_t j = i + 1; j < objects.size() && !st.timed_out; ++j) {
      // a: the larger (it goes against the support first; the planner tries both roles).
      const bool i_is_a = shapes[i].area >= shapes[j].area;
      const std::size_t ia = i_is_a ? i : j, ib = i_is_a ? j : i;
      const Shape &A = shapes[ia], &B = shapes[ib];
      std::vector<Pose2d> poses;
      std::vector<char> whole;  // the pose lays two pieces of equal length on each other
      for (const Piece* ppa : proposing[ia]) {
        const Piece& pa = *ppa;
        for (const Piece* ppb : proposing[ib]) {
          const Piece& pb = *ppb;
          const bool equal =
              std::abs(pa.length - pb.length) <= o.length_tolerance * std::max(pa.length, pb.length) + o.contact_tolerance;
          if (equal || std::min(pa.length, pb.length) >= o.min_partial_length) piece_poses(pa, pb, equal, o.joint_reach > 0, &poses);
          whole.resize(poses.size(), equal ? 1 : 0);
        }
      }
      st.hypotheses += poses.size();
      // Coarse pass (early exit on penetration), then the full score of the survivors:
      // contact weighted by coverage, times the joints' smoothness (a clean break
      // continues the outline).
      struct Scored {
        Pose2d X;
        Score s;
        double score;
      };
      std::vector<Scored> cands;
      std::vector<Pose2d> seen;  // poses scored in full
      ScoreParams full = coarse;
      full.details = true;
      struct Coarse {
        Pose2d X;
        double contact;
        bool whole;
      };
      std::vector<Coarse> coarse_kept;
      for (std::size_t h = 0; h < poses.size(); ++h) {
        if (h % 256 == 0 && deadline.expired()) {
          st.timed_out = true;
          break;
        }
        const Pose2d& X0 = poses[h];
        ScoreParams p = coarse;
        p.max_penetration = std::max(1.0, 0.05 * std::min(A.perimeter, B.perimeter));
        if (const Score s = detail::score_pose(A, B, X0, p); s.complete && s.contact >= o.min_contact)
          coarse_kept.push_back({X0, s.contact - 2 * s.penetration, whole[h] != 0});
      }
      std::stable_sort(coarse_kept.begin(), coarse_kept.end(), [](const Coarse& x, const Coarse& y) { return x.contact > y.contact; });
      // The longest contacts, and every pose from pieces of equal length (a clean break's
      // pieces are equal; its contact may be short against long flush faces elsewhere).
      std::size_t scored = 0;
      for (const Coarse& ck : coarse_kept) {
        if (scored >= kFullScoredPerPair + (ck.whole ? kWholeScoredPerPair : 0)) continue;
        // Near-duplicate poses from unequal pieces are scored once; every pose laying equal
        // pieces on each other is scored (one of several nearby ones is exact for a clean break).
        if (!ck.whole && std::any_of(seen.begin(), seen.end(), [&](const Pose2d& y) { return same_pose(ck.X, y, B.centroid); }))
          continue;
        seen.push_back(ck.X);
        ++scored;
        Pose2d X = ck.X;
        Score s = detail::score_pose(A, B, X, full);
        const Pose2d Xr = detail::refine_pose(A, B, X, coarse);
        if (const Score sr = detail::score_pose(A, B, Xr, full);
            sr.weighted > s.weighted + 1e-9 && sr.penetration <= s.penetration + 1e-9)
          X = Xr, s = sr;
        // A mate needs enough contact once weighted by coverage and by its worst joint (a
        // break through a corner of the whole outline leaves a joint that turns: kept, at a tenth).
        const double mated = s.weighted * (kJointFloor + (1 - kJointFloor) * s.joints);
        if (mated < o.min_contact) continue;
        // Ties (a Z cut laid either way) go to the more compact union: a break put back
        // restores the outline, a wrong pose sticks out.
        const double compact = (A.area + B.area) / std::max(hull_area(A.ring, placed(X, B.ring)), 1e-12);
        cands.push_back({X, s, 1.0 + mated * (1 - kCompactWeight + kCompactWeight * std::min(1.0, compact))});
      }
      std::stable_sort(cands.begin(), cands.end(), [](const Scored& x, const Scored& y) { return x.score > y.score; });
      std::vector<Proposal> kept;
      std::size_t checked = 0;
      for (const Scored& c : cands) {
        if (checked >= kRefinedPerPair || kept.size() >= kMatesPerPair) break;
        Pose2d X = c.X;
        const Score& s = c.s;
        if (std::any_of(kept.begin(), kept.end(), [&](const Proposal& k) { return same_pose(k.relative, X, B.centroid); }))
          continue;
        ++checked;
        // Exact check: a ∩ T_rel(b) no larger than allowed; backed off along the contact
        // normal until it is none (the planner needs disjoint interiors for overlap false).
        ++st.verified;
        double area = 0;
        try {
          area = detail::exact_overlap_area(A.ring, placed(X, B.ring));
          if (area > o.max_overlap_area * s.contact) continue;
          // Back off: the push doubles until the interiors are disjoint, then bisection
          // brings the gap down to within a sixty-fourth of the last step.
          const Vec2d n = area > kNoOverlapArea ? contact_normal(A, B, X, o.contact_tolerance) : Vec2d{0, 0};
          if (n.norm() > 0) {
            auto moved = [&](double d) { return Pose2d{X.tx + n.x * d, X.ty + n.y * d, X.theta}; };
            double lo = 0, hi = 1.5 * area / std::max(s.contact, 1e-9) + 1e-9;
            double hi_area = detail::exact_overlap_area(A.ring, placed(moved(hi), B.ring));
            // At most two contact tolerances: beyond, b is not backing off a noisy contact but
            // sliding out of a fit (a peg's sides), and the pose is refused.
            for (int k = 0; k < 24 && hi_area > kNoOverlapArea && hi < 2 * o.contact_tolerance; ++k) {
              lo = hi, hi = std::min(2 * hi, 2 * o.contact_tolerance);
              hi_area = detail::exact_overlap_area(A.ring, placed(moved(hi), B.ring));
            }
            for (int k = 0; k < 6 && hi_area <= kNoOverlapArea; ++k) {
              const double mid = (lo + hi) / 2;
              const double mid_area = detail::exact_overlap_area(A.ring, placed(moved(mid), B.ring));
              if (mid_area <= kNoOverlapArea) hi = mid, hi_area = mid_area;
              else lo = mid;
            }
            X = moved(hi);
            area = hi_area;
          }
        } catch (const InvalidPolygon&) {
          continue;  // b's vertices rounded into a non-simple ring: not a usable pose
        }
        if (area > kNoOverlapArea) continue;
        Proposal p;
        p.a = objects[ia].id, p.b = objects[ib].id;
        p.relative = X;
        p.kind = ProposalKind::mate;
        p.overlap = false;
        p.contact = s.contact;
        p.overlap_area = area;
        p.score = c.score;
        p.note = fmt::format("mate: {:.1f} mm of boundary in contact ({:.0f}% covered on both), ends {:.0f}% smooth",
                             s.contact, 100 * s.weighted / std::max(s.contact, 1e-12), 100 * s.joints);
        kept.push_back(p);
      }
      for (Proposal& p : kept) mates.push_back(std::move(p));
    }

  std::vector<Proposal> all = std::move(mates);
  if (o.insertion_guesses) {
    std::vector<Axis> axes;
    for (const Shape& s : shapes) axes.push_back(principal_axis(s));
    for (std::size_t i = 0; i < objects.size() && !st.timed_out; ++i)
      for (std::size_t j = 0; j < objects.size() && !st.timed_out; ++j) {
        if (j % 64 == 0 && deadline.expired()) st.timed_out = true;
        if (i != j && !st.timed_out)
          if (auto g = insertion_guess(objects[i], shapes[i], axes[i], objects[j], shapes[j], axes[j], o))
            all.push_back(std::move(*g));
      }
  }
  std::stable_sort(all.begin(), all.end(), [](const Proposal& x, const Proposal& y) {
    if (x.score != y.score) return x.score > y.score;
    return std::tie(x.a, x.b) < std::tie(y.a, y.b);
  });
  if (all.size() > o.top) all.resize(o.top);
  result.proposals = std::move(all);
  st.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

Scene choose_support(const Scene& scene, const std::optional<std::string>& support_id) {
  Scene out = scene;
  auto is_fixed = [&](const std::string& id) {
    return std::any_of(out.fixed.begin(), out.fixed.end(), [&](const Body& b) { return b.id == id; });
  };
  std::optional<std::size_t> pick;
  if (support_id) {
    if (is_fixed(*support_id)) {
      out.support = *support_id;
      return out;
    }
    for (std::size_t i = 0; i < out.objects.size(); ++i)
      if (out.objects[i].id == *support_id) pick = i;
    if (!pick) throw InputError(fmt::format("--support {}: no such body in the scene", *support_id));
  } else {
    if (out.support || !out.fixed.empty()) return out;
    if (out.objects.size() < 3)
      throw InputError(fmt::format("no support: the scene has no fixed body and {} object{} (a support and a pair need three)",
                                   out.objects.size(), out.objects.size() == 1 ? "" : "s"));
    double best_area = -1;
    for (std::size_t i = 0; i < out.objects.size(); ++i) {
      const Body& b = out.objects[i];
      double a2 = 0;
      for (std::size_t k = 0; k < b.polygon.size(); ++k) a2 += b.polygon[k].cross(b.polygon[(k + 1) % b.polygon.size()]);
      if (std::abs(a2) > best_area) best_area = std::abs(a2), pick = i;
    }
  }
  out.fixed.push_back(out.objects[*pick]);
  out.support = out.objects[*pick].id;
  out.objects.erase(out.objects.begin() + static_cast<std::ptrdiff_t>(*pick));
  return out;
}

Scene with_goal(const Scene& scene, const Proposal& p) {
  Scene out = scene;
  out.goal = Goal{};
  out.goal.a = p.a;
  out.goal.b = p.b;
  out.goal.relative = p.relative;
  out.goal.overlap = p.overlap;
  return out;
}

Scene read_scene_for_pairing(const std::string& path, std::vector<std::string>* warnings) {
  // Read once (`-` is stdin), then parsed as text under the file's name.
  const std::string text = read_file(path, kMaxInputFileBytes);
  const std::string source = display_name(path);
  // A scene without a goal gets a placeholder naming its first two objects, so that
  // every other field goes through the one scene reader; the goal is then cleared.
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    return parse_scene(text, source, warnings);  // the reader gives the message with its position
  }
  if (doc.is_object() && !doc.contains("goal") && doc.contains("objects") && doc["objects"].is_array()) {
    const auto& objs = doc["objects"];
    if (objs.size() < 2)
      throw InputError(fmt::format("{}: objects: {} object{}; pairing needs at least two", source, objs.size(),
                                   objs.size() == 1 ? "" : "s"));
    if (objs[0].is_object() && objs[1].is_object() && objs[0].contains("id") && objs[1].contains("id")) {
      doc["goal"] = {{"a", objs[0]["id"]}, {"b", objs[1]["id"]}, {"relative", {0.0, 0.0, 0.0}}, {"overlap", true}};
      Scene s = parse_scene(doc.dump(), source, warnings);
      s.goal = Goal{};
      return s;
    }
  }
  return parse_scene(text, source, warnings);
}

}  // namespace jig::pair
