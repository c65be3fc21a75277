// jig::physics: textbook cases with closed-form answers, the replay's verdicts
// on hand-made plans, determinism, the "physics" object, the convex pieces.
#include <gtest/gtest.h>

#include <algorithm>

#include <regex>

#include <cmath>
#include <numbers>
#include <random>

#include "jig/core/error.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/physics/figure.hpp"
#include "jig/physics/replay.hpp"
#include "partition.hpp"
#include "world.hpp"

namespace jig::physics {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::vector<Vec2d> box(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

Scene base_scene() {
  Scene s;
  s.gripper = {60.0, 0.0, 3.0, 0.5};
  s.support_friction = 0.4;
  return s;
}

// Runs `seconds` of steps applying `force` [N] at `point` [mm] on `id` each step.
void push(World& w, const std::string& id, Vec2d point, Vec2d force, double seconds, double dt) {
  const long long n = std::llround(seconds / dt);
  for (long long k = 0; k < n; ++k) {
    w.apply_force(id, w.pose(id).apply(point), force);
    w.step();
  }
}

constexpr double kDt = 1.0 / 240.0;

// A block pushed squarely against a wall: the wall's reaction balances the push, nothing moves.
TEST(Textbook, BlockPushedSquarelyAgainstWallStays) {
  Scene s = base_scene();
  s.fixed.push_back({"wall", box(0, 0, 100, 10)});
  s.objects.push_back({"block", box(40, 10, 60, 30)});
  Material m;
  World w(s, m, kDt);
  for (int k = 0; k < 48; ++k) w.step();  // let Box2D's contact skin (0.1 mm per polygon) settle
  const Pose2d p0 = w.pose("block");
  push(w, "block", {50, 20}, {0, -5.0}, 1.0, kDt);
  const Pose2d p1 = w.pose("block");
  EXPECT_LT(std::hypot(p1.tx - p0.tx, p1.ty - p0.ty), 0.1);
  EXPECT_LT(std::abs(p1.theta - p0.theta), 0.1 * kDeg);

  // The same push without the wall: 5 N >> mu*m*g (2 g block) and it leaves.
  Scene open = s;
  open.fixed.clear();
  World w2(open, m, kDt);
  push(w2, "block", {50, 20}, {0, -5.0}, 0.2, kDt);
  EXPECT_GT(std::hypot(w2.pose("block").tx, w2.pose("block").ty), 10.0);
}

// A block pushed against a wall by 5 N, then left: by statics it rests with its
// outline touching the wall's (gap 0), and stays there when the push ends.
// (Box2D's default polygon skin left 0.15 mm between them; world.cpp.)
TEST(Textbook, BlockRestsAgainstWallWithOutlinesTouching) {
  Scene s = base_scene();
  s.fixed.push_back({"wall", box(0, 0, 100, 10)});
  s.objects.push_back({"block", box(40, 11, 60, 31)});  // 1 mm above the wall
  Material m;
  World w(s, m, kDt);
  push(w, "block", {50, 21}, {0, -5.0}, 0.5, kDt);
  const double pressed = w.pose("block").ty + 1.0;  // its bottom edge's height above the wall's top [mm]
  for (int k = 0; k < 120; ++k) w.step();
  const double left = w.pose("block").ty + 1.0;
  EXPECT_NEAR(pressed, 0.0, 0.03);
  EXPECT_NEAR(left, 0.0, 0.03);
  EXPECT_LT(std::abs(w.pose("block").theta), 0.01 * kDeg);
}

// A bar resting on a frictionless post 4 mm wide, pushed down at offset d from
// the post's centre, no table friction: the moment F*d about the contact turns
// it (clockwise for d > 0) exactly when |d| exceeds the half-width of the contact (2 mm).
TEST(Textbook, OffCentrePushAgainstFrictionlessSupportRotates) {
  Scene s = base_scene();
  s.support_friction = 0.0;
  s.fixed.push_back({"post", box(48, 0, 52, 10)});
  s.objects.push_back({"bar", box(20, 10, 80, 20)});
  Material m;
  m.support_friction = 0.0;
  m.table_friction = 0.0;
  for (double d : {-15.0, -1.0, 1.0, 15.0}) {
    SCOPED_TRACE(d);
    World w(s, m, kDt);
    for (int k = 0; k < 48; ++k) w.step();
    const double th0 = w.pose("bar").theta;
    push(w, "bar", {50 + d, 20}, {0, -2.0}, 0.5, kDt);
    const double turn = w.pose("bar").theta - th0;
    if (std::abs(d) > 2.0) {
      EXPECT_GT(std::abs(turn), 5 * kDeg);
      EXPECT_EQ(turn < 0, d > 0);  // clockwise for a push right of the contact
    } else {
      EXPECT_LT(std::abs(turn), 0.1 * kDeg);
    }
  }
}

// Slides relative to the palm [mm] of a block held by the fingers (in the air:
// no table friction) under a lateral load L [N] across the grip for 1 s.
double held_block_slip(double load, double mu, double grip) {
  Scene s = base_scene();
  s.gripper.friction = mu;
  s.objects.push_back({"block", box(-10, -10, 10, 10)});
  Material m;
  m.table_friction = 0.0;
  m.finger_friction = mu;
  m.grip_force = grip;
  World w(s, m, kDt);
  w.add_gripper({-10, 0}, {10, 0}, {-1, 0}, {1, 0}, 3.0, 0.5);
  w.set_closing_speed(20.0);
  for (int k = 0; k < 60; ++k) w.step();
  const Pose2d before = w.palm().inverse().compose(w.pose("block"));
  push(w, "block", {0, 0}, {0, load}, 1.0, kDt);
  const Pose2d after = w.palm().inverse().compose(w.pose("block"));
  return std::hypot(after.tx - before.tx, after.ty - before.ty);
}

// Coulomb: two contacts each pressed with F_grip hold a lateral load up to 2*mu*F_grip.
TEST(Textbook, HeldBlockSlipsWhenLoadExceedsTwiceMuGrip) {
  const double mu = 0.5, grip = 2.0, coulomb = 2 * mu * grip;
  EXPECT_LT(held_block_slip(0.9 * coulomb, mu, grip), 0.2);
  EXPECT_GT(held_block_slip(1.1 * coulomb, mu, grip), 5.0);
  double lo = 0.5 * coulomb, hi = 1.5 * coulomb;  // bisection on "slipped more than 1 mm in 1 s"
  for (int i = 0; i < 7; ++i) {
    const double mid = 0.5 * (lo + hi);
    (held_block_slip(mid, mu, grip) > 1.0 ? hi : lo) = mid;
  }
  const double threshold = 0.5 * (lo + hi);
  EXPECT_NEAR(threshold / coulomb, 1.0, 0.05) << "replay threshold " << threshold << " N, Coulomb " << coulomb << " N";
}

// A wedge squeezed by the two fingers on faces at half-angle alpha to the grip
// axis: friction holds it exactly when alpha < atan(mu) (26.6 degrees for mu =
// 0.5); beyond, the squeeze expels it along its axis (the watermelon seed).
double wedge_travel(double alpha_deg) {
  const double t = std::tan(alpha_deg * kDeg), c = std::cos(alpha_deg * kDeg), s = std::sin(alpha_deg * kDeg);
  Scene sc = base_scene();
  sc.objects.push_back({"w", {{-10 + t * 15, -15}, {10 - t * 15, -15}, {10 + t * 15, 15}, {-10 - t * 15, 15}}});
  Material m;
  m.finger_friction = 0.5;
  World w(sc, m, kDt);
  w.add_gripper({-10, 0}, {10, 0}, {-c, -s}, {c, -s}, 3.0, 0.5);
  w.set_closing_speed(20.0);
  for (int k = 0; k < 120; ++k) w.step();
  return std::hypot(w.pose("w").tx, w.pose("w").ty);
}

TEST(Textbook, SqueezedWedgeHeldExactlyInsideTheFrictionCone) {
  EXPECT_LT(wedge_travel(0.0), 0.1);
  EXPECT_LT(wedge_travel(20.0), 1.0);   // settles by a few tenths of a mm at the closing's impact
  EXPECT_LT(wedge_travel(24.0), 1.0);
  EXPECT_GT(wedge_travel(29.0), 5.0);
  EXPECT_GT(wedge_travel(32.0), 5.0);
}


// Fingers closed on a 40 mm square (no table friction), each on a face with
// normal -x / +x, the grip axis through both contacts: the contact forces lie
// on one line, inside the friction cone (mu = 0.5, atan 26.6 deg) when the
// axis is tilted less than that off the normals. Closed form: the object is in
// equilibrium and does not turn, however the axis is offset or tilted.
double grasp_turn_deg(Vec2d c1, Vec2d c2) {
  Scene sc = base_scene();
  sc.objects.push_back({"o", box(-20, -20, 20, 20)});
  Material m;
  m.finger_friction = 0.5;
  m.table_friction = 0.0;
  World w(sc, m, kDt);
  w.add_gripper(c1, c2, {-1, 0}, {1, 0}, 3.0, 0.5);
  w.set_closing_speed(20.0);
  double turn = 0;
  for (int k = 0; k < 240; ++k) {
    w.step();
    turn = std::max(turn, std::abs(w.pose("o").theta));
  }
  EXPECT_LT(std::abs(w.finger_centres()[1].x - w.finger_centres()[0].x), 40 + 2 * 3.0 + 0.3) << "fingers not closed";
  return turn / kDeg;
}

// The bound 0.2 deg is the solver's residual at 64 velocity iterations (0.07,
// 0.13 deg measured); 16 iterations gave 0.40 and 0.59 deg and fail it.
TEST(Textbook, TiltedAntipodalGraspDoesNotTurnTheObject) {
  EXPECT_LT(grasp_turn_deg({-20, 0}, {20, 0}), 0.01);    // through the centre
  EXPECT_LT(grasp_turn_deg({-20, 12}, {20, 12}), 0.1);   // offset
  EXPECT_LT(grasp_turn_deg({-20, 5}, {20, -5}), 0.2);    // axis tilted 14 deg off the normals
  EXPECT_LT(grasp_turn_deg({-20, 8}, {20, -8}), 0.2);    // 21.8 deg
}

// A scene for the plans: a wall, a cap `a` to put against it, a pen `b` to insert into it (overlap).
Scene cap_pen_scene() {
  Scene s = base_scene();
  s.fixed.push_back({"wall", box(0, 0, 100, 10)});
  s.objects.push_back({"a", box(135, 40, 165, 60)});
  s.objects.push_back({"b", box(245, 40, 255, 80)});
  s.objects.push_back({"far", box(20, 150, 40, 170)});
  s.goal.a = "a";
  s.goal.b = "b";
  s.goal.overlap = true;
  // a ends at x 35-65, y 10-30; b at x 45-55, y 20-60 (10 mm into a).
  s.goal.relative = Pose2d{-100.0, -30.0, 0.0}.inverse().compose(Pose2d{-200.0, -20.0, 0.0});
  s.support = "wall";
  return s;
}

Plan cap_pen_plan() {
  Plan p;
  p.solved = true;
  Move sup;
  sup.object = "a";
  sup.role = MoveRole::support;
  sup.fingers = {Vec2d{135, 50}, Vec2d{165, 50}};
  sup.from = {};
  sup.pre = {-100, -20, 0};
  sup.to = {-100, -30, 0};
  sup.direction = {0, -1};
  sup.distance = 10;
  sup.contact = PlanContact{"wall", {50, 10}};
  Move ins;
  ins.object = "b";
  ins.role = MoveRole::insert;
  ins.fingers = {Vec2d{245, 70}, Vec2d{255, 70}};
  ins.from = {};
  ins.pre = {-200, -5, 0};
  ins.to = {-200, -20, 0};
  ins.direction = {0, -1};
  ins.distance = 15;
  ins.contact = PlanContact{"wall", {50, 10}};
  p.moves = {sup, ins};
  p.final_poses = {{"a", sup.to}, {"b", ins.to}, {"far", {}}};
  return p;
}

TEST(Replay, CapPenPlanEndsAssembled) {
  const Scene s = cap_pen_scene();
  ReplayOptions o;
  o.record_frames = true;
  const ReplayResult r = replay(s, cap_pen_plan(), Params{}, o);
  EXPECT_TRUE(r.success) << r.reason;
  EXPECT_EQ(r.reason, "assembled");
  EXPECT_EQ(r.failure, Failure::none);
  EXPECT_NEAR(r.final_poses.at("a").ty, -30.0, 1.0);
  EXPECT_NEAR(r.final_poses.at("b").ty, -20.0, 1.0);
  ASSERT_GE(r.frames.size(), 10u);  // start, 5 per move... and the verdict
  EXPECT_EQ(r.frames.front().label, "start");
  const draw::Canvas c = replay_strip(s, r);
  EXPECT_NE(c.to_svg().find("replay: assembled"), std::string::npos);
}

// A block held off-centre is pressed 0.3 mm past contact into the wall (it
// slips 0.3 mm in the fingers, the wall's reaction against the fingers'
// friction), then released. A rigid body stores no elastic energy: with the
// grip gone nothing pushes it, so by statics it stays where the arm left it.
// (On regression plans wedged against posts and corners, opening the fingers
// at full force in one step kicked the object by up to 3 degrees, the solver's
// stored impulses; replay.cpp ramps the grip down. This box is the statics check.)
TEST(Replay, ReleasedBlockPressedAgainstWallStays) {
  Scene s = cap_pen_scene();
  Plan p = cap_pen_plan();
  p.moves.resize(1);
  p.moves[0].fingers = {Vec2d{135, 44}, Vec2d{165, 52}};  // below the centre and tilted 15 deg: a moment about the wall
  p.moves[0].to = {-100, -30.3, 0};
  p.moves[0].distance = 10.3;
  p.final_poses["a"] = p.moves[0].to;
  ReplayOptions o;
  o.record_frames = true;
  const ReplayResult r = replay(s, p, Params{}, o);
  const Frame *at_to = nullptr, *released = nullptr;
  for (const Frame& f : r.frames) {
    if (f.label == "1 to") at_to = &f;
    if (f.label == "1 released") released = &f;
  }
  ASSERT_TRUE(at_to && released) << r.reason;
  const Pose2d q0 = at_to->poses.at("a"), q1 = released->poses.at("a");
  EXPECT_NEAR(q0.ty, -30.0, 0.2);  // held at the wall (slipped in the fingers)
  EXPECT_LT(std::hypot(q1.tx - q0.tx, q1.ty - q0.ty), 0.05);
  EXPECT_LT(std::abs(q1.theta - q0.theta), 0.05 * kDeg);
}

// The support is necessary: the insertion's drag (insert_friction * grip_force = 1 N)
// exceeds the table's hold on a (mu*m*g = 0.3 * 3 g * g = 0.009 N), so without the wall a goes.
TEST(Replay, InsertionWithoutSupportPushesTheSupportedObjectAway) {
  Scene s = cap_pen_scene();
  s.fixed.clear();
  s.support.reset();
  const ReplayResult r = replay(s, cap_pen_plan(), Params{}, {});
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failure, Failure::supported_pushed_off) << r.reason;
  EXPECT_EQ(r.move, 1);
  EXPECT_NE(r.reason.find("supported object pushed off the support by"), std::string::npos) << r.reason;
}

// A plan corrupted to slide 5 mm past the contact with the wall jams 5 mm short.
TEST(Replay, PlanSlidingPastContactJams) {
  const Scene s = cap_pen_scene();
  Plan p = cap_pen_plan();
  p.moves[0].to = {-100, -35, 0};
  p.moves[0].distance = 15;
  const ReplayResult r = replay(s, p, Params{}, {});
  EXPECT_EQ(r.failure, Failure::jammed_short) << r.reason;
  EXPECT_EQ(r.move, 0);
  EXPECT_NE(r.reason.find("move 1 (a, support): jammed 5."), std::string::npos) << r.reason;
}

// Spec section 6: dropped in the carry exactly when 2 * mu * F_grip < m * g.
TEST(Replay, DroppedInTheCarryByTheWeightRule) {
  const Scene s = cap_pen_scene();
  Params p;
  p.grip_force = 0.01;  // 2 * 0.5 * 0.01 N = 0.01 N; a is 600 mm^2
  const double density_at_threshold = 0.01 / 9.81 * 1000.0 / 600.0;  // [g/mm^2]
  p.density = density_at_threshold * 1.05;
  ReplayResult r = replay(s, cap_pen_plan(), p, {});
  EXPECT_EQ(r.failure, Failure::dropped_in_carry) << r.reason;
  EXPECT_NE(r.reason.find("move 1 (a): dropped in the carry: 2*mu*F = 0.01 N < m*g"), std::string::npos) << r.reason;
  p.density = density_at_threshold * 0.95;
  r = replay(s, cap_pen_plan(), p, {});
  EXPECT_NE(r.failure, Failure::dropped_in_carry) << r.reason;
}

TEST(Replay, BystanderInTheSlideIsNamed) {
  Scene s = cap_pen_scene();
  // In the path of a's right finger (centre x 68.5, y 30 -> 20, radius 3): pushed 7 mm down.
  s.objects[2].polygon = box(66, 18, 76, 24);
  const ReplayResult r = replay(s, cap_pen_plan(), Params{}, {});
  EXPECT_EQ(r.failure, Failure::bystander_pushed) << r.reason;
  EXPECT_EQ(r.move, 0);
  EXPECT_NE(r.reason.find("move 1 (a): bystander far pushed by"), std::string::npos) << r.reason;
}

// A start error of b along its own long side, 2 mm (the fingers close on the
// same two faces, 2 mm nearer b's end), and no other noise: the open-loop plan
// carries b 2 mm off its goal relative to a (the pen inserted 2 mm less deep).
// Measured against the plan carried from the start, the physics added nothing
// (assembled); strict, b is 2 mm off the goal (not assembled).
TEST(Replay, StrictFinalCountsACarriedStartError) {
  const Scene s = cap_pen_scene();
  const Plan p = cap_pen_plan();
  Perturbation q;
  q.start["b"] = Pose2d{0.0, 2.0, 0.0};
  const ReplayResult carried = replay(s, p, Params{}, {}, q);
  EXPECT_TRUE(carried.success) << carried.reason;
  ReplayOptions strict;
  strict.final_reference = ReplayOptions::FinalReference::goal;
  const ReplayResult r = replay(s, p, Params{}, strict, q);
  EXPECT_EQ(r.failure, Failure::not_assembled) << r.reason;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.reason, m, std::regex(R"(off by ([0-9.]+) mm)"))) << r.reason;
  EXPECT_NEAR(std::stod(m[1].str()), 2.0, 0.1) << r.reason;  // the carried 2 mm, less what the insertion slips
  // Without a start error both verdicts are the plain replay's.
  EXPECT_TRUE(replay(s, p, Params{}, strict).success);
}

