#pragma once
// Grasp closure in the plane (spec planning-model.md section 4), no CGAL here.
// Exact functions decide on the given doubles as exact rationals: friction-cone
// edges n -/+ mu*t (t = n rotated +90 deg) are used unnormalised, so no square
// root enters and the verdict is exact (double filter, then interval, then
// rational arithmetic).
#include <array>

#include "jig/core/types.hpp"

namespace jig::grasp {

// A point contact: position [mm], inward normal (any non-zero length) and
// Coulomb friction coefficient (>= 0). Precondition: n_in != 0, mu >= 0, finite.
struct PointContact {
  Vec2d p;
  Vec2d n_in;
  double mu = 0.0;
};

// Nguyen's antipodal test: the segment c1-c2 lies strictly inside both friction
// cones (d = p2 - p1 strictly inside cone 1, -d strictly inside cone 2).
// Exact. mu = 0 is never closed (cones have empty interior).
bool two_finger_closed(const PointContact& c1, const PointContact& c2);
// Same test in plain double arithmetic (reference for agreement tests only).
bool two_finger_closed_double(const PointContact& c1, const PointContact& c2);

// Force closure of three contacts: the six cone-edge wrenches
// (f, p x f) positively span R^3. Exact.
bool force_closed(const std::array<PointContact, 3>& contacts);
// Same in plain double arithmetic (reference for agreement tests only).
bool force_closed_double(const std::array<PointContact, 3>& contacts);

// The witness behind a force-closure verdict, computed exactly, rounded to
// doubles for display. Wrench k (0..5) is contact k/2, edge n - mu t (even k)
// or n + mu t (odd k), as (fx, fy, p x f) with the torque about the origin.
struct ClosureCertificate {
  bool closed = false;
  std::array<std::array<double, 3>, 6> wrenches{};
  // closed: weights > 0 with sum_k lambda_k w_k = 0 (and the w_k span R^3).
  std::array<double, 6> lambda{};
  // not closed and rank 3: v != 0 with v . w_k <= 0 for all k (a separating
  // wrench-space functional). Zero when the wrenches do not span R^3.
  std::array<double, 3> separator{};
  bool rank_deficient = false;  // the wrenches span less than R^3
};
ClosureCertificate closure_certificate(const std::array<PointContact, 3>& contacts);

// Ferrari-Canny epsilon (L1, "sum of normal forces <= 1"): radius of the
// largest origin-centred ball inside the convex hull of the six wrenches
// (u -/+ mu t', torque / torque_scale) with u the unit inward normal and t' = u
// rotated +90 deg, torque taken about `torque_origin` [mm] and divided by
// `torque_scale` [mm] (the planner uses the assembled pair's area centroid and
// the largest centroid-vertex distance, so epsilon is dimensionless and in
// [0, 1]). 0 when not force closed. Double arithmetic.
// Precondition: torque_scale > 0 (else throws InputError with the value).
double ferrari_canny(const std::array<PointContact, 3>& contacts, Vec2d torque_origin, double torque_scale);

}  // namespace jig::grasp
