#pragma once
// Grasp feature vectors (spec planning-model.md section 8, after the source
// paper, section IV-E). No CGAL.
#include <array>
#include <string>
#include <vector>

#include "jig/core/types.hpp"

namespace jig::grasp {

// A 3-contact grasp: points 0, 1 are the fingers, 2 the support contact [mm],
// n the inward unit normals (the CSV's p1..p3, n1..n3).
struct Grasp3 {
  std::array<Vec2d, 3> p;
  std::array<Vec2d, 3> n;
};

// The paper's 9 features, in the spec's order, with c = (p1+p2+p3)/3, j = i+1 cyclic:
//   n1.n2, n1.n3, n2.n3,
//   (p_i - p_j).n_i / |p_i - p_j|  for i = 1, 2, 3,
//   (c - p_i).n_i / |c - p_i|      for i = 1, 2, 3.
// Precondition: the three points distinct and c != p_i (else throws InputError naming the point).
std::array<double, 9> paper_features(const Grasp3& g);

// Named feature sets for the learned ranker: "paper9" (the 9 above, exactly)
// and "ext" (paper9 followed by features of this project, see features.cpp).
// Throws InputError naming the set when unknown.
std::vector<double> grasp_features(const Grasp3& g, const std::string& set);
std::size_t feature_count(const std::string& set);  // throws InputError when unknown
std::vector<std::string> feature_set_names();

}  // namespace jig::grasp
