// Cutting outlines into two mating parts (jig/corpus/cut.hpp), checked against
// a point-sampling reference: every sampled point of the outline lies in exactly
// one part, and no point outside the outline lies in a part.
#include <gtest/gtest.h>

#include <random>

#include "jig/corpus/cut.hpp"
#include "jig/core/error.hpp"
#include "jig/geometry/polygon.hpp"
#include "jig/geometry/predicates.hpp"
#include "jig/corpus/random_polygon.hpp"
#include "../common/test_support.hpp"

namespace jig {
namespace {

const int kRandomCuts = test::cases(1500);

// Plain even-odd crossing test on doubles (reference, independent of CGAL).
bool inside(const std::vector<Vec2d>& ring, Vec2d p) {
  bool in = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Vec2d a = ring[i], b = ring[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
  }
  return in;
}

// Checks the cut parts against the outline; returns the number of sample points checked.
int check_parts(const std::vector<Vec2d>& outline, const CutParts& parts, std::mt19937_64& rng) {
  // Both simple and CCW.
  EXPECT_NO_THROW(Polygon::from_points(parts.first, "first"));
  EXPECT_NO_THROW(Polygon::from_points(parts.second, "second"));
  EXPECT_GT(signed_area(parts.first), 0);
  EXPECT_GT(signed_area(parts.second), 0);
  const double a = std::abs(signed_area(outline));
  EXPECT_NEAR(signed_area(parts.first) + signed_area(parts.second), a, 1e-9 * a);
  // Interiors disjoint (exact, up to the rounding of the new cut vertices).
  const Polygon f = Polygon::from_points(parts.first), s = Polygon::from_points(parts.second);
  EXPECT_LT(CGAL::to_double(intersection_area(f, s)), 1e-9 * a);
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (Vec2d p : outline)
    xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x), ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
  std::uniform_real_distribution<double> ux(xmin - 1, xmax + 1), uy(ymin - 1, ymax + 1);
  int n = 0;
  for (int k = 0; k < 200; ++k) {
    const Vec2d p{ux(rng), uy(rng)};
    const int count = inside(parts.first, p) + inside(parts.second, p);
    EXPECT_EQ(count, inside(outline, p) ? 1 : 0) << "at " << p.x << ", " << p.y;
    ++n;
  }
  return n;
}

TEST(Cut, SquareStraightStepAndPegExactParts) {
  const std::vector<Vec2d> sq{{-20, -20}, {20, -20}, {20, 20}, {-20, 20}};
  std::mt19937_64 rng(1);
  CutOptions o;  // along +x through the centre: first (left of +x) is the upper half
  auto p = cut_outline(sq, o);
  ASSERT_TRUE(p);
  EXPECT_NEAR(signed_area(p->first), 800, 1e-9);
  for (Vec2d v : p->first) EXPECT_GE(v.y, 0);
  for (Vec2d v : p->second) EXPECT_LE(v.y, 0);
  check_parts(sq, *p, rng);
  o.kind = CutKind::stepped;
  o.step = 6;
  p = cut_outline(sq, o);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->first.size(), 6u);  // Z-shaped cut: two more vertices on each part
  EXPECT_EQ(p->second.size(), 6u);
  EXPECT_NEAR(signed_area(p->first), 800, 1e-9);  // symmetric step: areas unchanged
  check_parts(sq, *p, rng);
  o.kind = CutKind::peg;
  o.peg_width = 6, o.peg_length = 8;
  p = cut_outline(sq, o);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->first.size(), 8u);  // half square + peg
  EXPECT_EQ(p->second.size(), 8u);  // half square with the hole's notch
  EXPECT_NEAR(signed_area(p->first), 800 + 48, 1e-9);
  EXPECT_NEAR(signed_area(p->second), 800 - 48, 1e-9);
  check_parts(sq, *p, rng);
}

TEST(Cut, RejectsWhatCannotGiveTwoSimpleParts) {
  // A U: a horizontal line through both arms gives three pieces.
  const std::vector<Vec2d> u{{0, 0}, {30, 0}, {30, 30}, {20, 30}, {20, 10}, {10, 10}, {10, 30}, {0, 30}};
  CutOptions o;
  o.point = {15, 20};
  EXPECT_FALSE(cut_outline(u, o));
  o.point = {15, 5};  // below the notch: two parts
  EXPECT_TRUE(cut_outline(u, o));
  // A peg longer than the outline leaves the outline.
  const std::vector<Vec2d> sq{{-20, -20}, {20, -20}, {20, 20}, {-20, 20}};
  o = {};
  o.kind = CutKind::peg;
  o.peg_length = 25;
  EXPECT_FALSE(cut_outline(sq, o));
  // A line missing the outline: a part would be empty.
  o = {};
  o.point = {0, 30};
  EXPECT_FALSE(cut_outline(sq, o));
  // Not simple: thrown, naming the crossing.
  const std::vector<Vec2d> bow{{0, 0}, {10, 10}, {10, 0}, {0, 10}};
  try {
    cut_outline(bow, {});
    ADD_FAILURE() << "no throw";
  } catch (const InvalidPolygon& e) {
    EXPECT_NE(std::string(e.what()).find("outline"), std::string::npos) << e.what();
  }
}

TEST(Cut, ParseKind) {
  EXPECT_EQ(parse_cut_kind("peg"), CutKind::peg);
  EXPECT_EQ(parse_cut_kind("stepped"), CutKind::stepped);
  EXPECT_FALSE(parse_cut_kind("wedge"));
  EXPECT_STREQ(to_string(CutKind::straight), "straight");
}

// Random star polygons: a straight line through the star's centre always gives
// two parts; stepped and peg cuts may be refused, but what comes back is right.
TEST(Cut, RandomStarPolygonsAgainstSamplingReference) {
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> u(0, 1);
  int straight_ok = 0, others_ok = 0, others = 0;
  for (int i = 0; i < kRandomCuts; ++i) {
    StarPolygonOptions so;
    so.radius = 20;
    so.jitter = 0.3;
    so.smooth = (i % 2) == 0;
    const auto ring = random_star_polygon(rng, 5 + static_cast<int>(u(rng) * 40), so);
    CutOptions o;
    o.kind = static_cast<CutKind>(i % 3);
    o.point = {0, 0};
    o.angle = u(rng) * 3.14159;
    o.step = 2 + 4 * u(rng);
    o.peg_width = 2 + 3 * u(rng);
    o.peg_length = 2 + 4 * u(rng);
    o.min_area_fraction = 0.01;
    const auto parts = cut_outline(ring, o);
    if (o.kind == CutKind::straight) {
      ASSERT_TRUE(parts) << "star " << i;
      ++straight_ok;
    } else {
      ++others;
      others_ok += parts.has_value();
    }
    if (parts) check_parts(ring, *parts, rng);
  }
  EXPECT_EQ(straight_ok, (kRandomCuts + 2) / 3);
  // Stepped and peg cuts near the centre of a 14..26 mm star mostly fit.
  EXPECT_GT(others_ok, others / 2) << others_ok << " of " << others;
  RecordProperty("stepped_or_peg_ok", others_ok);
}

}  // namespace
}  // namespace jig
