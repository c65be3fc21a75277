// The planner's arm rule against the arm module's own trajectory check:
// every plan made for an arm must be executable by it (yaw within tolerance
// along every slide, every waypoint within reach, joint and gripper limits),
// also after the plan file's round trip through doubles; moves the arm's check
// refuses never appear; an infeasible plan says which move and why.
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "jig/arm/kinematics.hpp"

#include "jig/arm/config.hpp"
#include "jig/arm/trajectory.hpp"
#include "jig/geometry/check.hpp"
#include "jig/core/scene.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/grasp/planner.hpp"
#include "../common/test_support.hpp"
#include "../../app/arm_rule.hpp"

namespace jig::grasp {
namespace {

const int kScenes = std::max(3, test::cases(16));  // 16, and 3 under the sanitizers

Body moved(const Body& b, Vec2d by, double turn) {
  Vec2d c{0, 0};
  for (const Vec2d& v : b.polygon) c = c + v;
  c = c * (1.0 / static_cast<double>(b.polygon.size()));
  Body out = b;
  for (Vec2d& v : out.polygon) {
    const Vec2d d = v - c;
    v = c + by + Vec2d{std::cos(turn) * d.x - std::sin(turn) * d.y, std::sin(turn) * d.x + std::cos(turn) * d.y};
  }
  return out;
}

// The rule as `jig plan --arm` builds it.
ArmReach rule(const arm::ArmConfig& arm) { return app::arm_rule(arm); }

TEST(PlannerArm, EveryArmPlanIsExecutable) {
  const Scene base = read_scene(std::string(JIG_DATASETS) + "/demo/scene.json");
  const arm::ArmConfig arm = arm::read_arm_config(arm::default_arm_config_path());
  PlannerOptions po;
  po.arm = rule(arm);
  std::mt19937_64 rng(20261212);
  std::uniform_real_distribution<double> shift(-15, 15), turn(-0.3, 0.3);
  int solved = 0;
  for (int i = 0; i < kScenes; ++i) {
    Scene s = base;
    if (i > 0)  // scene 0 is the demo as shipped; the others move the two objects a little
      for (Body& b : s.objects) b = moved(b, {shift(rng), shift(rng)}, turn(rng));
    const Plan p = plan_assembly(s, po);
    if (!p.solved) continue;
    ++solved;
    EXPECT_TRUE(check_plan(s, p).valid()) << "scene " << i;
    const arm::TrajectoryResult t = arm::plan_trajectory(p, arm);
    EXPECT_TRUE(t.trajectory.has_value()) << "scene " << i << ": " << t.error;
    // As `jig exec` sees it: the plan file's doubles.
    const Plan back = parse_plan(plan_to_json(p), "plan");
    const arm::TrajectoryResult tb = arm::plan_trajectory(back, arm);
    EXPECT_TRUE(tb.trajectory.has_value()) << "scene " << i << " (as written): " << tb.error;
  }
  EXPECT_GE(solved, kScenes / 2) << "too few arm plans to say anything";
}

// A made-up arm check (refusing every move whose `to` lies left of a line)
// as the oracle: no solved plan contains a move it refuses, and the planner
// counted its refusals.
TEST(PlannerArm, MovesTheArmCheckRefusesNeverAppear) {
  const Scene base = read_scene(std::string(JIG_DATASETS) + "/demo/scene.json");
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> line(60, 160);
  int solved = 0, refusing = 0;
  for (int i = 0; i < kScenes; ++i) {
    const double x_min = line(rng);
    PlannerOptions po;
    po.arm = ArmReach{{0, 0}, std::numbers::pi / 2, 0, 1e9, {}};  // yaw and ring that admit everything
    auto refuses = [x_min](const Move& m) { return m.to.tx < x_min; };
    po.arm->check_move = [refuses](const Move& m) {
      return refuses(m) ? std::string("open: to left of the line") : std::string();
    };
    const Plan p = plan_assembly(base, po);
    if (p.stats.arm_rejections > 0) ++refusing;
    if (!p.solved) {
      EXPECT_EQ(p.reason, "unreachable") << "scene " << i;
      continue;
    }
    ++solved;
    for (const Move& m : p.moves) EXPECT_FALSE(refuses(m)) << "scene " << i << ": " << m.object << " to x " << m.to.tx;
  }
  EXPECT_GT(solved, 0);
  EXPECT_GT(refusing, 0) << "the line never refused anything: the test says nothing";
}

// The arm's double filters (PlannerOptions::arm_filters) against the exact
// tests alone as the reference: on seeded scenes and arm placements, the same
// outcome, the same moves (to 1e-9 mm), the same grasps tried; the filters only
// skip work (backtracks may count fewer, never more).
TEST(PlannerArm, ArmFiltersChangeNoMove) {
  const Scene base = read_scene(std::string(JIG_DATASETS) + "/demo/scene.json");
  const arm::ArmConfig arm0 = arm::read_arm_config(arm::default_arm_config_path());
  std::mt19937_64 rng(20261223);
  std::uniform_real_distribution<double> shift(-15, 15), turn(-0.3, 0.3), base_shift(-60, 60), yaw(0.03, 0.2);
  int solved = 0, skipped_work = 0;
  for (int i = 0; i < kScenes; ++i) {
    Scene s = base;
    if (i > 0)
      for (Body& b : s.objects) b = moved(b, {shift(rng), shift(rng)}, turn(rng));
    arm::ArmConfig arm = arm0;
    if (i > 0) arm.X_WB = Pose2d{arm0.X_WB.tx + base_shift(rng), arm0.X_WB.ty + base_shift(rng), arm0.X_WB.theta};
    PlannerOptions fast;
    fast.arm = rule(arm);
    if (i % 2 == 1) fast.arm->yaw_tolerance = yaw(rng);  // tighter or looser than the arm's own
    fast.max_grasps_per_role = 150;  // infeasible cases run the whole search: keep it short
    PlannerOptions ref = fast;
    ref.arm_filters = false;
    const Plan a = plan_assembly(s, fast), b = plan_assembly(s, ref);
    ASSERT_EQ(a.solved, b.solved) << "scene " << i;
    EXPECT_EQ(a.stats.checker_rejections, 0) << "scene " << i;  // the filters let nothing through the checker refuses
    EXPECT_EQ(a.reason, b.reason) << "scene " << i;
    EXPECT_EQ(a.stats.tried, b.stats.tried) << "scene " << i;
    EXPECT_LE(a.stats.backtracks, b.stats.backtracks) << "scene " << i;
    if (a.stats.backtracks < b.stats.backtracks) ++skipped_work;
    ASSERT_EQ(a.moves.size(), b.moves.size()) << "scene " << i;
    // The same grasps and placements; doubles equal up to the last bits the
    // lazy kernel's rounding may change (kSame), far below the spec's 1e-6 mm.
    constexpr double kSame = 1e-9;
    const auto near = [&](Vec2d x, Vec2d y) { return (x - y).norm() <= kSame; };
    const auto near_pose = [&](Pose2d x, Pose2d y) {
      return std::abs(x.tx - y.tx) <= kSame && std::abs(x.ty - y.ty) <= kSame && std::abs(x.theta - y.theta) <= kSame;
    };
    for (std::size_t k = 0; k < a.moves.size(); ++k) {
      const Move &x = a.moves[k], &y = b.moves[k];
      EXPECT_EQ(x.object, y.object) << "scene " << i << " move " << k;
      EXPECT_EQ(x.role, y.role) << "scene " << i << " move " << k;
      EXPECT_TRUE(near(x.fingers[0], y.fingers[0]) && near(x.fingers[1], y.fingers[1])) << "scene " << i << " move " << k;
      EXPECT_TRUE(near_pose(x.from, y.from) && near_pose(x.pre, y.pre) && near_pose(x.to, y.to)) << "scene " << i << " move " << k;
      EXPECT_TRUE(near(x.direction, y.direction)) << "scene " << i << " move " << k;
      EXPECT_NEAR(x.distance, y.distance, kSame) << "scene " << i << " move " << k;
      ASSERT_EQ(x.contact.has_value(), y.contact.has_value()) << "scene " << i << " move " << k;
      if (x.contact) {
        EXPECT_EQ(x.contact->body, y.contact->body) << "scene " << i << " move " << k;
        EXPECT_TRUE(near(x.contact->point, y.contact->point)) << "scene " << i << " move " << k;
      }
      EXPECT_EQ(x.score, y.score) << "scene " << i << " move " << k;
    }
    if (a.solved) ++solved;
  }
  EXPECT_GT(solved, 0);
  EXPECT_GT(skipped_work, 0) << "the filters never skipped anything: the test says nothing";
}

TEST(PlannerArm, InfeasibleSaysWhichMoveAndWhy) {
  const Scene base = read_scene(std::string(JIG_DATASETS) + "/demo/scene.json");
  arm::ArmConfig arm = arm::read_arm_config(arm::default_arm_config_path());
  {  // The arm's check refuses everything: its message is the detail.
    PlannerOptions po;
    po.max_grasps_per_role = 20;  // the whole search runs: keep it short
    po.arm = ArmReach{{0, 0}, std::numbers::pi / 2, 0, 1e9, {}};
    po.arm->check_move = [](const Move&) { return std::string("carry: elbow at (1.0, 2.0, z 30.0): 5.0 mm too far"); };
    const Plan p = plan_assembly(base, po);
    ASSERT_FALSE(p.solved);
    EXPECT_EQ(p.reason, "unreachable");
    ASSERT_TRUE(p.detail.has_value());
    EXPECT_EQ(p.detail->rfind("unreachable by the arm: ", 0), 0u) << *p.detail;
    EXPECT_NE(p.detail->find("carry: elbow at (1.0, 2.0, z 30.0): 5.0 mm too far"), std::string::npos) << *p.detail;
    EXPECT_GT(p.stats.arm_rejections, 0);
    // The detail goes into the plan file and back.
    EXPECT_EQ(parse_plan(plan_to_json(p), "plan").detail, p.detail);
  }
  {  // The arm 1 m away: its ring refuses every grasp point, with the distance.
    arm.X_WB = Pose2d{1100, -80, arm.X_WB.theta};
    PlannerOptions po;
    po.arm = rule(arm);
    const Plan p = plan_assembly(base, po);
    ASSERT_FALSE(p.solved);
    EXPECT_EQ(p.reason, "unreachable");
    ASSERT_TRUE(p.detail.has_value());
    EXPECT_NE(p.detail->find("mm from the base, outside its reach"), std::string::npos) << *p.detail;
  }
}

}  // namespace
}  // namespace jig::grasp
