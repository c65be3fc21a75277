// jig::ros1 conversions: markers against the scene file read as plain JSON (not
// through jig's reader), the joint trajectory against the arm's forward
// kinematics (not the inverse it was solved with), images byte by byte.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "jig/arm/kinematics.hpp"
#include "jig/arm/trajectory.hpp"
#include "jig/core/error.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/ros/convert.hpp"
#include "jig/ros/service.hpp"

namespace {

namespace fs = std::filesystem;
using Marker = jig::ros1::MarkerData;

const fs::path kData = JIG_DATASETS;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::map<std::string, const Marker*> by_key(const std::vector<Marker>& a) {
  std::map<std::string, const Marker*> out;
  for (const Marker& m : a) out[m.ns + "#" + std::to_string(m.id)] = &m;
  return out;
}

TEST(RosMarkers, SceneOutlinesAreTheFilesPolygonsInMetres) {
  const nlohmann::json file = nlohmann::json::parse(slurp(kData / "demo" / "scene.json"));
  const jig::Scene scene = jig::read_scene(kData / "demo" / "scene.json");
  const auto a = jig::ros1::scene_markers(scene);
  const std::size_t bodies = file["fixed"].size() + file["objects"].size();
  ASSERT_EQ(a.size(), 1 + 2 * bodies);
  EXPECT_EQ(a[0].action, Marker::delete_all);
  const auto keyed = by_key(a);
  for (const char* list : {"fixed", "objects"})
    for (const auto& body : file[list]) {
      const std::string id = body["id"];
      const auto it = keyed.find("scene/" + id + "#0");
      ASSERT_NE(it, keyed.end()) << id;
      const Marker& m = *it->second;
      EXPECT_EQ(m.type, Marker::line_strip);
      const auto& poly = body["polygon"];
      ASSERT_EQ(m.points.size(), poly.size() + 1) << id;  // closed: the first vertex again
      // The demo's polygons are written CCW, so the order is the file's.
      for (std::size_t k = 0; k <= poly.size(); ++k) {
        const auto& v = poly[k % poly.size()];
        EXPECT_NEAR(m.points[k].x, v[0].get<double>() / 1000, 1e-12) << id << " vertex " << k;
        EXPECT_NEAR(m.points[k].y, v[1].get<double>() / 1000, 1e-12) << id << " vertex " << k;
        EXPECT_EQ(m.points[k].z, 0.0);
      }
      const auto label = keyed.find("scene/" + id + "#1");
      ASSERT_NE(label, keyed.end());
      EXPECT_EQ(label->second->type, Marker::text_view_facing);
      EXPECT_EQ(label->second->text, id);
    }
}

// A plan for the demo scene, from the file the arm tests use.
struct DemoPlan {
  jig::Scene scene = jig::read_scene(kData / "demo" / "scene.json");
  jig::arm::ArmConfig arm = jig::arm::read_arm_config(kData / "arm" / "arm.json");
};

// Planned once (about a second) through the node's own request path, with the arm.
jig::Plan plan_for(const jig::Scene& scene, const jig::arm::ArmConfig& arm) {
  static const jig::Plan plan = [&] {
    const auto out = jig::ros1::plan_request({jig::scene_to_json(scene), arm, 60.0});
    EXPECT_EQ(out.status, jig::ros1::PlanStatus::solved) << out.message;
    return out.plan.value_or(jig::Plan{});
  }();
  return plan;
}

TEST(RosMarkers, PlanStepsArePreToSlideAndFingers) {
  DemoPlan d;
  const jig::Plan plan = plan_for(d.scene, d.arm);
  ASSERT_TRUE(plan.solved);
  const auto a = jig::ros1::plan_markers(d.scene, plan);
  ASSERT_EQ(a.size(), 1 + 4 * plan.moves.size() + plan.final_poses.size());
  EXPECT_EQ(a[0].action, Marker::delete_all);
  const auto keyed = by_key(a);
  for (std::size_t i = 0; i < plan.moves.size(); ++i) {
    const jig::Move& m = plan.moves[i];
    const jig::Body& o = *d.scene.find(m.object);
    const std::string ns = "plan/" + std::to_string(i + 1);
    const Marker& at_to = *keyed.at(ns + "#1");
    ASSERT_EQ(at_to.points.size(), o.polygon.size() + 1);
    // Vertex 0 moved by `to`, by hand: R(theta) p + t.
    const double c = std::cos(m.to.theta), s = std::sin(m.to.theta);
    const jig::Vec2d p = o.polygon[0];
    EXPECT_NEAR(at_to.points[0].x, (c * p.x - s * p.y + m.to.tx) / 1000, 1e-12);
    EXPECT_NEAR(at_to.points[0].y, (s * p.x + c * p.y + m.to.ty) / 1000, 1e-12);
    const Marker& arrow = *keyed.at(ns + "#2");
    ASSERT_EQ(arrow.type, Marker::arrow);
    ASSERT_EQ(arrow.points.size(), 2u);
    // The slide: `distance` along `direction` (spec: pre = to - distance * direction).
    EXPECT_NEAR(std::hypot(arrow.points[1].x - arrow.points[0].x, arrow.points[1].y - arrow.points[0].y),
                m.distance / 1000, 1e-9);
    EXPECT_NEAR((arrow.points[1].x - arrow.points[0].x) * 1000, m.distance * m.direction.x, 1e-6);
    const Marker& fingers = *keyed.at(ns + "#3");
    ASSERT_EQ(fingers.points.size(), 2u);
    EXPECT_NEAR(fingers.points[1].x, m.fingers[1].x / 1000, 1e-12);
    EXPECT_NEAR(fingers.scale.x, 2 * d.scene.gripper.finger_radius / 1000, 1e-12);
  }
  for (const auto& [id, X] : plan.final_poses) EXPECT_EQ(keyed.count("final/" + id + "#0"), 1u) << id;
}

TEST(RosMarkers, InfeasiblePlanClearsOnlyAndUnknownObjectIsNamed) {
  DemoPlan d;
  jig::Plan none;
  none.reason = "blocked";
  const auto a = jig::ros1::plan_markers(d.scene, none);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].action, Marker::delete_all);
  jig::Plan bad = plan_for(d.scene, d.arm);
  bad.moves[0].object = "ghost";
  try {
    jig::ros1::plan_markers(d.scene, bad);
    FAIL() << "no throw";
  } catch (const jig::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("\"ghost\""), std::string::npos) << e.what();
  }
}

