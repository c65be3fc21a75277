// Grasp features: the paper's 9 (spec section 8) and the project's extension.
#include "jig/grasp/features.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "feature_formulas.hpp"
#include "jig/core/error.hpp"

namespace jig::grasp {

namespace fm = formulas;

std::array<double, 9> paper_features(const Grasp3& g) {
  const auto& p = g.p;
  const auto& n = g.n;
  const Vec2d c = (p[0] + p[1] + p[2]) * (1.0 / 3.0);
  std::array<double, 9> f{};
  f[0] = fm::normals(n[0].x, n[0].y, n[1].x, n[1].y);
  f[1] = fm::normals(n[0].x, n[0].y, n[2].x, n[2].y);
  f[2] = fm::normals(n[1].x, n[1].y, n[2].x, n[2].y);
  for (int i = 0; i < 3; ++i) {
    const Vec2d d = p[i] - p[(i + 1) % 3];
    const double l = d.norm();
    if (!(l > 0))
      throw InputError(fmt::format("grasp features: points {} and {} coincide at ({}, {})", i + 1, (i + 1) % 3 + 1,
                                   p[i].x, p[i].y));
    f[3 + i] = fm::side_along(d.x, d.y, n[i].x, n[i].y) / l;
  }
  for (int i = 0; i < 3; ++i) {
    const Vec2d d = c - p[i];
    const double l = d.norm();
    if (!(l > 0))
      throw InputError(fmt::format("grasp features: point {} ({}, {}) is the centroid", i + 1, p[i].x, p[i].y));
    f[6 + i] = fm::centroid_along(d.x, d.y, n[i].x, n[i].y) / l;
  }
  return f;
}

namespace {
// Extension (this project): the paper's 9, then features that say how the
// grasp resists the support push and torques, all scale-free (the formulas:
// feature_formulas.hpp, features 9..19).
constexpr std::size_t kExtExtra = fm::kExt - fm::kPaper9;

std::vector<double> ext_features(const Grasp3& g) {
  const auto f9 = paper_features(g);
  std::vector<double> f(f9.begin(), f9.end());
  const auto& p = g.p;
  const auto& n = g.n;
  for (int i = 0; i < 3; ++i) {
    const Vec2d d = p[i] - p[(i + 1) % 3];
    f.push_back(fm::side_across(d.x, d.y, n[i].x, n[i].y) / d.norm());
  }
  const Vec2d a = p[1] - p[0];
  const double la = a.norm();
  const Vec2d u{a.x / la, a.y / la};
  f.push_back(fm::support_normal_along_axis(u.x, u.y, n[2].x, n[2].y));
  f.push_back(fm::support_normal_across_axis(u.x, u.y, n[2].x, n[2].y));
  const Vec2d r = p[2] - p[0];
  f.push_back(fm::support_offset(u.x, u.y, r.x, r.y) / la);
  f.push_back(fm::support_position(u.x, u.y, r.x, r.y) / la);
  f.push_back(fm::finger1_on_axis(u.x, u.y, n[0].x, n[0].y));
  f.push_back(fm::finger2_on_axis(u.x, u.y, n[1].x, n[1].y));
  const double s0 = (p[1] - p[0]).norm(), s1 = (p[2] - p[1]).norm(), s2 = (p[0] - p[2]).norm();
  f.push_back(fm::triangle_area2(a.x, a.y, r.x, r.y) / fm::sum_squared_sides(s0, s1, s2));
  f.push_back(fm::shortest_side(s0, s1, s2) / fm::longest_side(s0, s1, s2));
  return f;
}
// "ext2": ext, then the finger pair's closure margins (features 20, 21).
// Two-finger (Nguyen) closure is a threshold on the worse: one linear feature.
constexpr std::size_t kExt2Extra = fm::kExt2 - fm::kExt;

std::vector<double> ext2_features(const Grasp3& g) {
  std::vector<double> f = ext_features(g);
  const double a = f[16], b = f[17];
  f.push_back(fm::worse_finger(a, b));
  f.push_back(fm::better_finger(a, b));
  return f;
}
}  // namespace

std::vector<std::string> feature_set_names() { return {"paper9", "ext", "ext2"}; }

std::size_t feature_count(const std::string& set) {
  if (set == "paper9") return fm::kPaper9;
  if (set == "ext") return fm::kPaper9 + kExtExtra;
  if (set == "ext2") return fm::kPaper9 + kExtExtra + kExt2Extra;
  throw InputError(fmt::format("unknown feature set \"{}\" (known: paper9, ext, ext2)", set));
}

std::vector<double> grasp_features(const Grasp3& g, const std::string& set) {
  if (set == "paper9") {
    const auto f = paper_features(g);
    return {f.begin(), f.end()};
  }
  if (set == "ext") return ext_features(g);
  if (set == "ext2") return ext2_features(g);
  throw InputError(fmt::format("unknown feature set \"{}\" (known: paper9, ext, ext2)", set));
}

}  // namespace jig::grasp
