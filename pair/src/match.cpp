#include "match.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

#include "jig/core/assert.hpp"

namespace jig::pair::detail {
namespace {

double point_segment_distance(Vec2d x, Vec2d p, Vec2d q) {
  const Vec2d d = q - p;
  const double l2 = d.dot(d);
  double t = l2 > 0 ? (x - p).dot(d) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (x - (p + d * t)).norm();
}

// Greatest distance of ring[first+1 .. last-1] from the chord ring[first] -> ring[last] (cyclic).
bool within_chord(const std::vector<Vec2d>& ring, std::size_t first, std::size_t count, double tol) {
  const std::size_t n = ring.size();
  const Vec2d p = ring[first % n], q = ring[(first + count) % n];
  for (std::size_t k = 1; k < count; ++k)
    if (point_segment_distance(ring[(first + k) % n], p, q) > tol) return false;
  // Each edge must also run forward along the chord (no fold back within the tolerance).
  const Vec2d d = q - p;
  for (std::size_t k = 0; k < count; ++k)
    if ((ring[(first + k + 1) % n] - ring[(first + k) % n]).dot(d) <= 0) return false;
  return true;
}

double turning(const std::vector<Vec2d>& ring, std::size_t i) {
  const std::size_t n = ring.size();
  const Vec2d a = ring[(i + n - 1) % n], b = ring[i], c = ring[(i + 1) % n];
  const Vec2d u = b - a, v = c - b;
  return std::abs(std::atan2(u.cross(v), u.dot(v)));
}

Vec2d rotate(double c, double s, Vec2d v) { return {c * v.x - s * v.y, s * v.x + c * v.y}; }

std::size_t wrap(long i, std::size_t m) {
  const long n = static_cast<long>(m);
  return static_cast<std::size_t>(((i % n) + n) % n);
}

}  // namespace

const std::vector<std::size_t>* EdgeGrid::at(Vec2d x) const {
  const int ix = static_cast<int>(std::floor((x.x - x0) / cell));
  const int iy = static_cast<int>(std::floor((x.y - y0) / cell));
  if (ix < 0 || iy < 0 || ix >= nx || iy >= ny) return nullptr;
  return &cells[static_cast<std::size_t>(iy) * nx + ix];
}

Shape make_shape(const std::vector<Vec2d>& ring, double spacing, double merge_tolerance, double reach) {
  JIG_ASSERT(ring.size() >= 3 && spacing > 0 && reach > 0, "make_shape: bad ring or parameters");
  Shape s;
  s.ring = ring;
  const std::size_t n = ring.size();
  s.normal.resize(n);
  double a2 = 0, cx = 0, cy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2d p = ring[i], q = ring[(i + 1) % n], d = q - p;
    const double len = d.norm();
    s.perimeter += len;
    s.normal[i] = len > 0 ? Vec2d{d.y / len, -d.x / len} : Vec2d{0, 0};
    const double w = p.cross(q);
    a2 += w, cx += (p.x + q.x) * w, cy += (p.y + q.y) * w;
  }
  s.area = a2 / 2;
  s.centroid = a2 != 0 ? Vec2d{cx / (3 * a2), cy / (3 * a2)} : ring[0];

  // Straight pieces: start at the sharpest corner, grow each run while every
  // vertex stays within the tolerance of the chord.
  std::size_t start = 0;
  double sharpest = -1;
  for (std::size_t i = 0; i < n; ++i)
    if (const double t = turning(ring, i); t > sharpest) sharpest = t, start = i;
  s.piece_of_edge.assign(n, 0);
  std::size_t done = 0;
  while (done < n) {
    std::size_t count = 1;
    while (done + count < n && within_chord(ring, start + done, count + 1, merge_tolerance)) ++count;
    Piece pc;
    pc.first = (start + done) % n;
    pc.last = (start + done + count) % n;
    pc.p = ring[pc.first];
    pc.q = ring[pc.last];
    pc.length = (pc.q - pc.p).norm();
    for (std::size_t k = 0; k < count; ++k) s.piece_of_edge[(start + done + k) % n] = s.pieces.size();
    s.pieces.push_back(pc);
    done += count;
  }

