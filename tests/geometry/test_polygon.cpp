#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "helpers.hpp"
#include "jig/core/error.hpp"
#include "jig/corpus/random_polygon.hpp"
#include "jig/geometry/transform.hpp"

namespace jig {
namespace {
using test::error_of;
constexpr double kPi = std::numbers::pi;

TEST(Polygon, StoresCounterClockwise) {
  const Polygon cw = test::poly({{0, 0}, {0, 1}, {1, 1}, {1, 0}});
  EXPECT_GT(cw.area(), 0);
  EXPECT_EQ(cw.area(), 1);
  EXPECT_EQ(cw.size(), 4u);
}

TEST(Polygon, DropsRepeatedClosingAndConsecutivePoints) {
  const Polygon p = test::poly({{0, 0}, {2, 0}, {2, 0}, {2, 2}, {0, 2}, {0, 0}});
  EXPECT_EQ(p.size(), 4u);
}

TEST(Polygon, KeepsCollinearVertices) {
  const Polygon p = test::poly({{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}});
  EXPECT_EQ(p.size(), 5u);
  EXPECT_EQ(p.area(), 4);
}

TEST(Polygon, RejectsTooFewVertices) {
  EXPECT_EQ(error_of([] { test::poly({{0, 0}, {1, 1}, {0, 0}}); }), "polygon: fewer than 3 distinct vertices (2)");
}

TEST(Polygon, RejectsZeroArea) {
  EXPECT_EQ(error_of([] { test::poly({{0, 0}, {1, 1}, {2, 2}}); }),
            "polygon: zero area (all 3 vertices collinear)");
}

TEST(Polygon, RejectsNonFinite) {
  const std::string msg = error_of([] { test::poly({{0, 0}, {NAN, 1}, {2, 0}}); });
  EXPECT_EQ(msg, "polygon: vertex 1 is not finite (nan, 1)");
}

TEST(Polygon, RejectsBowTieNamingBothEdges) {
  const std::string msg = error_of([] { test::poly({{0, 0}, {2, 2}, {2, 0}, {0, 2}}); });
  EXPECT_EQ(msg, "polygon: not simple: edge 0 (0, 0)-(2, 2) and edge 2 (2, 0)-(0, 2) intersect");
}

TEST(Polygon, RejectsSpikeFoldingBack) {
  // Edge 1 goes out along the x axis and edge 2 comes back over it.
  const std::string msg = error_of([] { test::poly({{0, 0}, {2, 0}, {4, 0}, {3, 0}, {3, 2}}); });
  EXPECT_NE(msg.find("not simple"), std::string::npos) << msg;
}

TEST(Polygon, RejectsVertexTouchingAnotherEdge) {
  // Vertex (1, 0) lies on edge (0,0)-(2,0)... as a pinch: not simple.
  const std::string msg = error_of([] { test::poly({{0, 0}, {2, 0}, {2, 2}, {1, 0}, {0, 2}}); });
  EXPECT_NE(msg.find("not simple: edge 0 (0, 0)-(2, 0) and edge 2 (2, 2)-(1, 0)"), std::string::npos) << msg;
}

TEST(Polygon, HugeAndTinyCoordinatesAreExact) {
  const Polygon huge = test::rect(1e6, 1e6, 1e6 + 3, 1e6 + 7);
  EXPECT_EQ(huge.area(), 21);
  const Polygon tiny = test::rect(0, 0, 1e-3, 2e-3);
  EXPECT_EQ(tiny.area(), FT(1e-3) * FT(2e-3));
}

TEST(Transform, RationalRotationIsOnTheUnitCircleAndClose) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-20, 20);
  for (int i = 0; i < test::cases(5000); ++i) {
    const double theta = i < 8 ? std::vector<double>{0, kPi / 2, kPi, 2 * kPi, -kPi / 2, 1e-9, -1e-13, 3 * kPi}[i]
                               : angle(rng);
    const auto [c, s] = rational_rotation(theta);
    ASSERT_EQ(c * c + s * s, 1) << theta;
    const double got = std::atan2(CGAL::to_double(s), CGAL::to_double(c));
    const double err = std::remainder(got - theta, 2 * kPi);
    ASSERT_LE(std::abs(err), kRotationTolerance) << "theta " << theta;
  }
}

TEST(Transform, QuarterAndHalfTurnsAreExact) {
  EXPECT_EQ(rational_rotation(0), std::make_pair(FT(1), FT(0)));
  EXPECT_EQ(rational_rotation(kPi / 2), std::make_pair(FT(0), FT(1)));
  EXPECT_EQ(rational_rotation(kPi), std::make_pair(FT(-1), FT(0)));
  EXPECT_EQ(rational_rotation(-kPi / 2), std::make_pair(FT(0), FT(-1)));
  EXPECT_EQ(rational_rotation(2 * kPi), std::make_pair(FT(1), FT(0)));
}

TEST(Transform, ComposeAndInverseAreExact) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-100, 100), a(-4, 4);
  const Polygon p = Polygon::from_points(random_star_polygon(rng, 12));
  for (int i = 0; i < test::cases(300); ++i) {
    const Transform t1 = Transform::from_pose({u(rng), u(rng), a(rng)});
    const Transform t2 = Transform::from_pose({u(rng), u(rng), a(rng)});
    const Point x(u(rng), u(rng));
    ASSERT_EQ(t1.compose(t2).apply(x), t1.apply(t2.apply(x)));
    ASSERT_EQ(t1.inverse().apply(t1.apply(x)), x);
    const Polygon moved = t1.apply(p);
    ASSERT_EQ(moved.area(), p.area());  // rigid, exactly
  }
}

TEST(Transform, PoseRoundTripMatchesDoubles) {
  const Pose2d pose{10, -5, 0.3};
  const Transform t = Transform::from_pose(pose);
  const Vec2d got = to_double(t.apply(Point(3, 4)));
  const Vec2d want = pose.apply({3, 4});
  EXPECT_NEAR(got.x, want.x, 1e-9);
  EXPECT_NEAR(got.y, want.y, 1e-9);
  EXPECT_EQ(t.to_pose(), pose);
}

TEST(Transform, RejectsNonFinitePose) {
  EXPECT_EQ(error_of([] { Transform::from_pose({0, INFINITY, 0}); }), "transform is not finite [0, inf, 0]");
}

TEST(RandomPolygon, StarPolygonsAreSimple) {
  std::mt19937_64 rng(3);
  for (int i = 0; i < test::cases(500); ++i) {
    const int n = 3 + static_cast<int>(rng() % 498);
    StarPolygonOptions o;
    o.smooth = (i % 2) == 0;
    o.grid = (i % 3 == 0) ? 1.0 : 0.0;
    const auto pts = random_star_polygon(rng, n, o);
    ASSERT_NO_THROW(Polygon::from_points(pts)) << i;
    if (o.grid == 0) {
      ASSERT_EQ(static_cast<int>(pts.size()), n);
    }
  }
}

}  // namespace
}  // namespace jig