// Two blocks stacked on a wall (overlap: false): a (30 x 20 mm) pushed flush
// onto the wall, b (20 x 20 mm) pushed flush onto a's top face.
// The cap/pen scene's wall and a, without the bystander.
Scene stacked_scene() {
  Scene s = cap_pen_scene();
  s.objects = {s.objects[0], {"b", box(240, 40, 260, 60)}};
  s.goal.overlap = false;
  // a ends at x 35-65, y 10-30; b at x 40-60, y 30-50, on a's top face.
  s.goal.relative = Pose2d{-100.0, -30.0, 0.0}.inverse().compose(Pose2d{-200.0, -10.0, 0.0});
  return s;
}

Plan stacked_plan() {
  Plan p = cap_pen_plan();
  Move& ins = p.moves[1];
  ins.fingers = {Vec2d{240, 50}, Vec2d{260, 50}};
  ins.pre = {-200, 0, 0};
  ins.to = {-200, -10, 0};
  ins.distance = 10;
  p.final_poses = {{"a", p.moves[0].to}, {"b", ins.to}};
  return p;
}

// a starts turned +0.9 degrees, b -0.9 (about their centroids). Pushed flush,
// the wall turns a back to its planned pose, and a's face turns b most of the
// way back (its corner meets a 0.16 mm early; the slide ends at the planned
// `to`): each a turn under 1 degree in the fingers. b relative to a ends
// within a degree of the goal itself but more than a degree from where the
// open-loop plan carries it (the carried start turns differ by 1.8 degrees).
// The default verdict accepts the goal, as --strict does; --carried alone
// counts the correction as a failure.
TEST(Replay, StartTurnTakenOutByFlushContactsIsAssembled) {
  const Scene s = stacked_scene();
  const Plan p = stacked_plan();
  ASSERT_TRUE(replay(s, p, Params{}).success) << replay(s, p, Params{}).reason;
  Perturbation q;
  q.start["a"] = Pose2d{0.0, 0.0, 0.9 * kDeg};
  q.start["b"] = Pose2d{0.0, 0.0, -0.9 * kDeg};
  const ReplayResult r = replay(s, p, Params{}, {}, q);
  EXPECT_TRUE(r.success) << r.reason;
  EXPECT_NEAR(r.final_poses.at("a").theta, 0.0, 0.2 * kDeg);  // flush on the wall
  const double turn_b = r.final_poses.at("b").theta;
  EXPECT_LT(turn_b, 0.0);
  EXPECT_GT(turn_b, -0.45 * kDeg);  // less than half its start turn is left
  ReplayOptions strict, carried;
  strict.final_reference = ReplayOptions::FinalReference::goal;
  carried.final_reference = ReplayOptions::FinalReference::carried;
  EXPECT_TRUE(replay(s, p, Params{}, strict, q).success);
  const ReplayResult c = replay(s, p, Params{}, carried, q);
  EXPECT_EQ(c.failure, Failure::not_assembled) << c.reason;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(c.reason, m, std::regex(R"(off by [0-9.]+ mm, ([0-9.]+) degrees$)"))) << c.reason;
  // The carried reference's turn is -1.8 degrees: the error is what the contacts took out.
  EXPECT_NEAR(std::stod(m[1].str()), (turn_b - r.final_poses.at("a").theta) / kDeg + 1.8, 0.02) << c.reason;
  EXPECT_GT(std::stod(m[1].str()), 1.0) << c.reason;
}

