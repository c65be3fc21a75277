// Contact sampling: spacing, midpoints, spec normals, smoothing.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "helpers.hpp"
#include "jig/core/error.hpp"
#include "jig/grasp/contacts.hpp"

namespace jig::grasp {
namespace {

TEST(GraspContacts, RectangleSamplesAndNormals) {
  // 10 x 4 rectangle, CCW from (0,0), spacing 3 mm, perimeter 28.
  const std::vector<Vec2d> ccw{{0, 0}, {10, 0}, {10, 4}, {0, 4}};
  const auto s = sample_boundary(ccw, {3.0, true, 0.0});
  // Vertices at arc 0, 10, 14, 24. Arc samples at 0, 3, ..., 27 minus those on
  // vertices (0, 24) = 8, plus the midpoints at arc 5, 12, 19, 26 of which 12 is
  // already an arc sample = 11.
  ASSERT_EQ(s.size(), 11u);
  for (const auto& c : s) {
    EXPECT_GT(c.t, 0.0);
    EXPECT_LT(c.t, 1.0);
    // Inward normals of an axis-aligned rectangle point to its inside.
    const Vec2d inside = c.point + c.normal_in * 1e-3;
    EXPECT_TRUE(inside.x > 0 && inside.x < 10 && inside.y > 0 && inside.y < 4) << c.point.x << "," << c.point.y;
    EXPECT_NEAR(c.normal_in.norm(), 1.0, 1e-15);
  }
  for (std::size_t i = 1; i < s.size(); ++i) EXPECT_LT(s[i - 1].arc, s[i].arc);  // boundary order
  // First CCW edge is (0,0)->(10,0): a sample at arc 3 is (3, 0) with normal (0, 1).
  EXPECT_EQ(s[0].point, (Vec2d{3, 0}));
  EXPECT_EQ(s[0].normal_in, (Vec2d{0, 1}));
  // Given clockwise, the polygon is stored CCW: normals still point inside.
  const std::vector<Vec2d> cw{{0, 0}, {0, 4}, {10, 4}, {10, 0}};
  const auto r = sample_boundary(cw, {3.0, true, 0.0});
  EXPECT_GE(r.size(), 11u);
  for (const auto& c : r) {
    const Vec2d inside = c.point + c.normal_in * 1e-3;
    EXPECT_TRUE(inside.x > 0 && inside.x < 10 && inside.y > 0 && inside.y < 4);
  }
}

TEST(GraspContacts, MidpointsOptional) {
  const std::vector<Vec2d> sq{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  EXPECT_EQ(sample_boundary(sq, {100.0, true, 0.0}).size(), 4u);   // midpoints only
  EXPECT_EQ(sample_boundary(sq, {100.0, false, 0.0}).size(), 0u);  // vertex 0 skipped
  EXPECT_EQ(sample_boundary(sq, {1.0, false, 0.0}).size(), 36u);   // 40 arc positions minus 4 vertices
  EXPECT_EQ(sample_boundary(sq, {1.0, true, 0.0}).size(), 36u);    // midpoints coincide with arc samples
}

TEST(GraspContacts, SmoothedNormalsReduceNoise) {
  // A circle of radius 50 with radial jitter: smoothed normals are closer to radial.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::vector<Vec2d> ring;
  for (int k = 0; k < 400; ++k) {
    const double a = 2 * std::numbers::pi * k / 400;
    const double r = 50 + noise(rng);
    ring.push_back({r * std::cos(a), r * std::sin(a)});
  }
  auto err = [&](double radius) {
    double e = 0;
    const auto s = sample_boundary(ring, {1.0, false, radius});
    for (const auto& c : s) {
      const Vec2d radial{-c.point.x / c.point.norm(), -c.point.y / c.point.norm()};
      e += std::acos(std::min(1.0, c.normal_in.dot(radial)));
    }
    return e / static_cast<double>(s.size());
  };
  const double raw = err(0.0), smooth = err(3.0);
  EXPECT_GT(raw, 0.1);  // noisy normals (mean angular error > 0.1 rad)
  EXPECT_LT(smooth, raw / 2);
}

// A random simple polygon: a star of n vertices at sorted angles and random radii.
std::vector<Vec2d> random_star(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> radius(10, 40), jitter(0.2, 0.8);
  std::vector<Vec2d> p;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * (k + jitter(rng)) / n, r = radius(rng);
    p.push_back({r * std::cos(a), r * std::sin(a)});
  }
  return p;
}
double min_turn(const std::vector<Vec2d>& p) {  // [rad] smallest turning angle at a vertex
  double m = 1e9;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2d u = p[i] - p[(i + p.size() - 1) % p.size()], v = p[(i + 1) % p.size()] - p[i];
    m = std::min(m, std::abs(std::atan2(u.x * v.y - u.y * v.x, u.dot(v))));
  }
  return m;
}

// Where every vertex turns by corner_angle or more, the rule samples every
// edge midpoint, as corner_angle = 0 (the rule before it) does: the same samples.
TEST(GraspContacts, CornerRuleKeepsEveryMidpointAtCorners) {
  std::mt19937_64 rng(20261223);
  std::uniform_int_distribution<int> n(3, 40);
  std::uniform_real_distribution<double> spacing(0.5, 6);
  int compared = 0;
  for (int i = 0; i < test::cases(3000); ++i) {
    const auto p = random_star(rng, n(rng));
    if (min_turn(p) < 2 * kCornerAngle) continue;
    SamplingOptions o;
    o.spacing = spacing(rng);
    SamplingOptions all = o;
    all.corner_angle = 0;
    const auto a = sample_boundary(p, o), b = sample_boundary(p, all);
    ASSERT_EQ(a.size(), b.size()) << "case " << i;
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k].point, b[k].point) << "case " << i;
      EXPECT_EQ(a[k].edge, b[k].edge) << "case " << i;
    }
    ++compared;
  }
  EXPECT_GT(compared, test::cases(3000) / 2);
}

