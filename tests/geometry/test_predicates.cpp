#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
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

// All three overlap implementations must agree; returns their common answer.
bool overlap_all(const Polygon& p, const Polygon& q) {
  const bool fast = interiors_overlap(p, q);
  EXPECT_EQ(fast, interiors_overlap_brute(p, q));
  EXPECT_EQ(fast, interiors_overlap_boolean(p, q));
  EXPECT_EQ(fast, interiors_overlap(q, p));
  return fast;
}

TEST(Overlap, DisjointSquares) { EXPECT_FALSE(overlap_all(rect(0, 0, 1, 1), rect(2, 0, 3, 1))); }
TEST(Overlap, CrossingSquares) { EXPECT_TRUE(overlap_all(rect(0, 0, 2, 2), rect(1, 1, 3, 3))); }

TEST(Overlap, FlushEdgeToEdgeTouches) {
  EXPECT_FALSE(overlap_all(rect(0, 0, 1, 1), rect(1, 0, 2, 1)));
  EXPECT_TRUE(touches(rect(0, 0, 1, 1), rect(1, 0, 2, 1)));
}

TEST(Overlap, PartlyFlushEdgesTouch) {
  EXPECT_FALSE(overlap_all(rect(0, 0, 1, 1), rect(1, 0.5, 2, 3)));
  EXPECT_TRUE(touches(rect(0, 0, 1, 1), rect(1, 0.5, 2, 3)));
}

TEST(Overlap, VertexOnVertexTouches) {
  EXPECT_FALSE(overlap_all(rect(0, 0, 1, 1), rect(1, 1, 2, 2)));
  EXPECT_TRUE(touches(rect(0, 0, 1, 1), rect(1, 1, 2, 2)));
}

TEST(Overlap, VertexOnEdgeTouches) {
  const Polygon tri = poly({{0, 1}, {1, 3}, {-1, 3}});  // tip at (0, 1)
  EXPECT_FALSE(overlap_all(rect(-2, 0, 2, 1), tri));
  EXPECT_TRUE(touches(rect(-2, 0, 2, 1), tri));
}

TEST(Overlap, CollinearEdgesWithExtraVertices) {
  const Polygon a = poly({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {1, 1}, {0, 1}});
  EXPECT_FALSE(overlap_all(a, rect(2, 0, 3, 1)));
  EXPECT_TRUE(overlap_all(a, rect(1.5, 0, 3, 1)));
}

TEST(Overlap, IdenticalPolygonsOverlap) {
  EXPECT_TRUE(overlap_all(rect(0, 0, 1, 1), rect(0, 0, 1, 1)));
  EXPECT_FALSE(touches(rect(0, 0, 1, 1), rect(0, 0, 1, 1)));
}

TEST(Overlap, NestedPolygonsOverlap) {
  EXPECT_TRUE(overlap_all(rect(0, 0, 10, 10), rect(2, 2, 3, 3)));
  EXPECT_TRUE(overlap_all(rect(0, 0, 10, 10), rect(0, 2, 3, 3)));  // nested, sharing part of an edge
}

TEST(Overlap, SameLineSameSideOverlaps) {
  // Two squares on the same side of the x axis sharing a piece of their bottom edges.
  EXPECT_TRUE(overlap_all(rect(0, 0, 2, 1), rect(1, 0, 3, 1)));
}

TEST(Overlap, SliverTriangle) {
  const Polygon sliver = poly({{0, 0}, {10, 0}, {5, 1e-9}});
  EXPECT_TRUE(overlap_all(sliver, rect(4, -1, 6, 1e-10)));
  EXPECT_FALSE(overlap_all(sliver, rect(4, -1, 6, 0)));
  EXPECT_TRUE(touches(sliver, rect(4, -1, 6, 0)));
}

TEST(Overlap, HugeAndTinyCoordinates) {
  EXPECT_FALSE(overlap_all(rect(1e6, 1e6, 1e6 + 1, 1e6 + 1), rect(1e6 + 1, 1e6, 1e6 + 2, 1e6 + 1)));
  EXPECT_TRUE(overlap_all(rect(1e6, 1e6, 1e6 + 1, 1e6 + 1), rect(1e6 + 0.999, 1e6, 1e6 + 2, 1e6 + 1)));
  EXPECT_FALSE(overlap_all(rect(0, 0, 1e-3, 1e-3), rect(1e-3, 0, 2e-3, 1e-3)));
  EXPECT_TRUE(overlap_all(rect(0, 0, 1e-3, 1e-3), rect(0.5e-3, 0.5e-3, 2e-3, 1e-3)));
}

