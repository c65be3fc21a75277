#pragma once
// Private: exact closure predicates on contacts whose normals are exact
// rationals (edge normals of exactly transformed polygons). CGAL number types
// only (no kernel), included from grasp/src only.
#include <CGAL/Exact_rational.h>
#include <CGAL/Interval_nt.h>

#include <array>

#include "jig/grasp/closure.hpp"

namespace jig::grasp::detail {

using Q = CGAL::Exact_rational;
using Iv = CGAL::Interval_nt<false>;  // needs CGAL::Protect_FPU_rounding around arithmetic

// A contact for the exact tests. p, mu are doubles (exact rationals); the
// inward normal is exact (q), with a double approximation (d, the nearest
// double of each coordinate) and an enclosing interval (iv).
struct XContact {
  double px = 0, py = 0;
  double nx = 0, ny = 0;  // approximation of (qx, qy)
  Q qx, qy;
  Iv ix, iy;
  double mu = 0;
};

// Builds from doubles (normal taken exactly as given).
XContact make_contact(const PointContact& c);
// Builds from an exact normal.
XContact make_contact(double px, double py, const Q& nx, const Q& ny, double mu);

bool two_finger_closed(const XContact& c1, const XContact& c2);
bool force_closed(const std::array<const XContact*, 3>& c);

}  // namespace jig::grasp::detail