  // Samples: the centres of equal subdivisions of each edge, at most `spacing` long.
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2d p = ring[i], d = ring[(i + 1) % n] - p;
    const double len = d.norm();
    if (len <= 0) continue;
    const std::size_t k = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(len / spacing)));
    for (std::size_t j = 0; j < k; ++j) s.samples.push_back({p + d * ((j + 0.5) / k), s.normal[i], i, len / k});
  }
  // Probe order: a stride near the golden ratio, coprime with the count, so that any
  // prefix is spread along the whole ring (penetrations are found early).
  const std::size_t m = s.samples.size();
  std::size_t stride = std::max<std::size_t>(1, static_cast<std::size_t>(m * 0.6180339887));
  while (std::gcd(stride, m) != 1) ++stride;
  s.probe.resize(m);
  for (std::size_t i = 0; i < m; ++i) s.probe[i] = (i * stride) % m;

  // Edge grid, cells about 4 reaches wide.
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (Vec2d p : ring) xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x), ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
  EdgeGrid& g = s.grid;
  g.reach = reach;
  g.cell = std::max({4 * reach, (xmax - xmin) / 256, (ymax - ymin) / 256});
  g.x0 = xmin - reach - g.cell;
  g.y0 = ymin - reach - g.cell;
  g.nx = static_cast<int>(std::ceil((xmax + reach + g.cell - g.x0) / g.cell)) + 1;
  g.ny = static_cast<int>(std::ceil((ymax + reach + g.cell - g.y0) / g.cell)) + 1;
  g.cells.assign(static_cast<std::size_t>(g.nx) * g.ny, {});
  g.rows.assign(static_cast<std::size_t>(g.ny), {});
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2d p = ring[i], q = ring[(i + 1) % n];
    const int ix0 = static_cast<int>(std::floor((std::min(p.x, q.x) - reach - g.x0) / g.cell));
    const int ix1 = static_cast<int>(std::floor((std::max(p.x, q.x) + reach - g.x0) / g.cell));
    const int iy0 = static_cast<int>(std::floor((std::min(p.y, q.y) - reach - g.y0) / g.cell));
    const int iy1 = static_cast<int>(std::floor((std::max(p.y, q.y) + reach - g.y0) / g.cell));
    for (int iy = std::max(0, iy0); iy <= std::min(g.ny - 1, iy1); ++iy) g.rows[static_cast<std::size_t>(iy)].push_back(i);
    for (int iy = std::max(0, iy0); iy <= std::min(g.ny - 1, iy1); ++iy)
      for (int ix = std::max(0, ix0); ix <= std::min(g.nx - 1, ix1); ++ix) {
        // Only cells the edge actually comes within `reach` of (long diagonal edges).
        const Vec2d c{g.x0 + (ix + 0.5) * g.cell, g.y0 + (iy + 0.5) * g.cell};
        if (point_segment_distance(c, p, q) <= reach + g.cell * 0.7072) g.cells[static_cast<std::size_t>(iy) * g.nx + ix].push_back(i);
      }
  }
  return s;
}