TEST(Overlap, InterlockedCombs) {
  // Two combs whose teeth interleave and touch flush: no overlap.
  const Polygon a = poly({{0, 0}, {5, 0}, {5, 1}, {4, 1}, {4, 3}, {3, 3}, {3, 1}, {2, 1}, {2, 3}, {1, 3}, {1, 1}, {0, 1}});
  const Polygon b = poly({{2, 1}, {3, 1}, {3, 3}, {4, 3}, {4, 4}, {1, 4}, {1, 3}, {2, 3}});
  EXPECT_FALSE(overlap_all(a, b));
  EXPECT_TRUE(touches(a, b));
}

TEST(Distance, BoundaryDistanceIsExact) {
  EXPECT_EQ(boundary_squared_distance(rect(0, 0, 1, 1), rect(4, 5, 6, 6)), 3 * 3 + 4 * 4);
  EXPECT_EQ(boundary_squared_distance(rect(0, 0, 1, 1), rect(0.5, 0.5, 2, 2)), 0);
  EXPECT_EQ(boundary_squared_distance(rect(0, 0, 10, 10), rect(2, 3, 4, 4)), 4);  // nested: to the boundary
}

TEST(Locate, PointsInsideOnAndOutside) {
  const Polygon sq = rect(0, 0, 2, 2);
  EXPECT_EQ(locate(sq, Point(1, 1)), Side::inside);
  EXPECT_EQ(locate(sq, Point(2, 1)), Side::on_boundary);
  EXPECT_EQ(locate(sq, Point(2, 2)), Side::on_boundary);
  EXPECT_EQ(locate(sq, Point(3, 1)), Side::outside);
  EXPECT_TRUE(on_boundary(sq, Point(0, 0.25)));
  EXPECT_EQ(squared_distance_to_boundary(sq, Point(5, 6)), 9 + 16);
}

