#include "jig/ros/service.hpp"

#include <fmt/core.h>

#include <cmath>
#include <exception>

#include "jig/core/error.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/grasp/planner.hpp"
#include "jig/vision/scene_from_image.hpp"
// The planner's arm rule of `jig plan --arm` (header-only, from app/: the same rule, not a copy).
#include "arm_rule.hpp"

namespace jig::ros1 {

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::solved: return "solved";
    case PlanStatus::infeasible: return "infeasible";
    case PlanStatus::error: return "error";
  }
  return "error";
}

arm::ArmConfig parse_arm(const std::string& text, const std::string& source) {
  return arm::parse_arm_config(text, source);
}

PlanOutcome plan_request(const PlanRequest& request, const std::string& source) {
  PlanOutcome out;
  try {
    if (!(request.time_limit_s > 0) || !std::isfinite(request.time_limit_s))
      throw InputError(fmt::format("time_limit must be a finite number of seconds > 0 (got {})", request.time_limit_s));
    out.scene = parse_scene(request.scene_json, source, &out.warnings);
    // The options of `jig plan` with its defaults (app/cmd_plan.cpp): the same planner call.
    grasp::PlannerOptions po;
    po.time_limit_s = request.time_limit_s;
    if (request.arm) po.arm = app::arm_rule(*request.arm);
    Plan plan = grasp::plan_assembly(*out.scene, po);
    out.plan_json = plan_to_json(plan);
    if (plan.solved) {
      out.status = PlanStatus::solved;
      out.message = fmt::format("solved: {} moves, {} candidates, {} backtracks, {:.1f} ms", plan.moves.size(),
                                plan.stats.candidates, plan.stats.backtracks, plan.stats.time_ms);
    } else {
      out.status = PlanStatus::infeasible;
      out.message = fmt::format("infeasible: {}{}", plan.reason.value_or("?"), plan.detail ? " (" + *plan.detail + ")" : "");
    }
    out.plan = std::move(plan);
  } catch (const std::exception& e) {
    out.status = PlanStatus::error;
    out.message = e.what();
    out.plan.reset();
    out.plan_json.clear();
  } catch (...) {
    out.status = PlanStatus::error;
    out.message = "planning failed with an unknown exception";
    out.plan.reset();
    out.plan_json.clear();
  }
  return out;
}

SceneFromImage::SceneFromImage(const std::filesystem::path& background, const std::filesystem::path& calib,
                               const std::filesystem::path& goal)
    : model_(vision::BackgroundModel::load(background)),
      calib_(calib::load(calib)),
      goal_(vision::read_goal(goal)),
      goal_source_(goal.string()) {}

Scene SceneFromImage::operator()(const cv::Mat& bgr, const std::string& what) const {
  vision::Detection det;
  try {
    det = vision::detect(bgr, model_, &calib_, params_);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", what, e.what()));
  }
  try {
    return vision::build_scene(det, calib_, goal_, goal_source_);
  } catch (const InputError& e) {  // a goal point on no object found: say which image
    throw InputError(fmt::format("{} ({} objects found): {}", what, det.objects.size(), e.what()));
  }
}

}  // namespace jig::ros1
