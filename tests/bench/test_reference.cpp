// The exhaustive completeness reference (bench/runner/reference.hpp): it finds
// valid plans where they exist, proves the provably infeasible infeasible, and
// agrees with the planner on generated instances.
#include <gtest/gtest.h>

#include <set>

#include "jig/geometry/scene_io.hpp"
#include "jig/bench/reference.hpp"
#include "jig/bench/run.hpp"
#include "jig/geometry/check.hpp"
#include "jig/core/error.hpp"
#include "jig/grasp/planner.hpp"
#include "../common/test_support.hpp"
#include "helpers.hpp"

namespace jig::bench {
namespace {

namespace fs = std::filesystem;

const int kAgreement = std::max(4, jig::test::cases(24));  // 24, and 4 under the sanitizers

Scene pen_cap() { return read_scene(std::string(JIG_GEOMETRY_DATA) + "/pen_cap_scene.json"); }

TEST(Reference, FindsACheckedTwoMovePlan) {
  const Scene s = pen_cap();
  const ReferenceResult r = reference_solve(s);
  ASSERT_EQ(r.status, ReferenceStatus::solvable) << to_string(r.status);
  ASSERT_TRUE(r.plan);
  ASSERT_EQ(r.plan->moves.size(), 2u);
  EXPECT_EQ(r.plan->moves[0].role, MoveRole::support);
  EXPECT_EQ(r.plan->moves[1].role, MoveRole::insert);
  const std::set<std::string> ids{r.plan->moves[0].object, r.plan->moves[1].object};
  EXPECT_EQ(ids, (std::set<std::string>{s.goal.a, s.goal.b}));
  EXPECT_TRUE(check_plan(s, *r.plan).valid());
  EXPECT_GT(r.placements, 0);
  EXPECT_GT(r.grasps, 0);
  EXPECT_GT(r.moves_tested, 0);
}

TEST(Reference, EnclosedSupportIsUnsolvable) {
  // The post sits in a cage with 2 mm gaps: nothing can touch it.
  const ReferenceResult r = reference_solve(read_scene(std::string(JIG_PLANNER_DATA) + "/enclosed_support.json"));
  EXPECT_EQ(r.status, ReferenceStatus::unsolvable) << to_string(r.status);
  EXPECT_EQ(r.placements, 0);
  EXPECT_FALSE(r.plan);
}

TEST(Reference, FrictionlessFingersAreUnsolvable) {
  Scene s = pen_cap();
  s.gripper.friction = 0;  // no 2-finger grasp is closed
  const ReferenceResult r = reference_solve(s);
  EXPECT_EQ(r.status, ReferenceStatus::unsolvable);
  EXPECT_EQ(r.grasps, 0);
}

TEST(Reference, TooNarrowGripperIsUnsolvable) {
  Scene s = pen_cap();
  s.gripper.max_opening = 2 * s.gripper.finger_radius + 0.5;  // nothing is that thin
  EXPECT_EQ(reference_solve(s).status, ReferenceStatus::unsolvable);
}

TEST(Reference, TimeLimitGivesUnknown) {
  ReferenceOptions o;
  o.time_limit_s = 1e-9;
  const ReferenceResult r = reference_solve(pen_cap(), o);
  EXPECT_EQ(r.status, ReferenceStatus::unknown);
  EXPECT_FALSE(r.plan);
}

TEST(Reference, UnassemblableGoalIsAnInputError) {
  Scene s = pen_cap();
  s.goal.overlap = false;  // the pen's tip sits inside the cap
  const std::string msg = test::error_of<InputError>([&] { (void)reference_solve(s); });
  EXPECT_NE(msg.find("overlap once assembled but goal.overlap is false"), std::string::npos) << msg;
}

// Without distractors a plan of jig is of the reference's form (support, then
// insert): whatever jig solves, the reference must find solvable too. The other
// way round is what `jig bench --reference` measures.
TEST(Reference, SolvableWheneverThePlannerSolves) {
  GenerateOptions g;
  g.count = kAgreement;
  g.seed = 11;
  g.max_distractors = 0;
  const Dataset d = fixtures::generated_set(fs::path(JIG_TEST_TMP) / "reference_set", g);
  ReferenceRunOptions ro;
  ro.jobs = 2;
  const auto refs = run_reference({d}, ro);
  ASSERT_EQ(refs.size(), d.scenes.size());
  int jig_solved = 0, agreed = 0;
  for (std::size_t i = 0; i < refs.size(); ++i) {
    const Scene s = read_scene(d.scenes[i]);
    const Plan p = grasp::plan_assembly(s);
    EXPECT_TRUE(refs[i].error.empty()) << refs[i].file << ": " << refs[i].error;
    EXPECT_NE(refs[i].result.status, ReferenceStatus::unknown) << refs[i].file;
    if (!p.solved) continue;
    ++jig_solved;
    agreed += refs[i].result.status == ReferenceStatus::solvable;
    EXPECT_EQ(refs[i].result.status, ReferenceStatus::solvable) << refs[i].file;
  }
  EXPECT_GT(jig_solved, kAgreement / 2);
  EXPECT_EQ(agreed, jig_solved);
}

}  // namespace
}  // namespace jig::bench
