#include <numbers>
#include <gtest/gtest.h>

#include <random>

#include "helpers.hpp"
#include "jig/geometry/contact.hpp"
#include "jig/geometry/predicates.hpp"
#include "jig/corpus/random_polygon.hpp"
#include "jig/geometry/transform.hpp"

namespace jig {
namespace {
using test::poly;
using test::rect;

ContactResult slide(const Polygon& m, std::vector<Polygon> obstacles, Vector d) {
  const ContactResult fast = translate_until_contact(m, obstacles, d);
  const ContactResult brute = translate_until_contact_brute(m, obstacles, d);
  EXPECT_EQ(fast.status, brute.status);
  if (fast.status == ContactStatus::contact && brute.status == ContactStatus::contact) {
    EXPECT_EQ(fast.t, brute.t);
    EXPECT_EQ(fast.features.size(), brute.features.size());
  }
  return fast;
}

TEST(Contact, SquareIntoWall) {
  const ContactResult r = slide(rect(0, 0, 1, 1), {rect(5, -10, 6, 10)}, Vector(2, 0));
  ASSERT_EQ(r.status, ContactStatus::contact);
  EXPECT_EQ(r.t, 2);  // 4 mm at speed 2
  EXPECT_EQ(r.obstacle, 0u);
  ASSERT_EQ(r.features.size(), 2u);  // both right vertices reach the wall's left edge
  for (const auto& f : r.features) {
    EXPECT_TRUE(f.moving_vertex);
    EXPECT_EQ(f.point.x(), 5);
  }
}

TEST(Contact, NearestOfSeveralObstacles) {
  const ContactResult r = slide(rect(0, 0, 1, 1), {rect(9, 0, 10, 1), rect(3, 0.5, 4, 3), rect(-5, 0, -4, 1)}, Vector(1, 0));
  ASSERT_EQ(r.status, ContactStatus::contact);
  EXPECT_EQ(r.t, 2);
  EXPECT_EQ(r.obstacle, 1u);
}

TEST(Contact, FlushSlideAlongWallIsFree) {
  EXPECT_EQ(slide(rect(0, 1, 1, 2), {rect(-10, 0, 10, 1)}, Vector(1, 0)).status, ContactStatus::free);
}

TEST(Contact, TouchingAndPushingInStopsAtZero) {
  const ContactResult r = slide(rect(0, 1, 1, 2), {rect(-10, 0, 10, 1)}, Vector(0, -1));
  ASSERT_EQ(r.status, ContactStatus::contact);
  EXPECT_EQ(r.t, 0);
}

TEST(Contact, TouchingAndMovingAwayIsFree) {
  EXPECT_EQ(slide(rect(0, 1, 1, 2), {rect(-10, 0, 10, 1)}, Vector(0, 1)).status, ContactStatus::free);
}

TEST(Contact, OverlapAtStartIsReported) {
  EXPECT_EQ(slide(rect(0, 0, 2, 2), {rect(1, 1, 3, 3)}, Vector(1, 0)).status, ContactStatus::overlap_at_start);
}

TEST(Contact, VertexOnVertexDiagonal) {
  const ContactResult r = slide(rect(0, 0, 1, 1), {rect(3, 3, 4, 4)}, Vector(1, 1));
  ASSERT_EQ(r.status, ContactStatus::contact);
  EXPECT_EQ(r.t, 2);
}

TEST(Contact, CornerPassesCornerWithoutOverlap) {
  // The moving square's corner runs exactly through the obstacle's corner
  // without entering it: no contact time.
  EXPECT_EQ(slide(rect(0, 0, 1, 1), {rect(3, 1, 4, 2)}, Vector(1, 0)).status, ContactStatus::free);
}

TEST(Contact, GrazingTipIsFree) {
  const Polygon tri = poly({{5, 1}, {6, 3}, {4, 3}});  // tip touches y = 1 line
  EXPECT_EQ(slide(rect(0, 0, 1, 1), {tri}, Vector(1, 0)).status, ContactStatus::free);
}

TEST(Contact, PegIntoNonConvexSlot) {
  // A U-shaped slot opening to the left; a peg slides in between the arms and
  // stops at the bottom of the slot, not at the arms' ends.
  const Polygon u = poly({{10, 0}, {20, 0}, {20, 6}, {10, 6}, {10, 4}, {16, 4}, {16, 2}, {10, 2}});
  const ContactResult r = slide(rect(0, 2, 4, 4), {u}, Vector(1, 0));
  ASSERT_EQ(r.status, ContactStatus::contact);
  EXPECT_EQ(r.t, 12);  // right edge 4 -> 16
}

TEST(Contact, DirectionNeedNotBeUnit) {
  const ContactResult r = slide(rect(0, 0, 1, 1), {rect(4, 0, 5, 1)}, Vector(FT(1) / 3, 0));
  ASSERT_EQ(r.status, ContactStatus::contact);
  EXPECT_EQ(r.t, 9);
}

#if JIG_ASSERTIONS
// A zero direction is a caller's bug: JIG_ASSERT aborts naming it (assertions
// are on in Debug and in the CI sanitizer build).
TEST(ContactDeathTest, ZeroDirectionIsABug) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const std::vector<Polygon> obstacles{rect(4, 0, 5, 1)};
  EXPECT_DEATH(translate_until_contact(rect(0, 0, 1, 1), obstacles, Vector(0, 0)),
               "assertion failed \\(a bug\\): translate_until_contact: zero direction");
}
#endif

TEST(Contact, HugeAndTinyCoordinates) {
  const ContactResult big = slide(rect(1e6, 1e6, 1e6 + 1, 1e6 + 1), {rect(1e6 + 3, 1e6, 1e6 + 4, 1e6 + 1)}, Vector(1, 0));
  ASSERT_EQ(big.status, ContactStatus::contact);
  EXPECT_EQ(big.t, 2);
  const ContactResult tiny = slide(rect(0, 0, 1e-3, 1e-3), {rect(3e-3, 0, 4e-3, 1e-3)}, Vector(1e-3, 0));
  ASSERT_EQ(tiny.status, ContactStatus::contact);
  EXPECT_EQ(tiny.t, (FT(3e-3) - FT(1e-3)) / FT(1e-3));
}

TEST(Contact, RotatedPolygonsExact) {
  for (double theta : {0.0, std::numbers::pi / 2, std::numbers::pi, 2 * std::numbers::pi, 1e-9}) {
    const Polygon m = Transform::from_pose({0, 0, theta}).apply(rect(-1, -1, 1, 1));
    const ContactResult r = slide(m, {rect(10, -20, 11, 20)}, Vector(1, 0));
    ASSERT_EQ(r.status, ContactStatus::contact) << theta;
    // After the slide the polygons touch exactly.
    EXPECT_TRUE(touches(m.translated(r.t * Vector(1, 0)), rect(10, -20, 11, 20))) << theta;
  }
}

// Thousands of seeded random cases, many degenerate: the indexed and brute
// force versions agree exactly; at t the polygons touch, and 1e-9 further on
// they overlap (checked with the independent Boolean-operation predicate).
TEST(ContactRandom, AgreesWithBruteForceAndTouchesThenOverlaps) {
  std::mt19937_64 rng(424242);
  std::uniform_int_distribution<int> nv(3, 30), coord(-3, 3);
  std::uniform_real_distribution<double> angle(-3.2, 3.2);
  int contacts = 0, frees = 0, starts = 0;
  const int n_cases = test::cases(3000);
  for (int i = 0; i < n_cases; ++i) {
    StarPolygonOptions o;
    o.radius = 10;
    o.grid = (i % 2 == 0) ? 1.0 : 0.0;
    o.smooth = (i % 4 == 0);
    const Polygon m = Polygon::from_points(random_star_polygon(rng, nv(rng), o));
    std::vector<Polygon> obstacles;
    const int k = 1 + static_cast<int>(rng() % 3);
    for (int j = 0; j < k; ++j) {
      o.center = {30.0 + 10 * coord(rng), 10.0 * coord(rng)};
      obstacles.push_back(Polygon::from_points(random_star_polygon(rng, nv(rng), o)));
    }
    Vector d;
    switch (i % 3) {
      case 0: d = Vector(1, 0); break;                         // axis-aligned: flush slides on the grid
      case 1: d = Vector(coord(rng) + 4, coord(rng)); break;   // small integer directions: vertex hits
      default: {
        const double a = angle(rng) / 4;
        d = Vector(std::cos(a), std::sin(a));
      }
    }
    const ContactResult fast = translate_until_contact(m, obstacles, d);
    const ContactResult brute = translate_until_contact_brute(m, obstacles, d);
    ASSERT_EQ(fast.status, brute.status) << "case " << i;
    if (fast.status == ContactStatus::overlap_at_start) {
      ++starts;
      continue;
    }
    if (fast.status == ContactStatus::free) {
      ++frees;
      continue;
    }
    ++contacts;
    ASSERT_EQ(fast.t, brute.t) << "case " << i;
    ASSERT_EQ(fast.obstacle, brute.obstacle) << "case " << i;
    ASSERT_GE(fast.t, 0);
    const Polygon& hit = obstacles[fast.obstacle];
    const Polygon at = m.translated(fast.t * d);
    ASSERT_FALSE(interiors_overlap_boolean(at, hit)) << "case " << i;
    for (const Polygon& ob : obstacles) ASSERT_FALSE(interiors_overlap_boolean(at, ob)) << "case " << i;
    ASSERT_EQ(boundary_squared_distance(at, hit), 0) << "case " << i;
    const FT len = CGAL::approximate_sqrt(d.squared_length());
    const Polygon beyond = m.translated((fast.t + FT(1e-9) / len) * d);
    ASSERT_TRUE(interiors_overlap_boolean(beyond, hit)) << "case " << i;
    ASSERT_FALSE(fast.features.empty()) << "case " << i;
  }
  EXPECT_GT(contacts, n_cases / 4);
  EXPECT_GT(frees, n_cases / 20);
  EXPECT_GT(starts, 0);
}

TEST(ContactRandom, LargePolygonsAgree) {
  std::mt19937_64 rng(5150);
  for (int i = 0; i < test::cases(30); ++i) {
    StarPolygonOptions o;
    o.radius = 40;
    o.smooth = (i % 2) == 0;
    const Polygon m = Polygon::from_points(random_star_polygon(rng, 100 + static_cast<int>(rng() % 400), o));
    o.center = {120, static_cast<double>(i % 20) - 10};
    const std::vector<Polygon> obstacles{Polygon::from_points(random_star_polygon(rng, 500, o))};
    const Vector d(1, static_cast<double>(i % 5) * 0.05);
    const ContactResult fast = translate_until_contact(m, obstacles, d);
    const ContactResult brute = translate_until_contact_brute(m, obstacles, d);
    ASSERT_EQ(fast.status, brute.status) << i;
    ASSERT_EQ(fast.t, brute.t) << i;
  }
}

}  // namespace
}  // namespace jig
