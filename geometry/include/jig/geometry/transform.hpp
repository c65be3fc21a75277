#pragma once
// Exact rigid transforms. The rotation is a rational point on the unit circle
// (c, s) with c^2 + s^2 = 1 exactly, within kRotationTolerance of the angle
// asked for, so transformed polygons stay exact and rigid.
#include "jig/geometry/polygon.hpp"

namespace jig {

// Largest difference between the angle asked for and the exact rotation [rad].
inline constexpr double kRotationTolerance = 1e-12;

class Transform {
 public:
  Transform() = default;  // identity
  // [tx, ty, theta]; the rotation is approximated within kRotationTolerance.
  // Precondition: finite values (checked, throws InputError).
  static Transform from_pose(const Pose2d& pose);
  static Transform translation(const Vector& t);

  Point apply(const Point& p) const;
  Vector apply(const Vector& v) const;  // rotation only
  Polygon apply(const Polygon& poly) const;
  Transform compose(const Transform& o) const;  // (this ∘ o)(p) = this(o(p))
  Transform inverse() const;

  Pose2d to_pose() const;  // doubles; theta = nominal angle (tracks the input)
  const FT& cos() const { return c_; }
  const FT& sin() const { return s_; }
  const Vector& offset() const { return t_; }

 private:
  FT c_ = 1, s_ = 0;      // exact rotation
  Vector t_{0, 0};        // exact translation [mm]
  double theta_ = 0.0;    // nominal angle [rad] for output
};

// Exact rational (c, s), c^2 + s^2 = 1, with |atan2(s, c) - theta| <= tol.
std::pair<FT, FT> rational_rotation(double theta, double tol = kRotationTolerance);

}  // namespace jig
