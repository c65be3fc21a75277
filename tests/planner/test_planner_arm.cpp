// The planner's arm-reach mode against the arm module's own trajectory check:
// every plan made for an arm without wrist roll must be executable by it (yaw
// within tolerance along every slide, fingers within reach).
#include <gtest/gtest.h>

#include <random>

#include "jig/arm/config.hpp"
#include "jig/arm/trajectory.hpp"
#include "jig/geometry/check.hpp"
#include "jig/core/scene.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/grasp/planner.hpp"
#include "../common/test_support.hpp"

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

TEST(PlannerArm, EveryArmPlanIsExecutable) {
  const Scene base = read_scene(std::string(JIG_DATASETS) + "/demo/scene.json");
  const arm::ArmConfig arm = arm::read_arm_config(arm::default_arm_config_path());
  PlannerOptions po;
  po.arm = ArmReach{{arm.X_WB.tx, arm.X_WB.ty}, arm.motion.yaw_tolerance};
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
  }
  EXPECT_GE(solved, kScenes / 2) << "too few arm plans to say anything";
}

}  // namespace
}  // namespace jig::grasp