// a starts turned 3 degrees (beyond the noise's 1, so that each correction
// exceeds the 1 degree bound). The support move presses it onto the wall,
// which turns it back 1.5 degrees in the fingers (the slide ends at the
// planned `to`); then b, pressed flat onto a's top face, turns a the other
// 1.5 degrees flush onto the wall. The end state is the goal itself (a at its
// planned pose, b on it): the issue's verdict (the end state) is success, and
// the two corrections are events; with move_checks the first (the slip) fails
// the replay at once, as every event did before 2026-12-24.
TEST(Replay, CorrectionsBeyondTheBoundsAreEventsWhenTheEndStateIsRight) {
  const Scene s = stacked_scene();
  const Plan p = stacked_plan();
  Perturbation q;
  q.start["a"] = Pose2d{0.0, 0.0, 3.0 * kDeg};
  const ReplayResult r = replay(s, p, Params{}, {}, q);
  EXPECT_TRUE(r.success) << r.reason;
  EXPECT_EQ(r.reason, "assembled");
  EXPECT_NEAR(r.final_poses.at("a").theta, 0.0, 0.05 * kDeg);  // flush on the wall
  EXPECT_NEAR(r.final_poses.at("a").ty, -30.0, 0.05);
  ASSERT_EQ(r.events.size(), 2u);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.events[0], m,
                                std::regex(R"(^move 1 \(a\): held object slipped in the fingers by [0-9.]+ mm, ([0-9.]+) degrees$)")))
      << r.events[0];
  const double slip = std::stod(m[1].str());
  ASSERT_TRUE(std::regex_search(
      r.events[1], m,
      std::regex(R"(^move 2 \(b into a\): supported object rotated off the support by ([0-9.]+) degrees$)")))
      << r.events[1];
  EXPECT_GT(slip, 1.0);
  EXPECT_GT(std::stod(m[1].str()), 1.0);
  EXPECT_NEAR(slip + std::stod(m[1].str()), 3.0, 0.05);  // the two corrections take out the start turn
  ReplayOptions checks;
  checks.move_checks = true;
  const ReplayResult c = replay(s, p, Params{}, checks, q);
  EXPECT_EQ(c.failure, Failure::slipped_in_fingers) << c.reason;
  EXPECT_EQ(c.move, 0);
  EXPECT_EQ(c.reason, r.events[0]);
}

