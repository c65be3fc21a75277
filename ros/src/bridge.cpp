#include "jig/ros/bridge.hpp"

#include <fmt/core.h>

#include <cmath>
#include <exception>

#include "jig/core/error.hpp"
#include "jig/ros/convert.hpp"
#include "jig/ros/service.hpp"

namespace jig::ros1 {

struct Planner::Impl {
  std::optional<arm::ArmConfig> arm;
  double time_limit_s = 60;
};

Planner::Planner(const std::string& arm_path, double time_limit_s) : impl_(std::make_unique<Impl>()) {
  if (!(time_limit_s > 0) || !std::isfinite(time_limit_s))
    throw InputError(fmt::format("~time_limit must be a finite number of seconds > 0 (got {})", time_limit_s));
  impl_->time_limit_s = time_limit_s;
  if (!arm_path.empty()) impl_->arm = arm::read_arm_config(arm_path);
}

Planner::~Planner() = default;

bool Planner::has_arm() const { return impl_->arm.has_value(); }

PlanResult Planner::plan(const std::string& scene_json, const std::string& arm_json, double time_limit_s) const {
  PlanResult r;
  PlanRequest request;
  request.scene_json = scene_json;
  request.time_limit_s = time_limit_s == 0 ? impl_->time_limit_s : time_limit_s;
  request.arm = impl_->arm;
  try {
    if (!arm_json.empty()) request.arm = parse_arm(arm_json, "arm_json");
  } catch (const std::exception& e) {
    r.status = to_string(PlanStatus::error);
    r.message = e.what();
    return r;
  }
  const PlanOutcome out = plan_request(request, "scene_json");
  r.status = to_string(out.status);
  r.message = out.message;
  r.plan_json = out.plan_json;
  r.warnings = out.warnings;
  try {
    if (out.scene) {
      r.scene_markers = scene_markers(*out.scene);
      r.has_scene = true;
    }
    if (out.plan) {
      r.plan_markers = plan_markers(*out.scene, *out.plan);
      r.has_plan = true;
      if (out.plan->solved && request.arm) {
        TrajectoryResult t = joint_trajectory(*out.plan, *request.arm);
        if (t.trajectory) r.trajectory = std::move(t.trajectory);
        else r.message += "; no trajectory: " + t.error;
      } else if (out.plan->solved) {
        r.message += "; no arm (~arm or arm_json): no trajectory";
      }
    }
  } catch (const std::exception& e) {
    r.message += fmt::format("; no markers: {}", e.what());
  }
  return r;
}

struct Vision::Impl {
  SceneFromImage chain;
};

Vision::Vision(const std::string& background, const std::string& calib, const std::string& goal)
    : impl_(std::make_unique<Impl>(Impl{SceneFromImage(background, calib, goal)})) {}

Vision::~Vision() = default;

ImageResult Vision::scene(const ImageView& image) const {
  ImageResult r;
  const std::string what = fmt::format("image {}x{} {}", image.width, image.height, image.encoding);
  cv::Mat bgr;
  try {
    bgr = image_to_bgr(image);
  } catch (const std::exception& e) {
    r.message = fmt::format("{}: {}", what, e.what());
    return r;
  }
  try {
    const Scene scene = impl_->chain(bgr, what);  // its messages name the image
    r.scene_json = scene_to_json(scene);
    r.scene_markers = scene_markers(scene);
    r.message = fmt::format("{}: {} fixed, {} objects", what, scene.fixed.size(), scene.objects.size());
    r.ok = true;
  } catch (const std::exception& e) {
    r.message = e.what();
    r.ok = false;
  }
  return r;
}

}  // namespace jig::ros1
