// jig_ros: the ROS 1 node (README "ROS"). Names below are private (~ = /jig_ros/
// with the default node name). Lengths in messages are metres, in the frame
// "table" (jig's table frame); the JSON strings carry jig's own files (mm).
//
//   service ~plan (jig_ros/Plan, ros/srv/Plan.srv): a jig-scene/1 text in, the
//     jig-plan/1 text `jig plan` would write out (the same planner call). A bad
//     scene or arm file is answered with status "error" and one line, never a
//     crash. Each request publishes (latched) ~scene_markers, ~plan_markers,
//     ~trajectory (with an arm) and ~plan_json, all stamped with the response's
//     `stamp`.
//   ~scene_markers, ~plan_markers (visualization_msgs/MarkerArray): jig::ros1::scene_markers, plan_markers.
//   ~trajectory (trajectory_msgs/JointTrajectory): the arm's joints [rad] and the gripper opening [m].
//   ~plan_json (std_msgs/String): the jig-plan/1 text of the last plan.
//   ~image (sensor_msgs/Image in, bgr8/rgb8/mono8): the vision chain of `jig scene`
//     (parameters ~background, ~calib, ~goal: file paths), then ~scene (std_msgs/String,
//     the jig-scene/1 text) and its ~scene_markers; with ~plan_images true, planned as a request.
//   ~status (std_msgs/String): one JSON object per request or image:
//     {"source": "service"|"image", "status": "solved"|"infeasible"|"error"|"scene", "message": "..."}.
//
// Parameters: ~arm (jig-arm/1 path; default none, as `jig plan` without --arm),
// ~time_limit [s] (60), ~background, ~calib, ~goal (all three or none),
// ~plan_images (false). A bad parameter ends the node at start with one line and exit 2.
//
// C++17, as ROS 1's message headers need (jig/ros/data.hpp); jig is behind
// jig/ros/bridge.hpp. One thread (ros::spin): a plan request and an image are handled one after the
// other, so the planner never runs twice at once and the publishers need no lock.
#include <ros/ros.h>
#include <std_msgs/String.h>

#include <cstdio>
#include <exception>
#include <memory>
#include <stdexcept>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "jig/ros/bridge.hpp"
#include "jig_ros/Plan.h"
#include "messages.hpp"

namespace {

namespace jr = jig::ros1;

class Node {
 public:
  Node() : pnh_("~") {
    std::string arm_path, background, calib, goal;
    double time_limit_s = 60;
    pnh_.param<std::string>("arm", arm_path, "");
    pnh_.param<double>("time_limit", time_limit_s, 60.0);
    pnh_.param<std::string>("background", background, "");
    pnh_.param<std::string>("calib", calib, "");
    pnh_.param<std::string>("goal", goal, "");
    pnh_.param<bool>("plan_images", plan_images_, false);
    planner_ = std::make_unique<jr::Planner>(arm_path, time_limit_s);
    const int vision_params = !background.empty() + !calib.empty() + !goal.empty();
    if (vision_params != 0 && vision_params != 3)
      throw std::invalid_argument("~background, ~calib and ~goal go together (the vision chain needs all three)");
    if (vision_params == 3) vision_ = std::make_unique<jr::Vision>(background, calib, goal);

    constexpr bool kLatch = true;  // late subscribers (rviz, a test) get the last message
    scene_markers_ = pnh_.advertise<visualization_msgs::MarkerArray>("scene_markers", 1, kLatch);
    plan_markers_ = pnh_.advertise<visualization_msgs::MarkerArray>("plan_markers", 1, kLatch);
    trajectory_ = pnh_.advertise<trajectory_msgs::JointTrajectory>("trajectory", 1, kLatch);
    plan_json_ = pnh_.advertise<std_msgs::String>("plan_json", 1, kLatch);
    scene_json_ = pnh_.advertise<std_msgs::String>("scene", 1, kLatch);
    status_ = pnh_.advertise<std_msgs::String>("status", 10, kLatch);
    service_ = pnh_.advertiseService("plan", &Node::on_plan, this);
    if (vision_) image_ = pnh_.subscribe("image", 1, &Node::on_image, this);
    ROS_INFO("jig_ros: service %s ready (arm: %s; images: %s)", service_.getService().c_str(),
             planner_->has_arm() ? arm_path.c_str() : "none",
             vision_ ? image_.getTopic().c_str() : "off (no ~background/~calib/~goal)");
  }