// An event followed by a failed end state names the failure: the first event,
// then what failed at the end. a starts turned 3 degrees, the wall takes out
// half of it (the slip), and b, its slide stopped 2 mm above a, never touches
// a to take out the rest: b relative to a is turned 1.5 degrees at the end.
TEST(Replay, FailedEndStateIsNamedByTheFirstEvent) {
  const Scene s = stacked_scene();
  Plan p = stacked_plan();
  p.moves[1].to.ty += 2.0;
  p.moves[1].distance -= 2.0;
  Perturbation q;
  q.start["a"] = Pose2d{0.0, 0.0, 3.0 * kDeg};
  const ReplayResult r = replay(s, p, Params{}, {}, q);
  EXPECT_EQ(r.failure, Failure::slipped_in_fingers) << r.reason;
  EXPECT_EQ(r.move, 0);
  EXPECT_TRUE(std::regex_search(
      r.reason, std::regex(R"(^move 1 \(a\): held object slipped in the fingers by [0-9.]+ mm, 1\.[0-9]+ degrees; at the end: not assembled: b relative to a off by [0-9.]+ mm, 1\.[0-9]+ degrees from the goal)")))
      << r.reason;
}

// Off both references: b pushed 3 mm past its goal along a's face by a plan
// corrupted sideways (to moved 3 mm in x, the carry teleports it) ends 3 mm
// from the goal and from where the plan carries it; the reason gives both.
TEST(Replay, OffBothReferencesIsNotAssembledWithBothFigures) {
  const Scene s = stacked_scene();
  Plan p = stacked_plan();
  p.moves[1].pre.tx += 3.0;
  p.moves[1].to.tx += 3.0;
  Perturbation q;
  q.start["b"] = Pose2d{0.0, 0.0, 0.5 * kDeg};
  const ReplayResult r = replay(s, p, Params{}, {}, q);
  EXPECT_EQ(r.failure, Failure::not_assembled) << r.reason;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      r.reason, m,
      std::regex(R"(b relative to a off by ([0-9.]+) mm, ([0-9.]+) degrees from the goal, ([0-9.]+) mm, ([0-9.]+) degrees from where the plan carries it)")))
      << r.reason;
  EXPECT_NEAR(std::stod(m[1].str()), 3.0, 0.3) << r.reason;
  EXPECT_NEAR(std::stod(m[3].str()), 3.0, 0.3) << r.reason;
}

