// Exact grasp closure: a static double filter, then interval arithmetic, then
// exact rationals (CGAL number types; the predicates are polynomial in the
// inputs because friction-cone edges n -/+ mu t are not normalised).
#include <CGAL/FPU.h>
#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "closure_core.hpp"
#include "jig/core/assert.hpp"
#include "jig/core/error.hpp"

namespace jig::grasp {
namespace detail {
namespace {

// Relative error allowance of the double filter: the predicates below take
// at most ~12 rounded operations (each <= 2^-53 relative), so 1e-12 of the
// magnitude bound is a safe (generous) certificate that the sign is right.
constexpr double kFilter = 1e-12;

template <class NT>
struct Edge2 {
  NT x, y;
};

// Cone edges n - mu t and n + mu t with t = (-ny, nx).
template <class NT>
std::array<Edge2<NT>, 2> cone_edges(const NT& nx, const NT& ny, const NT& mu) {
  return {Edge2<NT>{nx + mu * ny, ny - mu * nx}, Edge2<NT>{nx - mu * ny, ny + mu * nx}};
}

// Sign of a value known to be within +-bound of v: +1/-1, or 0 = undecided.
int filtered_sign(double v, double bound) { return v > bound ? 1 : (v < -bound ? -1 : 0); }

template <class NT>
int sign_of(const NT& v) {
  return CGAL::sign(v) == CGAL::POSITIVE ? 1 : (CGAL::sign(v) == CGAL::NEGATIVE ? -1 : 0);
}
// Interval: 1/-1/0 when certain, 2 when undecided.
int sign_of_iv(const Iv& v) {
  if (v.inf() > 0) return 1;
  if (v.sup() < 0) return -1;
  if (v.inf() == 0 && v.sup() == 0) return 0;
  return 2;
}

// d strictly inside the cone at a contact: cross(e-, d) > 0 and cross(d, e+) > 0.
template <class NT>
std::array<NT, 2> cone_tests(const NT& nx, const NT& ny, const NT& mu, const NT& dx, const NT& dy) {
  const auto e = cone_edges(nx, ny, mu);
  return {e[0].x * dy - e[0].y * dx, dx * e[1].y - dy * e[1].x};
}

// The 4 signs of Nguyen's test; returns whether all are positive.
bool two_finger_exact_path(const XContact& a, const XContact& b) {
  // Interval stage.
  {
    CGAL::Protect_FPU_rounding<true> guard;
    const Iv dx = Iv(b.px) - Iv(a.px), dy = Iv(b.py) - Iv(a.py);
    const auto t1 = cone_tests(a.ix, a.iy, Iv(a.mu), dx, dy);
    const auto t2 = cone_tests(b.ix, b.iy, Iv(b.mu), -dx, -dy);
    bool all_pos = true, undecided = false;
    for (const Iv* v : {&t1[0], &t1[1], &t2[0], &t2[1]}) {
      const int s = sign_of_iv(*v);
      if (s == 2) undecided = true;
      else if (s != 1) all_pos = false;
    }
    if (!all_pos) return false;
    if (!undecided) return true;
  }
  const Q dx = Q(b.px) - Q(a.px), dy = Q(b.py) - Q(a.py);
  const auto t1 = cone_tests(a.qx, a.qy, Q(a.mu), dx, dy);
  const auto t2 = cone_tests(b.qx, b.qy, Q(b.mu), Q(-dx), Q(-dy));
  return sign_of(t1[0]) > 0 && sign_of(t1[1]) > 0 && sign_of(t2[0]) > 0 && sign_of(t2[1]) > 0;
}

template <class NT>
struct W3 {
  NT f0, f1, t;
};

template <class NT>
NT det3(const W3<NT>& a, const W3<NT>& b, const W3<NT>& c) {
  return a.f0 * (b.f1 * c.t - b.t * c.f1) - a.f1 * (b.f0 * c.t - b.t * c.f0) + a.t * (b.f0 * c.f1 - b.f1 * c.f0);
}

// Wrenches of the cone edges (fx, fy, px fy - py fx).
template <class NT>
std::array<W3<NT>, 6> wrenches(const std::array<NT, 3>& px, const std::array<NT, 3>& py,
                                const std::array<NT, 3>& nx, const std::array<NT, 3>& ny,
                                const std::array<NT, 3>& mu) {
  std::array<W3<NT>, 6> w;
  for (int c = 0; c < 3; ++c) {
    const auto e = cone_edges(nx[c], ny[c], mu[c]);
    for (int k = 0; k < 2; ++k) w[2 * c + k] = W3<NT>{e[k].x, e[k].y, px[c] * e[k].y - py[c] * e[k].x};
  }
  return w;
}

constexpr std::array<std::array<int, 3>, 20> kTriples = [] {
  std::array<std::array<int, 3>, 20> t{};
  int n = 0;
  for (int i = 0; i < 6; ++i)
    for (int j = i + 1; j < 6; ++j)
      for (int k = j + 1; k < 6; ++k) t[n++] = {i, j, k};
  return t;
}();

int triple_index(int i, int j, int k) {
  for (int n = 0; n < 20; ++n)
    if (kTriples[n][0] == i && kTriples[n][1] == j && kTriples[n][2] == k) return n;
  return -1;
}

// Sign of det(w_i, w_j, w_k) for distinct i, j, k from the sorted table.
int ordered_sign(const std::array<int, 20>& s, int i, int j, int k) {
  int a[3] = {i, j, k};
  int parity = 0;
  for (int x = 0; x < 3; ++x)
    for (int y = x + 1; y < 3; ++y)
      if (a[x] > a[y]) ++parity;
  std::sort(a, a + 3);
  const int v = s[triple_index(a[0], a[1], a[2])];
  return (parity % 2) ? -v : v;
}

}  // namespace

// Positive spanning of R^3 from the signs of the 20 determinants: the
// wrenches span R^3 (some det != 0) and for every pair (i, j) whose plane
// w_i x w_j is defined, both sides of the plane hold a wrench. (If the
// wrenches spanned R^3 but not positively, an extreme ray of the polar cone
// {v : v.w_k <= 0} would be some +-(w_i x w_j), and v.w_k = det(w_i, w_j, w_k).)
bool positively_spanning(const std::array<int, 20>& s) {
  if (std::all_of(s.begin(), s.end(), [](int v) { return v == 0; })) return false;
  for (int i = 0; i < 6; ++i)
    for (int j = i + 1; j < 6; ++j) {
      bool pos = false, neg = false;
      for (int k = 0; k < 6; ++k) {
        if (k == i || k == j) continue;
        const int v = ordered_sign(s, i, j, k);
        pos |= v > 0;
        neg |= v < 0;
      }
      if (pos != neg) return false;  // one side only: a separating plane
    }
  return true;
}

XContact make_contact(double px, double py, const Q& nx, const Q& ny, double mu) {
  XContact c;
  c.px = px;
  c.py = py;
  c.qx = nx;
  c.qy = ny;
  c.nx = CGAL::to_double(nx);
  c.ny = CGAL::to_double(ny);
  c.ix = Iv(CGAL::to_interval(nx));
  c.iy = Iv(CGAL::to_interval(ny));
  c.mu = mu;
  return c;
}

XContact make_contact(const PointContact& c) { return make_contact(c.p.x, c.p.y, Q(c.n_in.x), Q(c.n_in.y), c.mu); }

bool two_finger_closed(const XContact& a, const XContact& b) {
  // Double filter. Magnitude bound of each test: |e|_1 (|d|_1 + |p_a|_1 + |p_b|_1).
  const double dx = b.px - a.px, dy = b.py - a.py;
  const double pscale = std::abs(dx) + std::abs(dy) + std::abs(a.px) + std::abs(a.py) + std::abs(b.px) + std::abs(b.py);
  const auto t1 = cone_tests(a.nx, a.ny, a.mu, dx, dy);
  const auto t2 = cone_tests(b.nx, b.ny, b.mu, -dx, -dy);
  const double b1 = kFilter * (std::abs(a.nx) + std::abs(a.ny)) * (1 + a.mu) * pscale;
  const double b2 = kFilter * (std::abs(b.nx) + std::abs(b.ny)) * (1 + b.mu) * pscale;
  const int s[4] = {filtered_sign(t1[0], b1), filtered_sign(t1[1], b1), filtered_sign(t2[0], b2),
                    filtered_sign(t2[1], b2)};
  bool undecided = false;
  for (int v : s) {
    if (v < 0) return false;  // certainly not strictly inside
    if (v == 0) undecided = true;
  }
  if (!undecided) return true;
  return two_finger_exact_path(a, b);
}

bool force_closed(const std::array<const XContact*, 3>& c) {
  std::array<int, 20> signs{};
  bool undecided = false;
  {
    std::array<double, 3> px, py, nx, ny, mu;
    for (int k = 0; k < 3; ++k) {
      px[k] = c[k]->px, py[k] = c[k]->py, nx[k] = c[k]->nx, ny[k] = c[k]->ny, mu[k] = c[k]->mu;
    }
    const auto w = wrenches(px, py, nx, ny, mu);
    // Magnitude of each wrench column, for the Hadamard-type bound of a det.
    std::array<double, 6> m;
    for (int k = 0; k < 6; ++k) {
      const int ci = k / 2;
      const double f = (std::abs(nx[ci]) + std::abs(ny[ci])) * (1 + mu[ci]);
      m[k] = f * (1 + std::abs(px[ci]) + std::abs(py[ci]));
    }
    for (int n = 0; n < 20; ++n) {
      const auto& t = kTriples[n];
      const double v = det3(w[t[0]], w[t[1]], w[t[2]]);
      signs[n] = filtered_sign(v, kFilter * 6 * m[t[0]] * m[t[1]] * m[t[2]]);
      if (signs[n] == 0) undecided = true;
    }
  }
  if (!undecided) return positively_spanning(signs);
  std::array<bool, 20> need{};
  bool need_exact = false;
  {
    CGAL::Protect_FPU_rounding<true> guard;
    std::array<Iv, 3> px, py, nx, ny, mu;
    for (int k = 0; k < 3; ++k) {
      px[k] = Iv(c[k]->px), py[k] = Iv(c[k]->py), nx[k] = c[k]->ix, ny[k] = c[k]->iy, mu[k] = Iv(c[k]->mu);
    }
    const auto w = wrenches(px, py, nx, ny, mu);
    for (int n = 0; n < 20; ++n) {
      if (signs[n] != 0) continue;
      const auto& t = kTriples[n];
      const int s = sign_of_iv(det3(w[t[0]], w[t[1]], w[t[2]]));
      if (s == 2) {
        need[n] = true;
        need_exact = true;
      } else {
        signs[n] = s;
      }
    }
  }
  if (need_exact) {
    std::array<Q, 3> px, py, nx, ny, mu;
    for (int k = 0; k < 3; ++k) {
      px[k] = Q(c[k]->px), py[k] = Q(c[k]->py), nx[k] = c[k]->qx, ny[k] = c[k]->qy, mu[k] = Q(c[k]->mu);
    }
    const auto w = wrenches(px, py, nx, ny, mu);
    for (int n = 0; n < 20; ++n) {
      if (!need[n]) continue;
      const auto& t = kTriples[n];
      signs[n] = sign_of(det3(w[t[0]], w[t[1]], w[t[2]]));
    }
  }
  return positively_spanning(signs);
}

// Exact certificate (slow path; debugging and tests).
ClosureCertificate certificate(const std::array<const XContact*, 3>& c) {
  std::array<Q, 3> px, py, nx, ny, mu;
  for (int k = 0; k < 3; ++k) {
    px[k] = Q(c[k]->px), py[k] = Q(c[k]->py), nx[k] = c[k]->qx, ny[k] = c[k]->qy, mu[k] = Q(c[k]->mu);
  }
  const auto w = wrenches(px, py, nx, ny, mu);
  std::array<Q, 20> dets;
  std::array<int, 20> signs;
  for (int n = 0; n < 20; ++n) {
    dets[n] = det3(w[kTriples[n][0]], w[kTriples[n][1]], w[kTriples[n][2]]);
    signs[n] = sign_of(dets[n]);
  }
  ClosureCertificate cert;
  for (int k = 0; k < 6; ++k)
    cert.wrenches[k] = {CGAL::to_double(w[k].f0), CGAL::to_double(w[k].f1), CGAL::to_double(w[k].t)};
  cert.closed = positively_spanning(signs);
  cert.rank_deficient = std::all_of(signs.begin(), signs.end(), [](int v) { return v == 0; });
  if (cert.closed) {
    // For each k, write -w_k as a non-negative combination of a basis triple
    // (Cramer's rule); summing w_k + that combination over k gives weights >= 1.
    std::array<Q, 6> lambda;
    for (auto& l : lambda) l = 1;
    for (int k = 0; k < 6; ++k) {
      const W3<Q> target{-w[k].f0, -w[k].f1, -w[k].t};
      bool found = false;
      for (int n = 0; n < 20 && !found; ++n) {
        if (signs[n] == 0) continue;
        const auto& t = kTriples[n];
        const Q& d = dets[n];
        const Q a = det3(target, w[t[1]], w[t[2]]) / d;
        const Q b = det3(w[t[0]], target, w[t[2]]) / d;
        const Q g = det3(w[t[0]], w[t[1]], target) / d;
        if (CGAL::sign(a) != CGAL::NEGATIVE && CGAL::sign(b) != CGAL::NEGATIVE && CGAL::sign(g) != CGAL::NEGATIVE) {
          lambda[t[0]] += a;
          lambda[t[1]] += b;
          lambda[t[2]] += g;
          found = true;
        }
      }
      JIG_ASSERT(found, "closure_certificate: no simplicial cone holds -w_k (bug)");
    }
    for (int k = 0; k < 6; ++k) cert.lambda[k] = CGAL::to_double(lambda[k]);
  } else if (!cert.rank_deficient) {
    // A separating functional: +-(w_i x w_j) with all v.w_k <= 0.
    for (int i = 0; i < 6; ++i)
      for (int j = i + 1; j < 6; ++j) {
        const W3<Q> v{w[i].f1 * w[j].t - w[i].t * w[j].f1, w[i].t * w[j].f0 - w[i].f0 * w[j].t,
                      w[i].f0 * w[j].f1 - w[i].f1 * w[j].f0};
        if (CGAL::is_zero(v.f0) && CGAL::is_zero(v.f1) && CGAL::is_zero(v.t)) continue;
        for (const int s : {1, -1}) {
          bool ok = true;
          for (int k = 0; k < 6 && ok; ++k) {
            const Q dot = s * (v.f0 * w[k].f0 + v.f1 * w[k].f1 + v.t * w[k].t);
            if (CGAL::sign(dot) == CGAL::POSITIVE) ok = false;
          }
          if (ok && cert.separator == std::array<double, 3>{}) {
            cert.separator = {CGAL::to_double(Q(s * v.f0)), CGAL::to_double(Q(s * v.f1)), CGAL::to_double(Q(s * v.t))};
          }
        }
      }
  }
  return cert;
}

}  // namespace detail

namespace {
void check_contact(const PointContact& c) {
  if (!std::isfinite(c.p.x) || !std::isfinite(c.p.y) || !std::isfinite(c.n_in.x) || !std::isfinite(c.n_in.y) ||
      !std::isfinite(c.mu) || c.mu < 0 || (c.n_in.x == 0 && c.n_in.y == 0))
    throw InputError(fmt::format("grasp closure: contact needs finite values, a non-zero normal and mu >= 0 "
                                 "(p = ({}, {}), n = ({}, {}), mu = {})",
                                 c.p.x, c.p.y, c.n_in.x, c.n_in.y, c.mu));
}
}  // namespace

bool two_finger_closed(const PointContact& c1, const PointContact& c2) {
  check_contact(c1);
  check_contact(c2);
  return detail::two_finger_closed(detail::make_contact(c1), detail::make_contact(c2));
}

bool two_finger_closed_double(const PointContact& a, const PointContact& b) {
  const double dx = b.p.x - a.p.x, dy = b.p.y - a.p.y;
  const auto t1 = detail::cone_tests(a.n_in.x, a.n_in.y, a.mu, dx, dy);
  const auto t2 = detail::cone_tests(b.n_in.x, b.n_in.y, b.mu, -dx, -dy);
  return t1[0] > 0 && t1[1] > 0 && t2[0] > 0 && t2[1] > 0;
}

bool force_closed(const std::array<PointContact, 3>& c) {
  for (const auto& x : c) check_contact(x);
  const detail::XContact a = detail::make_contact(c[0]), b = detail::make_contact(c[1]), d = detail::make_contact(c[2]);
  return detail::force_closed({&a, &b, &d});
}

bool force_closed_double(const std::array<PointContact, 3>& c) {
  std::array<double, 3> px, py, nx, ny, mu;
  for (int k = 0; k < 3; ++k) px[k] = c[k].p.x, py[k] = c[k].p.y, nx[k] = c[k].n_in.x, ny[k] = c[k].n_in.y, mu[k] = c[k].mu;
  const auto w = detail::wrenches(px, py, nx, ny, mu);
  std::array<int, 20> s;
  for (int n = 0; n < 20; ++n) {
    const auto& t = detail::kTriples[n];
    const double v = detail::det3(w[t[0]], w[t[1]], w[t[2]]);
    s[n] = v > 0 ? 1 : (v < 0 ? -1 : 0);
  }
  return detail::positively_spanning(s);
}

ClosureCertificate closure_certificate(const std::array<PointContact, 3>& c) {
  for (const auto& x : c) check_contact(x);
  const detail::XContact a = detail::make_contact(c[0]), b = detail::make_contact(c[1]), d = detail::make_contact(c[2]);
  return detail::certificate({&a, &b, &d});
}

double ferrari_canny(const std::array<PointContact, 3>& c, Vec2d origin, double torque_scale) {
  if (!(torque_scale > 0)) throw InputError(fmt::format("ferrari_canny: torque_scale must be > 0 (got {})", torque_scale));
  for (const auto& x : c) check_contact(x);
  std::array<std::array<double, 3>, 6> w;
  for (int k = 0; k < 3; ++k) {
    const double len = std::hypot(c[k].n_in.x, c[k].n_in.y);
    const double ux = c[k].n_in.x / len, uy = c[k].n_in.y / len;
    const auto e = detail::cone_edges(ux, uy, c[k].mu);
    const double rx = c[k].p.x - origin.x, ry = c[k].p.y - origin.y;
    for (int s = 0; s < 2; ++s) w[2 * k + s] = {e[s].x, e[s].y, (rx * e[s].y - ry * e[s].x) / torque_scale};
  }
  // Facets of the hull of 6 points in R^3, by brute force over the 20 planes.
  double eps = INFINITY;
  bool any_facet = false;
  constexpr double kPlaneTol = 1e-12;
  for (const auto& t : detail::kTriples) {
    const auto& a = w[t[0]];
    const auto& b = w[t[1]];
    const auto& d = w[t[2]];
    const std::array<double, 3> u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v{d[0] - a[0], d[1] - a[1], d[2] - a[2]};
    std::array<double, 3> nrm{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double len = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    if (len < 1e-14) continue;
    for (auto& x : nrm) x /= len;
    const double off = nrm[0] * a[0] + nrm[1] * a[1] + nrm[2] * a[2];
    int above = 0, below = 0;
    for (int k = 0; k < 6; ++k) {
      const double h = nrm[0] * w[k][0] + nrm[1] * w[k][1] + nrm[2] * w[k][2] - off;
      above += h > kPlaneTol;
      below += h < -kPlaneTol;
    }
    if (above && below) continue;  // not a supporting plane
    if (!above && !below) return 0.0;  // all six coplanar: no interior
    any_facet = true;
    // Points on the side h >= 0 (below == 0) or h <= 0 (above == 0); the
    // origin, at h = -off, must lie strictly on that side.
    if (below == 0) {
      if (off >= 0) return 0.0;
      eps = std::min(eps, -off);
    } else {
      if (off <= 0) return 0.0;
      eps = std::min(eps, off);
    }
  }
  if (!any_facet || !std::isfinite(eps)) return 0.0;
  return eps;
}

}  // namespace jig::grasp
