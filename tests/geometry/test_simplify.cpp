#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "helpers.hpp"
#include "jig/geometry/predicates.hpp"
#include "jig/corpus/random_polygon.hpp"
#include "jig/geometry/simplify.hpp"

namespace jig {
namespace {

// Largest distance from any original vertex to the simplified boundary [mm].
double max_deviation(const std::vector<Vec2d>& original, const std::vector<Vec2d>& simplified) {
  const Polygon s = Polygon::from_points(simplified);
  double worst = 0;
  for (Vec2d v : original) worst = std::max(worst, std::sqrt(CGAL::to_double(squared_distance_to_boundary(s, to_exact(v)))));
  return worst;
}

TEST(Simplify, RemovesCollinearAndNoiseVertices) {
  std::vector<Vec2d> ring;
  for (int i = 0; i <= 100; ++i) ring.push_back({static_cast<double>(i), 0.001 * ((i % 2) ? 1 : -1)});
  ring.push_back({100, 50});
  ring.push_back({0, 50});
  const auto out = simplify_polygon(ring, 0.01);
  EXPECT_LE(out.size(), 6u);
  EXPECT_LE(max_deviation(ring, out), 0.01 + 1e-9);
}

TEST(Simplify, KeepsRandomPolygonsSimpleWithinTolerance) {
  std::mt19937_64 rng(1234);
  for (int i = 0; i < test::cases(200); ++i) {
    StarPolygonOptions o;
    o.radius = 30;
    o.jitter = 0.05;
    o.smooth = (i % 2) == 0;
    const auto ring = random_star_polygon(rng, 50 + static_cast<int>(rng() % 400), o);
    const double tol = 0.05 + 0.5 * (i % 5);
    const auto out = simplify_polygon(ring, tol);  // throws if the result were not simple
    ASSERT_GE(out.size(), 3u);
    ASSERT_LE(out.size(), ring.size());
    ASSERT_LE(max_deviation(ring, out), tol * (1 + 1e-9)) << i;
  }
}

TEST(Simplify, RejectsBadInput) {
  EXPECT_EQ(test::error_of([] { simplify_polygon({{0, 0}, {2, 2}, {2, 0}, {0, 2}}, 1); }),
            "polygon to simplify: not simple: edge 0 (0, 0)-(2, 2) and edge 2 (2, 0)-(0, 2) intersect");
  EXPECT_EQ(test::error_of([] { simplify_polygon({{0, 0}, {2, 0}, {0, 2}}, -1); }),
            "simplification tolerance must be a finite number >= 0, got -1");
}

}  // namespace
}  // namespace jig