TEST(Replay, SameSeedSameResult) {
  const Scene s = cap_pen_scene();
  const Plan p = cap_pen_plan();
  const Perturbation q1 = draw_perturbation(s, {}, 7), q2 = draw_perturbation(s, {}, 7), q3 = draw_perturbation(s, {}, 8);
  EXPECT_EQ(q1.start, q2.start);
  EXPECT_NE(q1.start, q3.start);
  const ReplayResult r1 = replay(s, p, Params{}, {}, q1), r2 = replay(s, p, Params{}, {}, q2);
  EXPECT_EQ(r1.final_poses, r2.final_poses);  // bit for bit
  EXPECT_EQ(r1.reason, r2.reason);
  const ReplayResult r3 = replay(s, p, Params{}, {}, q3);
  EXPECT_NE(r1.final_poses, r3.final_poses);
  const TrialsResult t1 = replay_trials(s, p, Params{}, 3, true, 11), t2 = replay_trials(s, p, Params{}, 3, true, 11);
  EXPECT_EQ(t1.successes, t2.successes);
  EXPECT_EQ(t1.failures, t2.failures);
  // The noise stays within its bounds.
  for (const auto& [id, d] : q1.start) {
    EXPECT_LE(std::abs(d.tx), 0.5);
    EXPECT_LE(std::abs(d.theta), kDeg);
  }
  EXPECT_GE(q1.grip_force, 0.7);
  EXPECT_LE(q1.grip_force, 1.3);
}

