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

TEST(GraspContacts, BadInput) {
  const std::vector<Vec2d> sq{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  EXPECT_THROW(sample_boundary(sq, {0.0, true, 0.0}), InputError);
  EXPECT_THROW(sample_boundary(sq, {1.0, true, -1.0}), InputError);
  const std::vector<Vec2d> bow{{0, 0}, {10, 10}, {10, 0}, {0, 10}};
  const std::string msg = test::error_of<InvalidPolygon>([&] { (void)sample_boundary(bow, {1.0, true, 0.0}); });
  EXPECT_FALSE(msg.empty());
}

}  // namespace
}  // namespace jig::grasp
