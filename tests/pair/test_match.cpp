// The matching filter (pair/src/match.hpp) against plain references: the edge
// grid against a scan of every edge, the sample score against the same score
// with brute-force queries, the pieces of a known outline, and the ICP refine
// against a pose known by construction.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "jig/corpus/cut.hpp"
#include "jig/corpus/random_polygon.hpp"
#include "match.hpp"

namespace jig::pair::detail {
namespace {

double u01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

std::vector<Vec2d> star(std::mt19937_64& rng, double radius) {
  StarPolygonOptions o;
  o.radius = radius;
  o.jitter = 0.35;
  o.smooth = (rng() % 2) == 0;
  return random_star_polygon(rng, 6 + static_cast<int>(rng() % 40), o);
}

TEST(PairMatch, GridAnswersAsAScanOfEveryEdge) {
  std::mt19937_64 rng(11);
  int near = 0;
  for (int shape = 0; shape < 60; ++shape) {
    const Shape s = make_shape(star(rng, 20 + 30 * u01(rng)), 0.5, 0.1, 0.5);
    for (int k = 0; k < 500; ++k) {
      // Points near the boundary (a sample moved off it) and anywhere in the box.
      const Sample& smp = s.samples[rng() % s.samples.size()];
      const Vec2d x = (k % 2) ? smp.p + Vec2d{u01(rng) - 0.5, u01(rng) - 0.5} * 1.6
                              : Vec2d{(u01(rng) - 0.5) * 160, (u01(rng) - 0.5) * 160};
      if (!near_boundary_brute(s, x, 0.5)) {
        ASSERT_EQ(inside(s, x), inside_brute(s, x)) << "shape " << shape;
      }
      const auto fast = near_boundary(s, x);
      const auto brute = near_boundary_brute(s, x, 0.5);
      ASSERT_EQ(fast.has_value(), brute.has_value()) << "shape " << shape << " point " << x.x << "," << x.y;
      if (fast) {
        ++near;
        EXPECT_DOUBLE_EQ(fast->distance, brute->distance);
      }
    }
  }
  EXPECT_GT(near, 5000);  // the near case was exercised
}

TEST(PairMatch, ScoreWithTheGridEqualsTheScoreWithBruteForceQueries) {
  std::mt19937_64 rng(12);
  int touching = 0, penetrating = 0;
  for (int k = 0; k < 1500; ++k) {
    const Shape a = make_shape(star(rng, 15 + 20 * u01(rng)), 0.5, 0.1, 0.5);
    const Shape b = make_shape(star(rng, 10 + 20 * u01(rng)), 0.5, 0.1, 0.5);
    // b laid against one of a's pieces (many contacts) or anywhere near a.
    Pose2d X{(u01(rng) - 0.5) * 80, (u01(rng) - 0.5) * 80, (u01(rng) - 0.5) * 6.3};
    if (k % 2) {
      const Piece& pa = a.pieces[rng() % a.pieces.size()];
      const Piece& pb = b.pieces[rng() % b.pieces.size()];
      const double th = std::atan2((pa.p - pa.q).y, (pa.p - pa.q).x) - std::atan2((pb.q - pb.p).y, (pb.q - pb.p).x);
      const Vec2d r = Pose2d{0, 0, th}.apply((pb.p + pb.q) * 0.5), m = (pa.p + pa.q) * 0.5;
      X = {m.x - r.x, m.y - r.y, th};
    }
    ScoreParams p;
    p.details = (k % 3) == 0;
    const Score fast = score_pose(a, b, X, p), brute = score_pose_brute(a, b, X, p);
    ASSERT_NEAR(fast.contact, brute.contact, 1e-9) << "case " << k;
    ASSERT_NEAR(fast.penetration, brute.penetration, 1e-9) << "case " << k;
    touching += fast.contact > 0, penetrating += fast.penetration > 0;
  }
  EXPECT_GT(touching, 300);
  EXPECT_GT(penetrating, 300);
}

TEST(PairMatch, CollinearVerticesMergeIntoOnePiece) {
  // A 40 x 10 rectangle with extra vertices on its long sides (one 0.05 mm off the line).
  const std::vector<Vec2d> ring{{0, 0}, {10, 0}, {25, 0.05}, {40, 0}, {40, 10}, {20, 10}, {0, 10}};
  const Shape s = make_shape(ring, 0.5, 0.1, 0.5);
  ASSERT_EQ(s.pieces.size(), 4u);
  std::vector<double> lengths;
  for (const Piece& p : s.pieces) lengths.push_back(p.length);
  std::sort(lengths.begin(), lengths.end());
  EXPECT_NEAR(lengths[0], 10, 1e-12);
  EXPECT_NEAR(lengths[1], 10, 1e-12);
  EXPECT_NEAR(lengths[2], 40, 1e-12);
  EXPECT_NEAR(lengths[3], 40, 1e-12);
  double perimeter = 0;
  for (const Sample& smp : s.samples) perimeter += smp.weight;
  EXPECT_NEAR(perimeter, s.perimeter, 1e-9);
}

TEST(PairMatch, RefineReturnsAStepCutPairToItsKnownPose) {
  std::mt19937_64 rng(13);
  int done = 0;
  for (int k = 0; k < 200 && done < 60; ++k) {
    const std::vector<Vec2d> outline = star(rng, 30);
    CutOptions co;
    co.kind = CutKind::stepped;
    co.angle = u01(rng) * 3.14;
    co.step = 6;
    co.min_area_fraction = 0.2;
    const auto parts = cut_outline(outline, co);
    if (!parts) continue;
    const Shape a = make_shape(parts->first, 0.5, 0.1, 0.5), b = make_shape(parts->second, 0.5, 0.1, 0.5);
    // Both parts are in the outline's frame: the true X_ab is the identity.
    const Pose2d start{(u01(rng) - 0.5) * 0.2, (u01(rng) - 0.5) * 0.2, (u01(rng) - 0.5) * 0.006};
    const Pose2d X = refine_pose(a, b, start, ScoreParams{}, 20);
    // The largest displacement of b's vertices from the truth.
    double err = 0, err0 = 0;
    for (Vec2d v : parts->second) err = std::max(err, (X.apply(v) - v).norm()), err0 = std::max(err0, (start.apply(v) - v).norm());
    EXPECT_LT(err, std::min(0.05, err0 / 2)) << "case " << k << " start error " << err0;
    ++done;
  }
  EXPECT_EQ(done, 60);
}

}  // namespace
}  // namespace jig::pair::detail