// passes_trials (jig plan --physics --physics-trials: the noisy trials stop
// once the verdict is known) against the full replay_trials' rate, for every
// count and rate, on a noise large enough that the cap-pen plan fails some
// trials. The reference's per-trial outcomes give the least number of replays
// in closed form: the first prefix after which every continuation agrees.
TEST(Replay, PassesTrialsStopsEarlyWithTheFullRunsVerdict) {
  const Scene s = cap_pen_scene();
  const Plan p = cap_pen_plan();
  NoiseModel big;
  big.pose_mm = 1.0;
  big.pose_rad = 1.5 * kDeg;
  constexpr int kMaxTrials = 8;
  constexpr std::uint64_t kSeed = 31;
  const TrialsResult all = replay_trials(s, p, Params{}, kMaxTrials, true, kSeed, {}, big);
  ASSERT_GT(all.successes, 0);
  ASSERT_LT(all.successes, kMaxTrials) << "the noise must make some trials fail for the test to mean anything";
  std::vector<bool> ok;
  for (const std::string& r : all.reasons) ok.push_back(r == "assembled");
  for (int n = 1; n <= kMaxTrials; ++n)
    for (const double rate : {0.0, 0.2, 0.5, 2.0 / 3.0, 0.8, 0.9, 1.0}) {
      // Trial i uses seed + i whatever n is: the first n outcomes are the reference's.
      int succ = 0;
      for (int i = 0; i < n; ++i) succ += ok[static_cast<std::size_t>(i)] ? 1 : 0;
      const bool expected = static_cast<double>(succ) / n >= rate;
      int least = n;  // the fewest replays after which the verdict is settled
      for (int k = 0, sk = 0; k <= n; sk += k < n && ok[static_cast<std::size_t>(k)] ? 1 : 0, ++k)
        if (static_cast<double>(sk) / n >= rate || static_cast<double>(sk + (n - k)) / n < rate) {
          least = k;
          break;
        }
      int replays = -1;
      EXPECT_EQ(passes_trials(s, p, Params{}, n, rate, kSeed, &replays, {}, big), expected) << n << " " << rate;
      EXPECT_EQ(replays, least) << n << " " << rate;
    }
}

