// Grasp features: the paper's 9 (spec section 8) and the project's extension.
#include "jig/grasp/features.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "jig/core/error.hpp"

namespace jig::grasp {

std::array<double, 9> paper_features(const Grasp3& g) {
  const auto& p = g.p;
  const auto& n = g.n;
  const Vec2d c = (p[0] + p[1] + p[2]) * (1.0 / 3.0);
  std::array<double, 9> f{};
  f[0] = n[0].dot(n[1]);
  f[1] = n[0].dot(n[2]);
  f[2] = n[1].dot(n[2]);
  for (int i = 0; i < 3; ++i) {
    const Vec2d d = p[i] - p[(i + 1) % 3];
    const double l = d.norm();
    if (!(l > 0)) throw std::invalid_argument(fmt::format("grasp features: points {} and {} coincide", i + 1, (i + 1) % 3 + 1));
    f[3 + i] = d.dot(n[i]) / l;
  }
  for (int i = 0; i < 3; ++i) {
    const Vec2d d = c - p[i];
    const double l = d.norm();
    if (!(l > 0)) throw std::invalid_argument(fmt::format("grasp features: point {} is the centroid", i + 1));
    f[6 + i] = d.dot(n[i]) / l;
  }
  return f;
}

namespace {
// Extension (this project): the paper's 9, then features that say how the
// grasp resists the support push and torques, all scale-free:
//   cross terms (p_i - p_j) x n_i / |p_i - p_j| (side of each normal),
//   the finger axis against the support normal: |u12 . n3| and u12 x n3,
//   the support point's offset from the finger axis / finger distance,
//   the support point's position along the finger axis (projection t in units of |p2-p1|),
//   the finger normals' alignment with the finger axis: u12 . n1, -u12 . n2,
//   the triangle's shape: 2*area / (sum of squared sides), and min/max side ratio.
constexpr std::size_t kExtExtra = 11;

std::vector<double> ext_features(const Grasp3& g) {
  const auto f9 = paper_features(g);
  std::vector<double> f(f9.begin(), f9.end());
  const auto& p = g.p;
  const auto& n = g.n;
  for (int i = 0; i < 3; ++i) {
    const Vec2d d = p[i] - p[(i + 1) % 3];
    f.push_back(d.cross(n[i]) / d.norm());
  }
  const Vec2d a = p[1] - p[0];
  const double la = a.norm();
  const Vec2d u{a.x / la, a.y / la};
  f.push_back(std::abs(u.dot(n[2])));
  f.push_back(u.cross(n[2]));
  const Vec2d r = p[2] - p[0];
  f.push_back(u.cross(r) / la);
  f.push_back(u.dot(r) / la);
  f.push_back(u.dot(n[0]));
  f.push_back(-u.dot(n[1]));
  const double s0 = (p[1] - p[0]).norm(), s1 = (p[2] - p[1]).norm(), s2 = (p[0] - p[2]).norm();
  f.push_back(std::abs(a.cross(r)) / (s0 * s0 + s1 * s1 + s2 * s2));
  f.push_back(std::min(std::min(s0, s1), s2) / std::max(std::max(s0, s1), s2));
  return f;
}
// "ext2": ext, then the finger pair's closure margins: the worse and the better
// alignment of a finger normal with the finger axis, min and max of (u.n1, -u.n2).
// Two-finger (Nguyen) closure is a threshold on the min: one linear feature.
constexpr std::size_t kExt2Extra = 2;

std::vector<double> ext2_features(const Grasp3& g) {
  std::vector<double> f = ext_features(g);
  const double a = f[16], b = f[17];
  f.push_back(std::min(a, b));
  f.push_back(std::max(a, b));
  return f;
}
}  // namespace

std::vector<std::string> feature_set_names() { return {"paper9", "ext", "ext2"}; }

std::size_t feature_count(const std::string& set) {
  if (set == "paper9") return 9;
  if (set == "ext") return 9 + kExtExtra;
  if (set == "ext2") return 9 + kExtExtra + kExt2Extra;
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