TEST(Normals, EdgeAndVertexRule) {
  const Polygon sq = rect(0, 0, 2, 2);
  const Vec2d n_edge = outward_normal(sq, {1, 0});
  EXPECT_DOUBLE_EQ(n_edge.x, 0);
  EXPECT_DOUBLE_EQ(n_edge.y, -1);
  const Vec2d n_vertex = outward_normal(sq, {2, 2 - 0.5e-6});  // within 1e-6 of the vertex
  EXPECT_NEAR(n_vertex.x, std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(n_vertex.y, std::sqrt(0.5), 1e-15);
  const Vec2d n_near = outward_normal(sq, {2, 2 - 2e-6});  // beyond: the edge's normal
  EXPECT_DOUBLE_EQ(n_near.x, 1);
  EXPECT_DOUBLE_EQ(n_near.y, 0);
  EXPECT_EQ(edge_outward_normal(sq, 0), Vector(0, -2));
}

TEST(Disk, OverlapAndTouch) {
  const Polygon sq = rect(0, 0, 2, 2);
  EXPECT_FALSE(disk_overlaps(sq, Point(3, 1), 1));  // touching at (2, 1)
  EXPECT_TRUE(disk_overlaps(sq, Point(2.5, 1), 1));
  EXPECT_TRUE(disk_overlaps(sq, Point(1, 1), FT(0.01)));  // centre inside
  EXPECT_FALSE(swept_disk_overlaps(sq, Point(3, -5), Point(3, 5), 1));  // grazes x = 2
  EXPECT_TRUE(swept_disk_overlaps(sq, Point(3, -5), Point(2.9, 5), 1));
  EXPECT_TRUE(swept_disk_overlaps(sq, Point(-5, 1), Point(5, 1), FT(0.1)));  // passes through
}

// The interval-filtered disk test and the grid index (two cell sizes)
// against the exact distance to every edge,
// on seeded random outlines (some snapped to a grid, so that distances tie)
// with radii at, just below and just above the exact distance.
TEST(Disk, FilteredMatchesBruteOnRandomCases) {
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> u(-1, 1);
  int decided_by_exact = 0, overlaps = 0, cases = 0;
  for (int poly_i = 0; poly_i < 60; ++poly_i) {
    StarPolygonOptions o;
    o.radius = 20;
    o.grid = poly_i % 2 == 0 ? 1.0 : 0.0;
    o.smooth = poly_i % 3 == 0;
    const Polygon p = Polygon::from_points(random_star_polygon(rng, 5 + static_cast<int>(rng() % 60), o));
    DiskIndex index(p, 0.5 + 4 * (u(rng) + 1)), coarse(p, 100);
    for (int k = 0; k < 50; ++k) {
      Point c;
      FT r;
      switch (k % 5) {
        case 0:  // anywhere near the outline, any radius
          c = Point(30 * u(rng), 30 * u(rng));
          r = FT(10 * (u(rng) + 1));
          break;
        case 1: {  // off a vertex by a 3-4-5 offset: r is the exact distance to it
          const Point& v = p.vertex(rng() % p.size());
          const double s = 0.5 + (u(rng) + 1);
          c = v + Vector(3 * s, 4 * s);
          r = FT(5 * s);
          break;
        }
        default: {  // r = the exact distance, or a hair either side of it
          c = Point(std::round(30 * u(rng)), std::round(30 * u(rng)));
          const double d = std::sqrt(CGAL::to_double(squared_distance_to_boundary(p, c)));
          const FT hair = FT(k % 5 == 2 ? 0.0 : (k % 5 == 3 ? 1e-13 : -1e-13));
          r = FT(d) + hair;
          break;
        }
      }
      const bool fast = disk_overlaps(p, c, r), brute = disk_overlaps_brute(p, c, r);
      ASSERT_EQ(index.overlaps(c, r), brute) << "DiskIndex, polygon " << poly_i << " case " << k;
      ASSERT_EQ(coarse.overlaps(c, r), brute) << "DiskIndex (coarse), polygon " << poly_i << " case " << k;
      ASSERT_EQ(fast, brute) << "polygon " << poly_i << " case " << k << " centre (" << CGAL::to_double(c.x()) << ", "
                             << CGAL::to_double(c.y()) << ") r " << CGAL::to_double(r);
      ++cases;
      overlaps += fast;
      const FT d2 = squared_distance_to_boundary(p, c);
      decided_by_exact += locate(p, c) != Side::inside && (d2 == r * r);
    }
  }
  EXPECT_EQ(cases, 3000);
  // Both outcomes and the tie (distance exactly r: touching, no overlap) occur.
  EXPECT_GT(overlaps, 300);
  EXPECT_LT(overlaps, 2700);
  EXPECT_GT(decided_by_exact, 30);
}

TEST(Swept, PolygonSweep) {
  const Polygon sq = rect(0, 0, 1, 1);
  EXPECT_FALSE(swept_polygon_overlaps(sq, Vector(2, 0), rect(3, 0, 4, 1)));  // stops touching
  EXPECT_TRUE(swept_polygon_overlaps(sq, Vector(2.5, 0), rect(3, 0, 4, 1)));
  EXPECT_TRUE(swept_polygon_overlaps(sq, Vector(10, 0), rect(3, 0.2, 4, 0.3)));  // passes over it
  EXPECT_FALSE(swept_polygon_overlaps(sq, Vector(10, 0), rect(3, 1, 4, 2)));     // slides flush past it
}

// Random pairs, many degenerate (integer grid, shared edges, same lines):
// indexed, brute-force and Boolean-operation answers agree.
TEST(OverlapRandom, IndexedAgreesWithBruteForceAndBooleanOps) {
  std::mt19937_64 rng(20261212);
  std::uniform_int_distribution<int> nv(3, 40), off(-25, 25);
  int overlaps = 0, touch_count = 0;
  const int n_cases = test::cases(3000);
  for (int i = 0; i < n_cases; ++i) {
    StarPolygonOptions o;
    o.radius = 10;
    o.grid = (i % 2 == 0) ? 1.0 : 0.0;
    o.smooth = (i % 3 == 0);
    const Polygon p = Polygon::from_points(random_star_polygon(rng, nv(rng), o));
    Polygon q;
    if (i % 4 == 0) {
      // A translated copy on the grid: many flush edges and shared vertices.
      q = p.translated(Vector(off(rng), off(rng)));
    } else {
      o.center = {static_cast<double>(off(rng)), static_cast<double>(off(rng))};
      q = Polygon::from_points(random_star_polygon(rng, nv(rng), o));
      if (i % 4 >= 2) {
        // Start far away and slide into contact: exactly touching, or a hair
        // beyond it (overlap), or a hair short of it (disjoint).
        const Vector away(60 + off(rng), off(rng));
        q = q.translated(away);
        const std::vector<Polygon> obstacle{p};
        const ContactResult r = translate_until_contact(q, obstacle, -away);
        if (r.status == ContactStatus::contact) {
          const FT extra = (i % 8 == 3) ? FT(1e-9) : (i % 8 == 7 ? FT(-1e-9) : FT(0));
          q = q.translated((r.t + extra) * -away);
        }
      }
    }
    const bool fast = interiors_overlap(p, q);
    ASSERT_EQ(fast, interiors_overlap_brute(p, q)) << "case " << i;
    ASSERT_EQ(fast, interiors_overlap_boolean(p, q)) << "case " << i;
    ASSERT_EQ(fast, intersection_area(p, q) > 0) << "case " << i;
    overlaps += fast;
    touch_count += touches(p, q);
  }
  // The generator must exercise both outcomes and real touching.
  EXPECT_GT(overlaps, n_cases / 10);
  EXPECT_LT(overlaps, n_cases * 9 / 10);
  EXPECT_GT(touch_count, n_cases / 100);
}

TEST(OverlapRandom, LargePolygons) {
  std::mt19937_64 rng(99);
  for (int i = 0; i < test::cases(40); ++i) {
    StarPolygonOptions o;
    o.radius = 50;
    const Polygon p = Polygon::from_points(random_star_polygon(rng, 500, o));
    o.center = {60 + static_cast<double>(i % 7) * 5, static_cast<double>(i % 3)};
    const Polygon q = Polygon::from_points(random_star_polygon(rng, 500, o));
    ASSERT_EQ(interiors_overlap(p, q), interiors_overlap_brute(p, q)) << i;
    ASSERT_EQ(interiors_overlap(p, q), interiors_overlap_boolean(p, q)) << i;
  }
}

}  // namespace
}  // namespace jig

