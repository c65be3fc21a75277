// The matching filter (pair/src/match.hpp) against plain references.
#include <gtest/gtest.h>

#include <random>

#include "jig/corpus/random_polygon.hpp"
#include "jig/geometry/scene_io.hpp"
#include "match.hpp"

namespace jig::pair::detail {
namespace {

TEST(PairMatchDebug, TruthPose) {
  const char* f = std::getenv("PAIR_DEBUG_SCENE");
  if (f == nullptr) GTEST_SKIP() << "debug only";
  const Scene s = read_scene(f);
  const Shape A = make_shape(s.find(s.goal.a)->polygon, 0.5, 0.1, 0.5);
  const Shape B = make_shape(s.find(s.goal.b)->polygon, 0.5, 0.1, 0.5);
  ScoreParams p;
  p.details = true;
  const Score sc = score_pose(A, B, *s.goal.relative, p);
  printf("contact %g pen %g weighted %g joints %g\n", sc.contact, sc.penetration, sc.weighted, sc.joints);
  for (const auto& pc : A.pieces) printf("A piece %zu..%zu len %g\n", pc.first, pc.last, pc.length);
  for (const auto& pc : B.pieces) printf("B piece %zu..%zu len %g\n", pc.first, pc.last, pc.length);
}

}  // namespace
}  // namespace jig::pair::detail