TEST(Params, DefaultsAndErrors) {
  const Params d = parse_params(R"({"format": "jig-scene/1"})", "s.json");
  EXPECT_EQ(d.grip_force, 10.0);
  std::vector<std::string> warnings;
  const Params p = parse_params(R"({"physics": {"grip_force": 3, "table_friction": 0.2, "colour": 1}})", "s.json", &warnings);
  EXPECT_EQ(p.grip_force, 3.0);
  EXPECT_EQ(p.table_friction, 0.2);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], "s.json: physics.colour: unknown field ignored");
  try {
    parse_params(R"({"physics": {"table_friction": -0.5}})", "s.json");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s.json: physics.table_friction"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-0.5"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_params(R"({"physics": {"grip_force": 0}})", "s.json"), InputError);
  EXPECT_THROW(parse_params(R"({"physics": [1]})", "s.json"), InputError);
  // The scene reader knows the field (no "unknown field" warning).
  std::vector<std::string> scene_warnings;
  parse_scene(R"({"format": "jig-scene/1", "units": "mm", "fixed": [], "objects": [
      {"id": "a", "polygon": [[0,0],[10,0],[10,10]]}, {"id": "b", "polygon": [[20,0],[30,0],[30,10]]}],
      "goal": {"a": "a", "b": "b", "relative": [0,0,0]},
      "gripper": {"max_opening": 60, "min_opening": 0, "finger_radius": 4, "friction": 0.5},
      "support_friction": 0.4, "clearance": 10, "physics": {"grip_force": 2}})",
              "s.json", &scene_warnings);
  EXPECT_TRUE(scene_warnings.empty()) << scene_warnings[0];
}