namespace jig {
namespace {
// The fast swept-polygon test (through translate_until_contact) agrees with the
// Boolean-operation area of the swept region on random cases.
TEST(SweptRandom, FastAgreesWithBooleanSweptArea) {
  std::mt19937_64 rng(8080);
  std::uniform_int_distribution<int> nv(3, 20), off(-30, 30);
  int hits = 0;
  const int n_cases = test::cases(600);
  for (int i = 0; i < n_cases; ++i) {
    StarPolygonOptions o;
    o.radius = 8;
    o.grid = (i % 2 == 0) ? 1.0 : 0.0;
    const Polygon p = Polygon::from_points(random_star_polygon(rng, nv(rng), o));
    o.center = {static_cast<double>(off(rng)), static_cast<double>(off(rng))};
    const Polygon q = Polygon::from_points(random_star_polygon(rng, nv(rng), o));
    const Vector v(off(rng), off(rng) / 3);
    const bool fast = swept_polygon_overlaps(p, v, q);
    ASSERT_EQ(fast, swept_intersection_area(p, v, q) > 0) << "case " << i;
    hits += fast;
  }
  EXPECT_GT(hits, n_cases / 10);
  EXPECT_LT(hits, n_cases * 9 / 10);
}
// --- squared_distance_to_boundary against the exact minimum over all edges ---

// The reference: every edge, exact kernel, no filter.
FT distance_brute(const Polygon& p, const Point& x) {
  FT best = CGAL::squared_distance(x, p.edge(0));
  for (std::size_t i = 1; i < p.size(); ++i) best = CGAL::min(best, CGAL::squared_distance(x, p.edge(i)));
  return best;
}

// A thin, nearly degenerate polygon: a bottom chain of `n` vertices from -L to L
// along a line through (or near) the origin, each off the line by at most
// `wiggle` (nearly collinear consecutive edges), and a top chain `thick` above,
// in the frame turned by `phi` (doubles). Coordinates up to about L.
std::vector<Vec2d> thin_polygon(std::mt19937_64& rng, int n, double L, double wiggle, double thick, double phi, Vec2d off) {
  std::uniform_real_distribution<double> w(-wiggle, wiggle);
  std::vector<Vec2d> local;
  for (int i = 0; i < n; ++i) local.push_back({-L + 2 * L * i / (n - 1), w(rng)});
  for (int i = n - 1; i >= 0; --i) local.push_back({-L + 2 * L * i / (n - 1) + (i % 2 ? L / (4.0 * n) : 0), thick + w(rng)});
  std::vector<Vec2d> out;
  const double c = std::cos(phi), s = std::sin(phi);
  for (const Vec2d& q : local) out.push_back({off.x + c * q.x - s * q.y, off.y + s * q.x + c * q.y});
  return out;
}

// Query points within 1e-9 mm of an edge: on random edges at random places,
// at the point of an edge nearest the origin (where the edge's coordinates are
// large and the point's are small), and near vertices (nearly equal distance
// to two edges); then offset by up to 1e-9 mm across the edge.
int check_near_points(std::mt19937_64& rng, const Polygon& p, int per_polygon) {
  std::uniform_int_distribution<std::size_t> edge(0, p.size() - 1);
  std::uniform_real_distribution<double> u01(0, 1), off(-1e-9, 1e-9);
  int checked = 0;
  for (int k = 0; k < per_polygon; ++k) {
    const std::size_t e = edge(rng);
    const Vec2d a = to_double(p.vertex(e)), b = to_double(p.vertex(e + 1)), ab = b - a;
    double u = u01(rng);
    const int kind = k % 3;
    if (kind == 1) u = std::clamp(-(a.dot(ab)) / ab.dot(ab), 0.0, 1.0);   // nearest the origin
    if (kind == 2) u = u01(rng) < 0.5 ? 1e-12 * u01(rng) : 1 - 1e-12 * u01(rng);  // next to a vertex
    const Vec2d n = unit(Vec2d{-ab.y, ab.x});
    const Vec2d q = a + ab * u + n * off(rng);
    const Point x = to_exact(q);
    const FT fast = squared_distance_to_boundary(p, x), brute = distance_brute(p, x);
    EXPECT_EQ(fast, brute) << "edge " << e << " u " << u << " point (" << q.x << ", " << q.y << "): filtered "
                           << CGAL::to_double(fast) << " mm^2, exact minimum " << CGAL::to_double(brute) << " mm^2";
    if (fast != brute) return -1;
    ++checked;
  }
  return checked;
}

TEST(DistanceRandom, NearDegenerateLongEdgesAgreeWithExactBruteForce) {
  std::mt19937_64 rng(20261216);
  std::uniform_real_distribution<double> u01(0, 1);
  int cases = 0;
  for (int t = 0; t < 120; ++t) {
    const int n = 2 + static_cast<int>(u01(rng) * 6);          // 2..7 long edges per chain
    const double L = std::pow(10.0, 3 + 3 * u01(rng));        // 1e3 .. 1e6 mm
    const double wiggle = std::pow(10.0, -12 + 5 * u01(rng));  // 1e-12 .. 1e-7 mm off the line
    const double thick = std::pow(10.0, -2 + 3 * u01(rng));    // 0.01 .. 10 mm
    const double phi = 2 * std::numbers::pi * u01(rng);
    const Vec2d off{(u01(rng) - 0.5) * 1e-3, (u01(rng) - 0.5) * 1e-3};
    Polygon p = Polygon::from_points(thin_polygon(rng, n, L, wiggle, thick, phi, off));
    // Half of them turned by an exact rational rotation: vertices that are not doubles.
    if (t % 2) p = Transform::from_pose({0, 0, 2 * std::numbers::pi * u01(rng)}).apply(p);
    const int c = check_near_points(rng, p, 30);
    ASSERT_GE(c, 0) << "polygon " << t << ": L " << L << " mm, wiggle " << wiggle << " mm, thick " << thick << " mm";
    cases += c;
  }
  EXPECT_EQ(cases, 3600);
}

// The same at larger coordinates (1e6 .. 1e9 mm): the filter's bound grows with
// the coordinates (interval arithmetic); a fixed double margin does not.
TEST(DistanceRandom, FilterHoldsAtAnyMagnitude) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u01(0, 1);
  int cases = 0;
  for (int t = 0; t < 60; ++t) {
    const int n = 2 + static_cast<int>(u01(rng) * 4);
    const double L = std::pow(10.0, 6 + 3 * u01(rng));
    const double thick = std::pow(10.0, -1 + 2 * u01(rng)) * L * 1e-6;
    Polygon p = Polygon::from_points(thin_polygon(rng, n, L, 1e-9 * L * 1e-6, thick, 2 * std::numbers::pi * u01(rng), {0, 0}));
    const int c = check_near_points(rng, p, 30);
    ASSERT_GE(c, 0) << "polygon " << t << ": L " << L << " mm";
    cases += c;
  }
  EXPECT_EQ(cases, 1800);
}

}  // namespace
}  // namespace jig
