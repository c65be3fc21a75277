#pragma once
// Small double value types for the file boundary (scene, plan, vision, arm).
// No CGAL here: exact types live in kernel.hpp and are used inside .cpp files.
#include <array>
#include <cmath>

#include "jig/core/assert.hpp"

namespace jig {

// A point or vector in the table frame [mm].
struct Vec2d {
  double x = 0.0;  // [mm]
  double y = 0.0;  // [mm]
  friend bool operator==(const Vec2d&, const Vec2d&) = default;
  Vec2d operator+(Vec2d o) const { return {x + o.x, y + o.y}; }
  Vec2d operator-(Vec2d o) const { return {x - o.x, y - o.y}; }
  Vec2d operator*(double s) const { return {x * s, y * s}; }
  double dot(Vec2d o) const { return x * o.x + y * o.y; }
  double cross(Vec2d o) const { return x * o.y - y * o.x; }
  double norm() const { return std::hypot(x, y); }
};

// The unit vector along v. Precondition: v is non-zero and finite (JIG_ASSERT).
inline Vec2d unit(Vec2d v) {
  const double n = v.norm();
  JIG_ASSERT(n > 0 && std::isfinite(n), "unit() of a zero or non-finite vector");
  return {v.x / n, v.y / n};
}

// A rigid transform [tx, ty, theta] (spec section 2): p -> R(theta) p + t.
// tx, ty [mm], theta [rad], counter-clockwise positive.
struct Pose2d {
  double tx = 0.0;
  double ty = 0.0;
  double theta = 0.0;
  friend bool operator==(const Pose2d&, const Pose2d&) = default;
  Vec2d apply(Vec2d p) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {c * p.x - s * p.y + tx, s * p.x + c * p.y + ty};
  }
  // (this ∘ o)(p) = this(o(p)).
  Pose2d compose(const Pose2d& o) const {
    const Vec2d t = apply({o.tx, o.ty});
    return {t.x, t.y, theta + o.theta};
  }
  Pose2d inverse() const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {-(c * tx + s * ty), -(-s * tx + c * ty), -theta};
  }
};

}  // namespace jig