namespace {
// Squared distance from x to edge e [mm^2].
double edge_distance2(const Shape& s, std::size_t e, Vec2d x) {
  const Vec2d p = s.ring[e], d = s.ring[(e + 1) % s.ring.size()] - p, w = x - p;
  const double l2 = d.dot(d);
  const double t = l2 > 0 ? std::clamp(w.dot(d) / l2, 0.0, 1.0) : 0.0;
  const Vec2d r = w - d * t;
  return r.dot(r);
}
template <class Edges>
std::optional<Near> nearest_of(const Shape& s, Vec2d x, double reach, const Edges& edges) {
  // Squared distances in the loop, one square root for the answer; the first of equals wins.
  double best2 = reach * reach;
  std::optional<std::size_t> best;
  for (std::size_t e : edges)
    if (const double d2 = edge_distance2(s, e, x); d2 < best2 || (d2 == best2 && !best)) best2 = d2, best = e;
  if (!best) return std::nullopt;
  return Near{std::sqrt(best2), *best};
}
struct AllEdges {
  std::size_t n;
  struct It {
    std::size_t i;
    std::size_t operator*() const { return i; }
    It& operator++() { return ++i, *this; }
    bool operator!=(const It& o) const { return i != o.i; }
  };
  It begin() const { return {0}; }
  It end() const { return {n}; }
};
}  // namespace

std::optional<Near> near_boundary(const Shape& s, Vec2d x) {
  const std::vector<std::size_t>* cell = s.grid.at(x);
  if (cell == nullptr) return std::nullopt;
  return nearest_of(s, x, s.grid.reach, *cell);
}

std::optional<Near> near_boundary_brute(const Shape& s, Vec2d x, double reach) {
  return nearest_of(s, x, reach, AllEdges{s.ring.size()});
}

namespace {
template <class Edges>
bool crossing_parity(const Shape& s, Vec2d x, const Edges& edges) {
  // Crossing number with the half-open rule; callers ask only for points off the boundary.
  bool in = false;
  const std::size_t n = s.ring.size();
  for (std::size_t i : edges) {
    const Vec2d p = s.ring[i], q = s.ring[(i + 1) % n];
    if ((p.y > x.y) != (q.y > x.y) && x.x < (q.x - p.x) * (x.y - p.y) / (q.y - p.y) + p.x) in = !in;
  }
  return in;
}
}  // namespace

bool inside(const Shape& s, Vec2d x) {
  // Every edge crossing the horizontal line through x has a y-range meeting x's row.
  const int iy = static_cast<int>(std::floor((x.y - s.grid.y0) / s.grid.cell));
  if (iy < 0 || iy >= s.grid.ny) return false;
  return crossing_parity(s, x, s.grid.rows[static_cast<std::size_t>(iy)]);
}

bool inside_brute(const Shape& s, Vec2d x) { return crossing_parity(s, x, AllEdges{s.ring.size()}); }