TEST(RosTrajectory, GraspWaypointsReachTheFingersMidpoint) {
  DemoPlan d;
  const jig::Plan plan = plan_for(d.scene, d.arm);
  const auto r = jig::ros1::joint_trajectory(plan, d.arm);
  ASSERT_TRUE(r.trajectory) << r.error;
  const auto& t = *r.trajectory;
  ASSERT_EQ(t.joint_names.size(), 5u);
  EXPECT_EQ(t.joint_names[0], "pan");
  EXPECT_EQ(t.joint_names[4], "gripper");
  const auto steps = jig::arm::plan_trajectory(plan, d.arm);
  ASSERT_TRUE(steps.trajectory);
  ASSERT_EQ(t.points.size(), steps.trajectory->steps.size());
  // Home first and last (the arm file's home angles, read back as degrees).
  for (int j = 0; j < 4; ++j) {
    EXPECT_NEAR(t.points.front().positions[j], d.arm.motion.home[j], 1e-12);
    EXPECT_NEAR(t.points.back().positions[j], d.arm.motion.home[j], 1e-12);
  }
  double last = -1;
  for (const auto& p : t.points) {
    EXPECT_GE(p.time_from_start_s, last);
    last = p.time_from_start_s;
    for (int j = 0; j < 4; ++j) {
      EXPECT_GE(p.positions[j], d.arm.joints[j].min_rad - 1e-9);
      EXPECT_LE(p.positions[j], d.arm.joints[j].max_rad + 1e-9);
    }
  }
  EXPECT_GT(last, 1.0);  // a few seconds of motion at 90 deg/s
  // For each move, some point puts the grasp point (forward kinematics) on the fingers' midpoint at grasp height.
  for (const jig::Move& m : plan.moves) {
    const jig::Vec2d mid = (m.fingers[0] + m.fingers[1]) * 0.5;
    double best = 1e9;
    for (const auto& p : t.points) {
      jig::arm::JointAngles q{p.positions[0], p.positions[1], p.positions[2], p.positions[3]};
      const auto fk = jig::arm::forward_kinematics(d.arm, q);
      best = std::min(best, std::hypot(std::hypot(fk.pose.x - mid.x, fk.pose.y - mid.y), fk.pose.z - d.arm.motion.grasp_height));
    }
    EXPECT_LT(best, 0.01) << m.object;  // [mm]
  }
}