// Cutting each edge into k collinear pieces (a resampled outline): the old
// rule's count grows with k (a midpoint per piece), the corner rule's does not
// grow beyond one midpoint per piece at least `spacing` long; every sample
// still lies on an original edge with that edge's normal.
TEST(GraspContacts, CollinearPiecesAddNoSamples) {
  std::mt19937_64 rng(20261224);
  std::uniform_int_distribution<int> n(3, 12), pieces(2, 60);
  for (int i = 0; i < test::cases(500); ++i) {
    const auto p = random_star(rng, n(rng));
    const int k = pieces(rng);
    std::vector<Vec2d> cut;
    double perimeter = 0;
    for (std::size_t e = 0; e < p.size(); ++e) {
      const Vec2d a = p[e], b = p[(e + 1) % p.size()];
      perimeter += (b - a).norm();
      for (int j = 0; j < k; ++j) cut.push_back(a + (b - a) * (static_cast<double>(j) / k));
    }
    SamplingOptions o;
    o.spacing = 2;
    SamplingOptions all = o;
    all.corner_angle = 0;
    const std::size_t whole = sample_boundary(p, o).size();
    const auto c = sample_boundary(cut, o);
    EXPECT_LE(c.size(), whole + static_cast<std::size_t>(perimeter / o.spacing)) << "case " << i << ", " << k << " pieces";
    EXPECT_GE(sample_boundary(cut, all).size(), p.size() * static_cast<std::size_t>(k)) << "case " << i;
    for (const ContactSample& s : c) {
      const std::size_t e = s.edge / static_cast<std::size_t>(k);  // the original edge
      const Vec2d a = p[e], b = p[(e + 1) % p.size()], d = b - a;
      const Vec2d n_in = Vec2d{-d.y, d.x} * (1.0 / d.norm());
      EXPECT_NEAR(std::abs(d.x * (s.point.y - a.y) - d.y * (s.point.x - a.x)) / d.norm(), 0.0, 1e-9) << "case " << i;
      EXPECT_NEAR(s.normal_in.dot(n_in), 1.0, 1e-9) << "case " << i;
    }
  }
}

TEST(GraspContacts, BadInput) {
  const std::vector<Vec2d> sq{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  EXPECT_THROW(sample_boundary(sq, {0.0, true, 0.0}), InputError);
  EXPECT_THROW(sample_boundary(sq, {1.0, true, -1.0}), InputError);
  for (const double bad : {-0.1, 3.5, std::nan("")}) {
    SamplingOptions o;
    o.corner_angle = bad;
    const std::string m = test::error_of<InputError>([&] { (void)sample_boundary(sq, o); });
    EXPECT_NE(m.find("corner angle"), std::string::npos) << m;
    EXPECT_NE(m.find("must be in [0, pi]"), std::string::npos) << m;
  }
  const std::vector<Vec2d> bow{{0, 0}, {10, 10}, {10, 0}, {0, 10}};
  const std::string msg = test::error_of<InvalidPolygon>([&] { (void)sample_boundary(bow, {1.0, true, 0.0}); });
  EXPECT_FALSE(msg.empty());
}

}  // namespace
}  // namespace jig::grasp