 private:
  // Publishes what a plan gave, every message stamped `stamp`.
  void publish(const jr::PlanResult& r, const ::ros::Time& stamp) {
    for (const auto& w : r.warnings) ROS_WARN("jig_ros: %s", w.c_str());
    if (r.has_scene) scene_markers_.publish(jr::to_message(r.scene_markers, stamp));
    if (r.has_plan) {
      plan_markers_.publish(jr::to_message(r.plan_markers, stamp));
      std_msgs::String s;
      s.data = r.plan_json;
      plan_json_.publish(s);
    }
    if (r.trajectory) trajectory_.publish(jr::to_message(*r.trajectory, stamp));
  }

  void status(const std::string& source, const std::string& what, const std::string& message) {
    std_msgs::String s;
    s.data = nlohmann::json{{"source", source}, {"status", what}, {"message", message}}.dump();
    status_.publish(s);
  }

  bool on_plan(jig_ros::Plan::Request& req, jig_ros::Plan::Response& res) {
    const ::ros::Time stamp = ::ros::Time::now();
    const jr::PlanResult r = planner_->plan(req.scene_json, req.arm_json, req.time_limit);
    publish(r, stamp);
    res.stamp = stamp;
    res.success = r.status == "solved";
    res.status = r.status;
    res.message = r.message;
    res.plan_json = r.plan_json;
    if (r.status == "error") ROS_ERROR("jig_ros: plan request: %s", r.message.c_str());
    else ROS_INFO("jig_ros: plan request: %s", r.message.c_str());
    status("service", r.status, r.message);
    return true;  // the call itself succeeded; `status` says how the planning went
  }

  void on_image(const sensor_msgs::ImageConstPtr& msg) {
    const ::ros::Time stamp = ::ros::Time::now();
    const jr::ImageResult r = vision_->scene(jr::view(*msg));
    if (!r.ok) {
      ROS_ERROR("jig_ros: %s", r.message.c_str());
      status("image", "error", r.message);
      return;
    }
    std_msgs::String s;
    s.data = r.scene_json;
    scene_json_.publish(s);
    scene_markers_.publish(jr::to_message(r.scene_markers, stamp));
    ROS_INFO("jig_ros: %s", r.message.c_str());
    status("image", "scene", r.message);
    if (!plan_images_) return;
    const jr::PlanResult p = planner_->plan(r.scene_json, "", 0);
    publish(p, stamp);
    ROS_INFO("jig_ros: the image's scene: %s", p.message.c_str());
    status("image", p.status, p.message);
  }

  ::ros::NodeHandle pnh_;
  bool plan_images_ = false;
  std::unique_ptr<jr::Planner> planner_;
  std::unique_ptr<jr::Vision> vision_;
  ::ros::Publisher scene_markers_, plan_markers_, trajectory_, plan_json_, scene_json_, status_;
  ::ros::ServiceServer service_;
  ::ros::Subscriber image_;
};

}  // namespace

int main(int argc, char** argv) {
  ::ros::init(argc, argv, "jig_ros");
  try {
    Node node;
    ::ros::spin();
  } catch (const std::exception& e) {
    // A bad parameter or file at start (jig's InputError names it): one line, exit 2. Not
    // ROS_FATAL: the node's last NodeHandle is gone by now, and with it ROS's logging.
    std::fprintf(stderr, "jig_ros: %s\n", e.what());
    return 2;
  }
  return 0;
}