TEST(RosTrajectory, InfeasiblePlanHasNone) {
  DemoPlan d;
  jig::Plan none;
  none.reason = "blocked";
  const auto r = jig::ros1::joint_trajectory(none, d.arm);
  EXPECT_FALSE(r.trajectory);
  EXPECT_NE(r.error.find("infeasible"), std::string::npos) << r.error;
}

// An image message's fields over `bytes` (kept by the caller).
struct TestImage {
  std::vector<std::uint8_t> data;
  jig::ros1::ImageView view;
  std::uint32_t step = 0;
};
TestImage image(const std::string& encoding, int w, int h, int channels, int pad = 0) {
  TestImage im;
  im.step = static_cast<std::uint32_t>(w * channels + pad);
  im.data.resize(static_cast<std::size_t>(im.step) * h);
  for (std::size_t i = 0; i < im.data.size(); ++i) im.data[i] = static_cast<std::uint8_t>(i * 7 + 3);
  im.view = {encoding, static_cast<std::uint32_t>(w), static_cast<std::uint32_t>(h), im.step, im.data.data(),
             im.data.size()};
  return im;
}

TEST(RosImage, Rgb8AndBgr8AndMono8ToBgrWithPaddedRows) {
  const auto rgb = image("rgb8", 5, 3, 3, 2);
  const cv::Mat a = jig::ros1::image_to_bgr(rgb.view);
  ASSERT_EQ(a.type(), CV_8UC3);
  ASSERT_EQ(a.cols, 5);
  ASSERT_EQ(a.rows, 3);
  const std::size_t at = 2 * rgb.step + 4 * 3;  // row 2, column 4
  EXPECT_EQ(a.at<cv::Vec3b>(2, 4)[0], rgb.data[at + 2]);  // B from R's place
  EXPECT_EQ(a.at<cv::Vec3b>(2, 4)[2], rgb.data[at + 0]);
  const auto bgr = image("bgr8", 5, 3, 3, 2);
  EXPECT_EQ(jig::ros1::image_to_bgr(bgr.view).at<cv::Vec3b>(2, 4)[0], bgr.data[at]);
  const auto mono = image("mono8", 5, 3, 1);
  const cv::Mat g = jig::ros1::image_to_bgr(mono.view);
  EXPECT_EQ(g.at<cv::Vec3b>(1, 2)[1], mono.data[5 + 2]);
}

TEST(RosImage, BadEncodingAndShortDataAreNamed) {
  try {
    jig::ros1::image_to_bgr(image("16UC1", 4, 4, 2).view);
    FAIL();
  } catch (const jig::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("\"16UC1\""), std::string::npos) << e.what();
  }
  auto short_image = image("bgr8", 4, 4, 3);
  short_image.view.size = 10;
  try {
    jig::ros1::image_to_bgr(short_image.view);
    FAIL();
  } catch (const jig::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("10 bytes"), std::string::npos) << e.what();
  }
}

}  // namespace
