#pragma once
// What the jig_ros node asks of jig, in std types only (data.hpp says why):
// plan requests (the planner of `jig plan`) and the vision chain of `jig scene`,
// each result with its markers and trajectory as data. Valid C++17 and C++20.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "jig/ros/data.hpp"

namespace jig::ros1 {

struct PlanResult {
  std::string status;    // "solved", "infeasible" or "error" (bad scene or arm file)
  std::string message;   // one line
  std::string plan_json; // the jig-plan/1 text (empty on error)
  std::vector<std::string> warnings;           // unknown scene fields
  bool has_scene = false;                      // the scene parsed: scene_markers are its
  std::vector<MarkerData> scene_markers;
  bool has_plan = false;                       // planned (solved or infeasible): plan_markers are its
  std::vector<MarkerData> plan_markers;
  std::optional<TrajectoryData> trajectory;    // solved, with an arm
};

class Planner {
 public:
  // arm_path: a jig-arm/1 file (as `jig plan --arm`), empty for none; time_limit_s > 0.
  // Throws std::runtime_error (a jig::InputError) naming the file or value.
  Planner(const std::string& arm_path, double time_limit_s);
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;
  // arm_json: a jig-arm/1 text that replaces the node's arm for this request
  // (empty: the node's); time_limit_s 0: the node's. Never throws: a bad input
  // is status "error" with its message.
  PlanResult plan(const std::string& scene_json, const std::string& arm_json, double time_limit_s) const;
  bool has_arm() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct ImageResult {
  bool ok = false;
  std::string message;     // ok: "image 1280x800 rgb8: 1 fixed, 2 objects"; else the error, one line
  std::string scene_json;  // jig-scene/1 text
  std::vector<MarkerData> scene_markers;
};

class Vision {
 public:
  // The files of `jig scene --background BG --calib CALIB --goal GOAL.json`; throws
  // std::runtime_error (a jig::InputError) naming the file.
  Vision(const std::string& background, const std::string& calib, const std::string& goal);
  ~Vision();
  Vision(const Vision&) = delete;
  Vision& operator=(const Vision&) = delete;
  // Never throws: a bad image (encoding, size) or a goal point on no object is ok = false.
  ImageResult scene(const ImageView& image) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace jig::ros1
