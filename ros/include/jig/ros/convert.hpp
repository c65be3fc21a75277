#pragma once
// jig values -> the node's message data (data.hpp: metres, frame "table"), and
// a camera image back. C++20 (jig's headers); the node sees these through bridge.hpp.
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <vector>

#include "jig/arm/config.hpp"
#include "jig/core/plan.hpp"
#include "jig/core/scene.hpp"
#include "jig/ros/data.hpp"

namespace jig::ros1 {

inline constexpr double kLineWidthM = 0.001;  // [m] outline width in rviz

// The scene's bodies at their scene placement: [0] is a DELETEALL (the
// previous scene's markers go); then per body, namespace "scene/<id>", id 0 a
// closed LINE_STRIP (the polygon's vertices in order, the first repeated at the
// end; z = 0) and id 1 a TEXT_VIEW_FACING label (the id) over the vertices' mean.
// Fixed bodies first, then objects, in file order.
std::vector<MarkerData> scene_markers(const Scene& scene);

// The plan's steps: [0] is a DELETEALL; then per move i (1-based), namespace
// "plan/<i>": id 0 the moved object's outline at `pre`, id 1 at `to` (closed
// LINE_STRIPs), id 2 an ARROW from O's reference point (its vertices' mean) at
// `pre` to it at `to` (the slide), id 3 a SPHERE_LIST on the two finger contact
// points at pick (diameter 2 * gripper.finger_radius; the finger centres sit one
// radius further out). Then per object in plan.final_poses, namespace
// "final/<id>", id 0 its outline there. An infeasible plan gives the DELETEALL
// only. Throws InputError naming a moved object the scene does not have.
std::vector<MarkerData> plan_markers(const Scene& scene, const Plan& plan);

// The arm's trajectory for the plan (jig::arm::plan_trajectory: the waypoints
// `jig exec` sends, each solved by the arm's inverse kinematics): joint_names
// the arm's joints (pan, shoulder, elbow, wrist; positions [rad]) then
// kGripperJoint (the finger opening [m]); one point per waypoint, home first
// and last, time_from_start the sum of the nominal step durations at the
// joints' max speeds. None (error says why, as `jig exec` does) when the arm
// cannot execute the plan or the plan is infeasible.
struct TrajectoryResult {
  std::optional<TrajectoryData> trajectory;
  std::string error;
};
TrajectoryResult joint_trajectory(const Plan& plan, const arm::ArmConfig& arm);

// A camera image (encodings bgr8, rgb8, mono8) as an 8-bit BGR image (a copy).
// Throws InputError naming the encoding, or the size when step/data disagree.
cv::Mat image_to_bgr(const ImageView& image);

}  // namespace jig::ros1
