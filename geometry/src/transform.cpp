#include "jig/geometry/transform.hpp"

#include <cmath>
#include <numbers>
#include <cstdint>
#include <fmt/core.h>

#include "jig/core/error.hpp"

namespace jig {

namespace {
constexpr double kPi = std::numbers::pi;

// Why not CGAL::rational_rotation_approximation (CGAL/rational_rotation.h)?
// It builds the same kind of point, ((q^2 - p^2), 2pq) / (p^2 + q^2), but
//  - it walks the Stern-Brocot tree one mediant at a time, so an angle theta
//    near a multiple of pi/2 costs ~1/theta exact-arithmetic steps: in a
//    scratch comparison (2026-12-16, eps = 1/2e12, Exact_rational) theta = 1e-7
//    had not finished after 5 minutes; here the continued fraction jumps a
//    whole partial quotient at once (at most 64 steps, microseconds);
//  - its bound is on the sine, |sin - s| <= eps, not on the angle (the
//    header's contract, kRotationTolerance [rad]); the angle overload even
//    tests it in doubles (to_double of the candidate), so the bound is not exact;
//  - it stops at the first tree node within eps, which need not be the
//    convergent chosen here. Scratch comparison on 600 angles (8 fixed, 592
//    uniform in [-10, 10] rad, seed 12345; eps = 1/2e12, which does keep
//    |angle error| <= 6.9e-13 rad, c^2 + s^2 = 1): the same (c, s) for only
//    320 of 600; e.g. theta = 2 gives (-3182541069846, 6953979104072) /
//    7647639703930 there, (-1828069149725, 3994403964948) / 4392846440677
//    here (theta = 0.001 differs too). A different rotation changes the exact
//    geometry and so the plans.
// So the code below stays.
//
// Best rational approximation p/q of x (|x| <= 1) with |x - p/q| <= eps, by
// continued-fraction convergents. Denominators stay below ~1/sqrt(eps).
std::pair<std::int64_t, std::int64_t> rational_approx(double x, double eps) {
  std::int64_t p0 = 0, q0 = 1, p1 = 1, q1 = 0;  // convergents h_{-2}/k_{-2}, h_{-1}/k_{-1}
  double r = x;
  for (int iter = 0; iter < 64; ++iter) {
    const double a = std::floor(r);
    if (a > 1e12) break;  // the previous convergent is already far below eps
    const auto ai = static_cast<std::int64_t>(a);
    const std::int64_t p2 = ai * p1 + p0, q2 = ai * q1 + q0;
    p0 = p1; q0 = q1; p1 = p2; q1 = q2;
    if (std::abs(x - static_cast<double>(p1) / static_cast<double>(q1)) <= eps) break;
    const double frac = r - a;
    if (frac < 1e-300) break;
    r = 1.0 / frac;
  }
  return {p1, q1};
}
}  // namespace

std::pair<FT, FT> rational_rotation(double theta, double tol) {
  if (!std::isfinite(theta)) throw InputError(fmt::format("rotation angle is not finite ({})", theta));
  // Reduce to (-pi, pi], then split off a half turn so that |phi| <= pi/2.
  double phi = std::remainder(theta, 2 * kPi);
  bool half_turn = false;
  if (phi > kPi / 2) { phi -= kPi; half_turn = true; }
  else if (phi < -kPi / 2) { phi += kPi; half_turn = true; }
  // Tangent half-angle substitution: q = tan(phi/2) in [-1, 1]; d(angle)/dq <= 2,
  // so |q - tan(phi/2)| <= tol/4 keeps the angle within tol/2 (+ rounding of tan).
  const auto [p, q] = rational_approx(std::tan(phi / 2), tol / 4);
  // In the exact number type, then as leaves: the lazy kernel then never
  // re-evaluates this little expression tree (each lazy node's first exact
  // evaluation costs a once-flag and a futex call), and c, s get the tight
  // interval of their exact values. The same rationals as the lazy expression.
  using ET = FT::ET;
  const ET pp(static_cast<double>(p)), qq(static_cast<double>(q));  // |p|, |q| < 2^53: exact
  const ET den = qq * qq + pp * pp;
  ET c = (qq * qq - pp * pp) / den, s = (2 * pp * qq) / den;
  if (half_turn) { c = -c; s = -s; }
  return {FT(c), FT(s)};
}

namespace {
// Whether (c, s) is exactly the identity rotation, decided on the intervals
// alone (a point interval is the exact value): then compose, apply and
// inverse skip the multiplications by 1 and 0, which would only add lazy
// nodes (the same exact values either way).
bool is_identity_rotation(const FT& c, const FT& s) {
  const auto& ci = c.approx();
  const auto& si = s.approx();
  return ci.inf() == 1 && ci.sup() == 1 && si.inf() == 0 && si.sup() == 0;
}
}  // namespace

Transform Transform::from_pose(const Pose2d& pose) {
  if (!std::isfinite(pose.tx) || !std::isfinite(pose.ty) || !std::isfinite(pose.theta))
    throw InputError(fmt::format("transform is not finite [{}, {}, {}]", pose.tx, pose.ty, pose.theta));
  Transform t;
  std::tie(t.c_, t.s_) = rational_rotation(pose.theta);
  t.t_ = Vector(pose.tx, pose.ty);
  t.theta_ = pose.theta;
  return t;
}

Transform Transform::translation(const Vector& v) {
  Transform t;
  t.t_ = v;
  return t;
}

Vector Transform::apply(const Vector& v) const {
  if (is_identity_rotation(c_, s_)) return v;
  return Vector(c_ * v.x() - s_ * v.y(), s_ * v.x() + c_ * v.y());
}

Point Transform::apply(const Point& p) const {
  if (is_identity_rotation(c_, s_)) return p + t_;
  return Point(c_ * p.x() - s_ * p.y() + t_.x(), s_ * p.x() + c_ * p.y() + t_.y());
}

Polygon Transform::apply(const Polygon& poly) const {
  std::vector<Point> v;
  v.reserve(poly.size());
  for (const Point& p : poly.vertices()) v.push_back(apply(p));
  return Polygon(std::move(v));  // rigid (det = 1 exactly): still simple and CCW
}

Transform Transform::compose(const Transform& o) const {
  Transform r;
  if (is_identity_rotation(c_, s_)) {  // a translation after o
    r.c_ = o.c_;
    r.s_ = o.s_;
    r.t_ = o.t_ + t_;
  } else if (is_identity_rotation(o.c_, o.s_)) {  // o a translation
    r.c_ = c_;
    r.s_ = s_;
    r.t_ = apply(o.t_) + t_;
  } else {
    r.c_ = c_ * o.c_ - s_ * o.s_;
    r.s_ = s_ * o.c_ + c_ * o.s_;
    r.t_ = apply(o.t_) + t_;
  }
  r.theta_ = theta_ + o.theta_;
  return r;
}

Transform Transform::inverse() const {
  Transform r;
  r.c_ = c_;
  r.s_ = -s_;
  r.t_ = is_identity_rotation(c_, s_) ? -t_ : -r.apply(t_);
  r.theta_ = -theta_;
  return r;
}

Pose2d Transform::to_pose() const { return {CGAL::to_double(t_.x()), CGAL::to_double(t_.y()), theta_}; }

}  // namespace jig
