#pragma once
// What the jig_ros node does, without ROS: a plan request (scene text in, plan
// out, by the planner of `jig plan`) and the vision chain of `jig scene`
// (camera image -> jig-scene/1). The node only moves these through topics and
// the service, so they are tested without a roscore (tests/ros/).
#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <vector>

#include "jig/arm/config.hpp"
#include "jig/calib/calibration.hpp"
#include "jig/core/plan.hpp"
#include "jig/core/scene.hpp"
#include "jig/vision/background.hpp"
#include "jig/vision/detect.hpp"
#include "jig/vision/goal.hpp"

namespace jig::ros1 {

struct PlanRequest {
  std::string scene_json;              // the whole jig-scene/1 text
  std::optional<arm::ArmConfig> arm;   // as `jig plan --arm`: only moves this arm can execute
  double time_limit_s = 60;            // [s] > 0, finite
};

enum class PlanStatus { solved, infeasible, error };
const char* to_string(PlanStatus s);  // "solved", "infeasible", "error"

struct PlanOutcome {
  PlanStatus status = PlanStatus::error;
  std::string message;                 // one line: "solved: 2 moves, ..." / the reason / the input error
  std::optional<Scene> scene;          // once parsed
  std::optional<Plan> plan;            // unless status is error
  std::string plan_json;               // jig-plan/1 text, as `jig plan` writes it (empty on error)
  std::vector<std::string> warnings;   // unknown scene fields
};

// Parses the scene (jig::parse_scene, named `source` in messages) and plans it
// with jig::grasp::plan_assembly and the options of `jig plan` (its defaults;
// with an arm, the arm rule of `jig plan --arm`). Never throws for bad input:
// an InputError (or anything else thrown) becomes status error with its message.
PlanOutcome plan_request(const PlanRequest& request, const std::string& source = "scene_json");

// Reads an arm file's text (jig-arm/1); throws InputError naming `source` and the field.
arm::ArmConfig parse_arm(const std::string& text, const std::string& source);

// The vision chain of `jig scene IMAGE --background BG --calib CALIB --goal GOAL.json`
// with its default detection parameters.
class SceneFromImage {
 public:
  // Loads the three files; throws InputError naming the file.
  SceneFromImage(const std::filesystem::path& background, const std::filesystem::path& calib,
                 const std::filesystem::path& goal);
  // image: 8-bit BGR. Throws InputError (naming `what`): detection failed, a
  // goal point picks no object, inconsistent point pairs, an image of another
  // size than the background model.
  Scene operator()(const cv::Mat& bgr, const std::string& what) const;

 private:
  vision::BackgroundModel model_;
  calib::Calibration calib_;
  vision::GoalSpec goal_;
  std::string goal_source_;
  vision::DetectParams params_;
};

}  // namespace jig::ros1
