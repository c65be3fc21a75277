// The node's plan request and vision chain without ROS: a solved plan passes
// the independent checker, every bad input comes back as one line naming it
// (never a throw), and the demo image gives the scene's bodies.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "jig/core/error.hpp"
#include "jig/geometry/check.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/ros/service.hpp"
#include "jig/vision/image_io.hpp"

namespace {

namespace fs = std::filesystem;
using jig::ros1::PlanStatus;

const fs::path kData = JIG_DATASETS;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

jig::ros1::PlanOutcome request(const std::string& scene_json, double limit = 60) {
  return jig::ros1::plan_request({scene_json, std::nullopt, limit});
}

TEST(RosPlanRequest, DemoSceneSolvedAndTheFileItGivesPassesTheChecker) {
  const std::string text = slurp(kData / "demo" / "scene.json");
  const auto out = request(text);
  ASSERT_EQ(out.status, PlanStatus::solved) << out.message;
  EXPECT_EQ(std::string(jig::ros1::to_string(out.status)), "solved");
  EXPECT_EQ(out.message.rfind("solved: ", 0), 0u) << out.message;
  // The text as another reader sees it: parsed back, then the independent checker.
  const jig::Plan back = jig::parse_plan(out.plan_json, "plan_json");
  const auto report = jig::check_plan(jig::read_scene(kData / "demo" / "scene.json"), back);
  EXPECT_TRUE(report.valid()) << (report.violations.empty() ? "" : report.violations[0].message);
  EXPECT_EQ(nlohmann::json::parse(out.plan_json)["format"], "jig-plan/1");
}

TEST(RosPlanRequest, BadInputsAreOneLineNamingThem) {
  const nlohmann::json demo = nlohmann::json::parse(slurp(kData / "demo" / "scene.json"));
  struct Case {
    std::string what, text, expect;
  };
  nlohmann::json no_objects = demo;
  no_objects.erase("objects");
  nlohmann::json crossing = demo;
  crossing["objects"][0]["polygon"] = {{0, 0}, {10, 10}, {10, 0}, {0, 10}};
  const std::vector<Case> cases{
      {"not JSON", "{\"format\": ", "scene_json"},
      {"empty", "", "scene_json"},
      {"missing field", no_objects.dump(), "objects"},
      {"self-intersecting", crossing.dump(), "\"cap\""},
  };
  for (const Case& c : cases) {
    const auto out = request(c.text);
    EXPECT_EQ(out.status, PlanStatus::error) << c.what;
    EXPECT_TRUE(out.plan_json.empty()) << c.what;
    EXPECT_FALSE(out.plan) << c.what;
    EXPECT_NE(out.message.find(c.expect), std::string::npos) << c.what << ": " << out.message;
    EXPECT_EQ(out.message.find('\n'), std::string::npos) << c.what << ": " << out.message;
  }
  const auto zero = request(demo.dump(), 0);
  EXPECT_EQ(zero.status, PlanStatus::error);
  EXPECT_NE(zero.message.find("time_limit"), std::string::npos) << zero.message;
}

TEST(RosPlanRequest, InfeasibleSaysWhyAndStillGivesThePlanFile) {
  nlohmann::json demo = nlohmann::json::parse(slurp(kData / "demo" / "scene.json"));
  demo["gripper"]["max_opening"] = 1.0;  // no object is thinner than the fingers can open
  const auto out = request(demo.dump());
  ASSERT_EQ(out.status, PlanStatus::infeasible) << out.message;
  EXPECT_EQ(out.message.rfind("infeasible: ", 0), 0u) << out.message;
  const auto j = nlohmann::json::parse(out.plan_json);
  EXPECT_EQ(j["status"], "infeasible");
  EXPECT_TRUE(j.contains("reason"));
}

TEST(RosPlanRequest, ArmFileErrorsNameTheSource) {
  try {
    jig::ros1::parse_arm("{\"format\": \"jig-arm/1\"}", "arm_json");
    FAIL();
  } catch (const jig::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("arm_json"), std::string::npos) << e.what();
  }
}

// The background model and calibration are learnt/fitted here as `jig bg learn`
// and `jig calib fit` would, into the test's folder.
struct DemoVision {
  fs::path dir = fs::path(JIG_TEST_TMP) / "ros_vision";
  DemoVision() {
    fs::create_directories(dir);
    const auto model = jig::vision::BackgroundModel::learn(
        {jig::vision::read_image(kData / "demo" / "background1.jpg"),
         jig::vision::read_image(kData / "demo" / "background2.jpg")},
        {});
    model.save(dir / "bg.yml");
    jig::calib::save(dir / "calib.json",
                     jig::calib::Calibration::fit(jig::calib::read_point_pairs(kData / "demo" / "points.json")));
  }
};

TEST(RosSceneFromImage, DemoImageGivesSupportAAndBNearTheTruth) {
  DemoVision v;
  const jig::ros1::SceneFromImage chain(v.dir / "bg.yml", v.dir / "calib.json", kData / "demo" / "goal.json");
  const jig::Scene scene = chain(jig::vision::read_image(kData / "demo" / "image.jpg"), "image");
  ASSERT_EQ(scene.fixed.size(), 1u);
  ASSERT_EQ(scene.objects.size(), 2u);
  EXPECT_EQ(scene.fixed[0].id, "support");
  EXPECT_EQ(scene.goal.a, "a");
  EXPECT_EQ(scene.goal.b, "b");
  // Areas against the rendered truth (the demo's scene.json: bar 140 x 12, cap 12 x 35 mm).
  const auto area = [](const std::vector<jig::Vec2d>& p) {
    double s = 0;
    for (std::size_t i = 0; i < p.size(); ++i) s += p[i].cross(p[(i + 1) % p.size()]);
    return s / 2;
  };
  EXPECT_NEAR(area(scene.fixed[0].polygon), 140.0 * 12.0, 0.02 * 140 * 12);
  EXPECT_NEAR(area(scene.find("a")->polygon), 12.0 * 35.0, 0.03 * 12 * 35);
}

TEST(RosSceneFromImage, MissingFileAndWrongImageSizeAreNamed) {
  DemoVision v;
  try {
    jig::ros1::SceneFromImage(v.dir / "nope.yml", v.dir / "calib.json", kData / "demo" / "goal.json");
    FAIL();
  } catch (const jig::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.yml"), std::string::npos) << e.what();
  }
  const jig::ros1::SceneFromImage chain(v.dir / "bg.yml", v.dir / "calib.json", kData / "demo" / "goal.json");
  try {
    chain(cv::Mat(40, 60, CV_8UC3, cv::Scalar(0, 0, 0)), "image 60x40 bgr8");
    FAIL();
  } catch (const jig::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("image 60x40 bgr8"), std::string::npos) << e.what();
  }
}

}  // namespace