// Convex pieces against the shoelace area, on random star-shaped polygons (seeded).
TEST(Partition, PiecesAreConvexSmallAndCoverThePolygon) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> radius(5.0, 40.0);
  for (int t = 0; t < 300; ++t) {
    const int n = 3 + static_cast<int>(rng() % 40);
    std::vector<Vec2d> ring;
    for (int i = 0; i < n; ++i) {
      const double a = 2 * std::numbers::pi * i / n, r = radius(rng);
      ring.push_back({100 + r * std::cos(a), 50 + r * std::sin(a)});
    }
    ring = exact_simple_ring(ring, "star");
    const auto pieces = convex_pieces(ring);
    double area = 0.0;
    for (const auto& p : pieces) {
      ASSERT_GE(p.size(), 3u);
      ASSERT_LE(p.size(), 8u);
      for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec2d a = p[i], b = p[(i + 1) % p.size()], c = p[(i + 2) % p.size()];
        ASSERT_GE((b - a).cross(c - b), -1e-9) << "piece not convex, case " << t;
      }
      area += signed_area(p);
    }
    // Only slivers under 0.1 mm^2 may be dropped.
    EXPECT_NEAR(area, signed_area(ring), 0.1 * static_cast<double>(n)) << "case " << t;
  }
}

// Nearly collinear vertices (a fine outline, as MPEG-7's 256-point ones) are
// dropped from the pieces: Box2D's float hull aborted on such a piece. Random
// polygons with midpoints pushed off their edges by up to 1e-4 of the edge:
// no piece keeps a vertex turning by less than asin(1e-3), and the area is kept.
TEST(Partition, NearlyCollinearVerticesAreDropped) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> radius(20.0, 40.0), off(-1e-4, 1e-4);
  int dropped = 0;
  for (int t = 0; t < 300; ++t) {
    const int n = 3 + static_cast<int>(rng() % 12);
    std::vector<Vec2d> base, ring;
    for (int i = 0; i < n; ++i) {
      const double a = 2 * std::numbers::pi * i / n, r = radius(rng);
      base.push_back({100 + r * std::cos(a), 50 + r * std::sin(a)});
    }
    for (int i = 0; i < n; ++i) {
      const Vec2d p = base[i], q = base[(i + 1) % n], d = q - p;
      ring.push_back(p);
      for (int k = 1; k <= 3; ++k) {  // three points along the edge, each a hair off it
        const double f = k / 4.0, e = off(rng);
        ring.push_back({p.x + f * d.x - e * d.y, p.y + f * d.y + e * d.x});
      }
    }
    ring = exact_simple_ring(ring, "fine");
    const auto pieces = convex_pieces(ring);
    double area = 0.0;
    std::vector<Vec2d> kept;
    for (const auto& p : pieces) {
      ASSERT_GE(p.size(), 3u);
      kept.insert(kept.end(), p.begin(), p.end());
      for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec2d a = p[(i + p.size() - 1) % p.size()], b = p[i], c = p[(i + 1) % p.size()];
        ASSERT_GT(std::abs((b - a).cross(c - b)), 1e-3 * (b - a).norm() * (c - b).norm()) << "case " << t;
      }
      area += signed_area(p);
    }
    dropped += std::any_of(ring.begin(), ring.end(), [&](const Vec2d& v) {
      return std::none_of(kept.begin(), kept.end(), [&](const Vec2d& k) { return (k - v).norm() < 1e-9; });
    });
    EXPECT_NEAR(area, signed_area(ring), 0.01 * signed_area(ring)) << "case " << t;
  }
  EXPECT_GT(dropped, 250);  // the near-collinear points were there to drop
}

}  // namespace
}  // namespace jig::physics
