#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "jig/arm/kinematics.hpp"
#include "test_util.hpp"

using namespace jig::arm;

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kPosTol = 1e-6;  // [mm]
constexpr double kAngTol = 1e-9;  // [rad]
}  // namespace

// Seeded points in the table: IK, then FK gives the point back with the hand pointing down.
TEST(Kinematics, IkThenFkRoundTripOnSeededPoints) {
  const ArmConfig arm = test::default_arm();
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> ux(-150, 350), uy(-300, 200), uz(0, 60);
  int reachable = 0;
  for (int i = 0; i < 20000; ++i) {
    const GraspPose t{ux(rng), uy(rng), uz(rng), 0};
    const IkResult ik = inverse_kinematics(arm, t, false);
    if (ik.status != IkStatus::ok) {
      EXPECT_FALSE(ik.why.empty());
      EXPECT_FALSE(ik.joint.empty());
      continue;
    }
    ++reachable;
    const FkResult fk = forward_kinematics(arm, ik.q);
    ASSERT_NEAR(fk.pose.x, t.x, kPosTol) << i;
    ASSERT_NEAR(fk.pose.y, t.y, kPosTol) << i;
    ASSERT_NEAR(fk.pose.z, t.z, kPosTol) << i;
    ASSERT_NEAR(fk.hand_from_vertical, kPi, kAngTol) << i;
    ASSERT_NEAR(yaw_difference(fk.pose.yaw, reachable_yaw(arm, t.x, t.y)), 0, kAngTol);
    for (int j = 0; j < kArmJoints; ++j) {
      EXPECT_GE(ik.q[j], arm.joints[j].min_rad);
      EXPECT_LE(ik.q[j], arm.joints[j].max_rad);
    }
  }
  std::cerr << "[ ik-fk ] " << reachable << " of 20000 seeded points reachable, all round-tripped\n";
  EXPECT_GT(reachable, 2000) << "the sample must cover the workspace";
}

// Seeded joint configurations with the hand down: FK, then IK gives the same joints.
TEST(Kinematics, FkThenIkRoundTripOnSeededJoints) {
  const ArmConfig arm = test::default_arm();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u01(0, 1);
  int tested = 0;
  for (int i = 0; i < 20000 && tested < 5000; ++i) {
    JointAngles q{};
    for (int j = 0; j < 3; ++j) q[j] = arm.joints[j].min_rad + u01(rng) * (arm.joints[j].max_rad - arm.joints[j].min_rad);
    q[2] = 0.05 + u01(rng) * (arm.joints[2].max_rad - 0.05);  // elbow up: the IK's branch
    q[3] = kPi - q[1] - q[2];
    if (q[3] < arm.joints[3].min_rad || q[3] > arm.joints[3].max_rad) continue;
    const FkResult fk = forward_kinematics(arm, q);
    // Keep configurations whose grasp point is in front of the base (r > 0 along the pan direction).
    const double r = arm.links.upper_arm * std::sin(q[1]) + arm.links.forearm * std::sin(q[1] + q[2]);
    if (r < 5) continue;
    ++tested;
    const IkResult ik = inverse_kinematics(arm, fk.pose, true);
    ASSERT_EQ(ik.status, IkStatus::ok) << ik.why;
    for (int j = 0; j < kArmJoints; ++j) ASSERT_NEAR(ik.q[j], q[j], 1e-7) << "joint " << j << " case " << i;
  }
  EXPECT_GE(tested, 5000);
}

TEST(Kinematics, WorkspaceAndYaw) {
  const ArmConfig arm = test::default_arm();  // base at (100, -80) facing +y
  EXPECT_TRUE(in_workspace(arm, 100, 60, 6));
  EXPECT_FALSE(in_workspace(arm, 100, 150, 6));  // 230 mm away: beyond reach
  auto far = inverse_kinematics(arm, {100, 150, 6, 0});
  EXPECT_EQ(far.status, IkStatus::out_of_reach);
  EXPECT_EQ(far.joint, "elbow");
  EXPECT_NE(far.why.find("reach 0.0..212.0 mm"), std::string::npos) << far.why;
  // Straight ahead the finger line is along the table's x axis.
  EXPECT_NEAR(yaw_difference(reachable_yaw(arm, 100, 60), 0), 0, 1e-12);
  auto ok = inverse_kinematics(arm, {100, 60, 6, kPi});
  EXPECT_EQ(ok.status, IkStatus::ok);
  auto twisted = inverse_kinematics(arm, {100, 60, 6, 0.3});
  EXPECT_EQ(twisted.status, IkStatus::yaw);
  EXPECT_EQ(twisted.joint, "pan");
  EXPECT_NEAR(twisted.yaw_error, 0.3, 1e-12);
  // Joint limit: a point behind the base needs more pan than 140 deg.
  auto behind = inverse_kinematics(arm, {100, -200, 6, 0}, false);
  EXPECT_EQ(behind.status, IkStatus::joint_limit);
  EXPECT_EQ(behind.joint, "pan");
  EXPECT_EQ(behind.why.rfind("pan ", 0), 0u) << behind.why;
  EXPECT_NE(behind.why.find("deg outside [-140.0, 140.0]"), std::string::npos) << behind.why;
}
