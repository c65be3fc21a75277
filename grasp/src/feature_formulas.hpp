#pragma once
// The one definition of every grasp feature formula (internal to jig::grasp).
// Used by features.cpp (grasp_features, the reference) and by the SVM
// ranker's fast path (ranker.cpp), which must stay free of CGAL: this header
// includes only <algorithm> and <cmath>.
//
// Each feature is a numerator over a positive denominator. Here is the
// numerator, written on plain scalars (templated: double in both callers);
// the comment names the denominator. The callers differ only in how they
// divide: features.cpp divides each numerator by its own denominator, the
// fast path multiplies by one reciprocal shared by a triple's divisors
// (within a few ulps of each other; tested in test_learning.cpp).
//
// Notation (spec planning-model.md section 8): fingers p1, p2, support p3 [mm];
// n1, n2, n3 inward unit normals; j = i + 1 cyclic; c = (p1 + p2 + p3) / 3;
// a = p2 - p1, u = a / |a| (the finger axis), r = p3 - p1.
#include <algorithm>
#include <cmath>

namespace jig::grasp::formulas {

template <class T>
[[gnu::always_inline]] inline T dot(T ax, T ay, T bx, T by) {
  return ax * bx + ay * by;
}
template <class T>
[[gnu::always_inline]] inline T cross(T ax, T ay, T bx, T by) {
  return ax * by - ay * bx;
}

// ---- paper9: features 0..8 ----------------------------------------------------
// 0..2: n_i . n_j for (i, j) = (1, 2), (1, 3), (2, 3); no denominator.
template <class T>
[[gnu::always_inline]] inline T normals(T nix, T niy, T njx, T njy) {
  return dot(nix, niy, njx, njy);
}
// 3..5: (p_i - p_j) . n_i, over |p_i - p_j|; (dx, dy) = p_i - p_j [mm].
template <class T>
[[gnu::always_inline]] inline T side_along(T dx, T dy, T nx, T ny) {
  return dot(dx, dy, nx, ny);
}
// 6..8: (c - p_i) . n_i, over |c - p_i|. Scale-free: (ux, uy) may be any
// positive multiple of c - p_i (the fast path uses 3 (c - p_i)) [mm].
template <class T>
[[gnu::always_inline]] inline T centroid_along(T ux, T uy, T nx, T ny) {
  return dot(ux, uy, nx, ny);
}

// ---- ext: paper9, then features 9..19 -----------------------------------------
// 9..11: (p_i - p_j) x n_i, over |p_i - p_j| (the side each normal points to).
template <class T>
[[gnu::always_inline]] inline T side_across(T dx, T dy, T nx, T ny) {
  return cross(dx, dy, nx, ny);
}
// 12: |u . n3| and 13: u x n3, no denominator (u a unit vector).
template <class T>
[[gnu::always_inline]] inline T support_normal_along_axis(T ux, T uy, T n3x, T n3y) {
  return std::abs(dot(ux, uy, n3x, n3y));
}
template <class T>
[[gnu::always_inline]] inline T support_normal_across_axis(T ux, T uy, T n3x, T n3y) {
  return cross(ux, uy, n3x, n3y);
}
// 14: u x r, over |a| (the support's offset from the finger axis per finger distance);
// 15: u . r, over |a| (its position along the axis, in units of |a|).
template <class T>
[[gnu::always_inline]] inline T support_offset(T ux, T uy, T rx, T ry) {
  return cross(ux, uy, rx, ry);
}
template <class T>
[[gnu::always_inline]] inline T support_position(T ux, T uy, T rx, T ry) {
  return dot(ux, uy, rx, ry);
}
// 16: u . n1 and 17: -u . n2, no denominator (each finger normal against the axis).
template <class T>
[[gnu::always_inline]] inline T finger1_on_axis(T ux, T uy, T n1x, T n1y) {
  return dot(ux, uy, n1x, n1y);
}
template <class T>
[[gnu::always_inline]] inline T finger2_on_axis(T ux, T uy, T n2x, T n2y) {
  return -dot(ux, uy, n2x, n2y);
}
// 18: |a x r| = 2 * area, over the sum of the squared sides [mm^2].
template <class T>
[[gnu::always_inline]] inline T triangle_area2(T ax, T ay, T rx, T ry) {
  return std::abs(cross(ax, ay, rx, ry));
}
// 19: the shortest side, over the longest (side lengths [mm]).
template <class T>
[[gnu::always_inline]] inline T shortest_side(T l12, T l23, T l31) {
  return std::min(std::min(l12, l23), l31);
}
template <class T>
[[gnu::always_inline]] inline T longest_side(T l12, T l23, T l31) {
  return std::max(std::max(l12, l23), l31);
}
template <class T>
[[gnu::always_inline]] inline T sum_squared_sides(T l12, T l23, T l31) {
  return l12 * l12 + l23 * l23 + l31 * l31;
}

// ---- ext2: ext, then features 20, 21 --------------------------------------------
// The finger pair's closure margins: the worse and the better of features 16, 17.
template <class T>
[[gnu::always_inline]] inline T worse_finger(T f16, T f17) {
  return std::min(f16, f17);
}
template <class T>
[[gnu::always_inline]] inline T better_finger(T f16, T f17) {
  return std::max(f16, f17);
}

// Feature counts of the sets.
inline constexpr int kPaper9 = 9, kExt = 20, kExt2 = 22;

}  // namespace jig::grasp::formulas