namespace {

// A joint whose outlines meet at this angle or more from straight scores 0 [rad].
constexpr double kJointAngle = std::numbers::pi / 9;

using NearFn = std::optional<Near> (*)(const Shape&, Vec2d, double);
using InsideFn = bool (*)(const Shape&, Vec2d);
std::optional<Near> near_fast(const Shape& s, Vec2d x, double) { return near_boundary(s, x); }

// Smoothness in [0, 1] of the outline of the union at the worst end of b's contact runs.
double joint_smoothness(const Shape& a, const Shape& b, const Pose2d& X_ab, const std::vector<char>& b_contact,
                        double spacing) {
  const std::size_t m = b.samples.size();
  if (m == 0) return 0;
  // Close gaps of up to ~1.5 mm (noise breaks a contact into pieces).
  const std::size_t gap = std::max<std::size_t>(1, static_cast<std::size_t>(1.5 / spacing));
  std::vector<char> on = b_contact;
  for (std::size_t i = 0; i < m; ++i) {
    if (!b_contact[i] || b_contact[(i + 1) % m]) continue;
    for (std::size_t k = 2; k <= gap + 1; ++k)
      if (b_contact[(i + k) % m]) {
        for (std::size_t j = 1; j < k; ++j) on[(i + j) % m] = 1;
        break;
      }
  }
  const std::size_t count = static_cast<std::size_t>(std::count(on.begin(), on.end(), 1));
  if (count == 0) return 0;
  if (count == m) return 1;
  const double c = std::cos(X_ab.theta), s = std::sin(X_ab.theta);
  double worst = 1.0;
  int ends = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const bool here = on[i], next = on[(i + 1) % m], prev = on[(i + m - 1) % m];
    for (int dir : {+1, -1}) {
      // dir +1: a run ends at i (next is off); dir -1: a run starts at i (prev is off).
      if (!here || (dir > 0 ? next : prev)) continue;
      // The outlines' directions leaving the joint: b's first edge past its run, and
      // a's edge past the coinciding vertex (a runs backwards along b's run). For a
      // clean break both are halves of one edge of the whole outline: opposite.
      const std::size_t nb_ring = b.ring.size(), na_ring = a.ring.size();
      const std::size_t e_in = b.samples[i].edge, e_out = b.samples[wrap(static_cast<long>(i) + dir, m)].edge;
      Vec2d d_b, joint;
      if (e_out != e_in) {
        const std::size_t v = dir > 0 ? e_out : e_in;  // the vertex between them
        joint = b.ring[v];
        d_b = dir > 0 ? b.ring[(e_out + 1) % nb_ring] - b.ring[e_out] : b.ring[e_out] - b.ring[(e_out + 1) % nb_ring];
      } else {  // b's contact ends inside an edge: b goes on straight
        joint = b.samples[i].p;
        d_b = (b.ring[(e_in + 1) % nb_ring] - b.ring[e_in]) * static_cast<double>(dir);
      }
      d_b = rotate(c, s, d_b);
      const Vec2d x = X_ab.apply(joint);
      const auto near = near_boundary(a, x);
      if (!near) continue;
      const std::size_t e = near->edge, e1 = (e + 1) % na_ring;
      const std::size_t v = (a.ring[e] - x).norm() <= (a.ring[e1] - x).norm() ? e : e1;
      Vec2d d_a;
      if ((a.ring[v] - x).norm() <= 2 * a.grid.reach) {
        d_a = dir > 0 ? a.ring[(v + na_ring - 1) % na_ring] - a.ring[v] : a.ring[(v + 1) % na_ring] - a.ring[v];
      } else {  // a's contact ends inside an edge: a goes on straight
        d_a = (a.ring[e1] - a.ring[e]) * static_cast<double>(-dir);
      }
      const double na = d_a.norm(), nb = d_b.norm();
      if (na <= 0 || nb <= 0) continue;
      const double straight = std::clamp(-d_a.dot(d_b) / (na * nb), -1.0, 1.0);
      worst = std::min(worst, std::max(0.0, 1.0 - std::acos(straight) / kJointAngle));
      ++ends;
    }
  }
  return ends > 0 ? worst : 1.0;
}

Score score_with(const Shape& a, const Shape& b, const Pose2d& X_ab, const ScoreParams& prm, NearFn near, InsideFn in) {
  Score r;
  const double c = std::cos(X_ab.theta), s = std::sin(X_ab.theta);
  auto to_a = [&](Vec2d p) { return Vec2d{c * p.x - s * p.y + X_ab.tx, s * p.x + c * p.y + X_ab.ty}; };
  std::vector<double> cov_a, cov_b;
  std::vector<char> b_contact;
  if (prm.details) cov_a.assign(a.pieces.size(), 0.0), cov_b.assign(b.pieces.size(), 0.0), b_contact.assign(b.samples.size(), 0);
  const std::size_t mb = b.samples.size();
  for (std::size_t k = 0; k < mb; ++k) {
    const std::size_t i = prm.details ? k : b.probe[k];
    const Sample& smp = b.samples[i];
    const Vec2d x = to_a(smp.p), nrm = rotate(c, s, smp.n);
    const auto nb = near(a, x, a.grid.reach);
    if (nb && nb->distance <= prm.tolerance) {
      if (nrm.dot(a.normal[nb->edge]) < -prm.cos_opposed) {
        r.contact += smp.weight;
        if (prm.details) {
          cov_b[b.piece_of_edge[smp.edge]] += smp.weight;
          cov_a[a.piece_of_edge[nb->edge]] += smp.weight;
          b_contact[i] = 1;
        }
      }
    } else if (in(a, x)) {
      r.penetration += smp.weight;
      if (r.penetration > prm.max_penetration) return r;
    }
  }
  // a's samples in b's frame: R^T (p - t).
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    const Sample& smp = a.samples[a.probe[k]];
    const Vec2d d = smp.p - Vec2d{X_ab.tx, X_ab.ty}, x{c * d.x + s * d.y, -s * d.x + c * d.y};
    const auto nb = near(b, x, b.grid.reach);
    if (nb && nb->distance <= prm.tolerance) continue;
    if (in(b, x)) {
      r.penetration += smp.weight;
      if (r.penetration > prm.max_penetration) return r;
    }
  }
  r.complete = true;
  if (prm.details) {
    auto weighted = [](const std::vector<double>& cov, const std::vector<Piece>& pieces) {
      double w = 0;
      for (std::size_t p = 0; p < pieces.size(); ++p)
        if (cov[p] > 0) w += cov[p] * std::min(1.0, cov[p] / std::max(pieces[p].length, 1e-12));
      return w;
    };
    r.weighted = std::min(weighted(cov_a, a.pieces), weighted(cov_b, b.pieces));
    const double spacing = mb > 0 ? b.perimeter / static_cast<double>(mb) : 1.0;
    r.joints = joint_smoothness(a, b, X_ab, b_contact, spacing);
  }
  return r;
}

}  // namespace

Score score_pose(const Shape& a, const Shape& b, const Pose2d& X_ab, const ScoreParams& params) {
  return score_with(a, b, X_ab, params, &near_fast, &inside);
}

Score score_pose_brute(const Shape& a, const Shape& b, const Pose2d& X_ab, const ScoreParams& params) {
  return score_with(a, b, X_ab, params, &near_boundary_brute, &inside_brute);
}

Pose2d refine_pose(const Shape& a, const Shape& b, const Pose2d& X_ab0, const ScoreParams& prm, int iterations) {
  Pose2d X = X_ab0;
  for (int it = 0; it < iterations; ++it) {
    const double c = std::cos(X.theta), s = std::sin(X.theta);
    std::vector<Vec2d> xs, ns;
    std::vector<double> rs;
    Vec2d centre{0, 0};
    for (const Sample& smp : b.samples) {
      const Vec2d x = X.apply(smp.p), nrm = rotate(c, s, smp.n);
      const auto nb = near_boundary(a, x);
      if (!nb || nb->distance > 2 * prm.tolerance || nrm.dot(a.normal[nb->edge]) >= -prm.cos_opposed) continue;
      const Vec2d na = a.normal[nb->edge];
      xs.push_back(x), ns.push_back(na), rs.push_back(na.dot(x - a.ring[nb->edge]));
      centre = centre + x;
    }
    if (xs.size() < 3) break;
    centre = centre * (1.0 / static_cast<double>(xs.size()));
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < xs.size(); ++k) {
      const Vec2d d = xs[k] - centre;
      const Eigen::Vector3d J(ns[k].dot({-d.y, d.x}), ns[k].x, ns[k].y);
      H += J * J.transpose();
      g += J * rs[k];
    }
    // Damped (Levenberg): a straight contact does not fix the slide along it.
    H += Eigen::Matrix3d::Identity() * (1e-9 + 1e-6 * H.trace());
    const Eigen::Vector3d delta = H.ldlt().solve(-g);
    if (!delta.allFinite()) break;
    const double phi = delta[0], cp = std::cos(phi), sp = std::sin(phi);
    const Vec2d rc = rotate(cp, sp, centre);
    const Pose2d D{centre.x - rc.x + delta[1], centre.y - rc.y + delta[2], phi};
    X = D.compose(X);
    if (std::abs(phi) < 1e-12 && std::hypot(delta[1], delta[2]) < 1e-10) break;
  }
  return X;
}

}  // namespace jig::pair::detail
