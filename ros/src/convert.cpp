#include "jig/ros/convert.hpp"

#include <fmt/core.h>

#include <opencv2/imgproc.hpp>

#include "jig/arm/trajectory.hpp"
#include "jig/core/error.hpp"

namespace jig::ros1 {
namespace {

using Marker = MarkerData;

Rgba rgba(float r, float g, float b, float a = 1.0f) { return {r, g, b, a}; }

Point3 metres(Vec2d p_mm, double z_mm = 0) {
  return {p_mm.x * kMetresPerMm, p_mm.y * kMetresPerMm, z_mm * kMetresPerMm};
}

Marker base_marker(const std::string& ns, int id, int type) {
  Marker m;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = Marker::add;
  return m;
}

Marker delete_all() {
  Marker m = base_marker("", 0, Marker::line_strip);
  m.action = Marker::delete_all;
  return m;
}

// Closed outline of `polygon` [mm] placed by X [mm, rad].
Marker outline(const std::string& ns, int id, const std::vector<Vec2d>& polygon, const Pose2d& X,
               const Rgba& colour) {
  Marker m = base_marker(ns, id, Marker::line_strip);
  m.scale.x = kLineWidthM;
  m.color = colour;
  for (const Vec2d& v : polygon) m.points.push_back(metres(X.apply(v)));
  if (!polygon.empty()) m.points.push_back(metres(X.apply(polygon.front())));
  return m;
}

// The mean of the polygon's vertices [mm] (a label's and the slide arrow's anchor).
Vec2d vertex_mean(const std::vector<Vec2d>& polygon) {
  Vec2d s;
  for (const Vec2d& v : polygon) s = s + v;
  return polygon.empty() ? s : s * (1.0 / static_cast<double>(polygon.size()));
}

Rgba body_colour(const Scene& scene, const std::string& id, bool fixed) {
  if (id == scene.goal.a) return rgba(0.15f, 0.45f, 0.95f);
  if (id == scene.goal.b) return rgba(0.95f, 0.55f, 0.1f);
  if (scene.support && id == *scene.support) return rgba(0.4f, 0.4f, 0.4f);
  return fixed ? rgba(0.55f, 0.55f, 0.55f) : rgba(0.3f, 0.7f, 0.3f);
}

}  // namespace

std::vector<MarkerData> scene_markers(const Scene& scene) {
  std::vector<MarkerData> out;
  out.push_back(delete_all());
  for (const bool fixed : {true, false})
    for (const Body& b : fixed ? scene.fixed : scene.objects) {
      const std::string ns = "scene/" + b.id;
      out.push_back(outline(ns, 0, b.polygon, Pose2d{}, body_colour(scene, b.id, fixed)));
      Marker label = base_marker(ns, 1, Marker::text_view_facing);
      const Vec2d c = vertex_mean(b.polygon);
      label.position = metres(c, 5.0);  // 5 mm above the table, over the outline
      label.scale.z = 0.008;                 // [m] text height
      label.color = rgba(1, 1, 1);
      label.text = b.id;
      out.push_back(std::move(label));
    }
  return out;
}

std::vector<MarkerData> plan_markers(const Scene& scene, const Plan& plan) {
  std::vector<MarkerData> out;
  out.push_back(delete_all());
  if (!plan.solved) return out;
  const auto body = [&](const std::string& id) -> const Body& {
    const Body* b = scene.find(id);
    if (!b) throw InputError(fmt::format("plan moves \"{}\", which is not in the scene", id));
    return *b;
  };
  for (std::size_t i = 0; i < plan.moves.size(); ++i) {
    const Move& m = plan.moves[i];
    const Body& o = body(m.object);
    const std::string ns = fmt::format("plan/{}", i + 1);
    out.push_back(outline(ns, 0, o.polygon, m.pre, rgba(0.9f, 0.9f, 0.2f, 0.6f)));
    out.push_back(outline(ns, 1, o.polygon, m.to, rgba(0.2f, 0.9f, 0.2f)));
    Marker arrow = base_marker(ns, 2, Marker::arrow);
    const Vec2d c = vertex_mean(o.polygon);
    arrow.points = {metres(m.pre.apply(c)), metres(m.to.apply(c))};
    arrow.scale.x = 0.001;  // [m] shaft diameter
    arrow.scale.y = 0.003;  // [m] head diameter
    arrow.scale.z = 0.004;  // [m] head length
    arrow.color = rgba(0.9f, 0.2f, 0.2f);
    out.push_back(std::move(arrow));
    Marker fingers = base_marker(ns, 3, Marker::sphere_list);
    const double d = 2 * scene.gripper.finger_radius * kMetresPerMm;
    fingers.scale.x = fingers.scale.y = fingers.scale.z = d;
    fingers.color = rgba(0.8f, 0.2f, 0.8f, 0.8f);
    for (const Vec2d& f : m.fingers) fingers.points.push_back(metres(f));
    out.push_back(std::move(fingers));
  }
  for (const auto& [id, X] : plan.final_poses) {
    const Body& o = body(id);
    out.push_back(outline("final/" + id, 0, o.polygon, X, rgba(0.2f, 0.9f, 0.9f)));
  }
  return out;
}

TrajectoryResult joint_trajectory(const Plan& plan, const arm::ArmConfig& arm) {
  TrajectoryResult out;
  if (!plan.solved) {
    out.error = "the plan is infeasible: no trajectory";
    return out;
  }
  const arm::TrajectoryResult tr = arm::plan_trajectory(plan, arm);
  if (!tr.trajectory) {
    out.error = tr.error;
    return out;
  }
  TrajectoryData t;
  for (const arm::JointConfig& j : arm.joints) t.joint_names.push_back(j.name);
  t.joint_names.push_back(kGripperJoint);
  double time_s = 0;
  const arm::Waypoint* previous = nullptr;
  for (const arm::Waypoint& w : tr.trajectory->steps) {
    if (previous) time_s += arm::step_duration(arm, previous->goal, w.goal);
    TrajectoryPointData p;
    p.positions.assign(w.q.begin(), w.q.end());
    p.positions.push_back(w.opening * kMetresPerMm);
    p.time_from_start_s = time_s;
    t.points.push_back(std::move(p));
    previous = &w;
  }
  out.trajectory = std::move(t);
  return out;
}

cv::Mat image_to_bgr(const ImageView& image) {
  int channels = 0;
  if (image.encoding == "bgr8" || image.encoding == "rgb8") channels = 3;
  else if (image.encoding == "mono8") channels = 1;
  else
    throw InputError(fmt::format("image encoding \"{}\" is not supported (bgr8, rgb8 or mono8)", image.encoding));
  if (image.width == 0 || image.height == 0) throw InputError("image is empty (0 pixels)");
  const std::size_t row = static_cast<std::size_t>(image.width) * channels;
  if (image.step < row || !image.data || image.size < static_cast<std::size_t>(image.step) * image.height)
    throw InputError(fmt::format("image {}x{} {}: step {} and {} bytes of data do not hold it", image.width,
                                 image.height, image.encoding, image.step, image.size));
  // The message's bytes, row by row (step may pad rows), wrapped without a copy then converted (a copy).
  const cv::Mat view(static_cast<int>(image.height), static_cast<int>(image.width), channels == 3 ? CV_8UC3 : CV_8UC1,
                     const_cast<std::uint8_t*>(image.data), image.step);
  cv::Mat bgr;
  if (image.encoding == "bgr8") bgr = view.clone();
  else if (image.encoding == "rgb8") cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
  else cv::cvtColor(view, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

}  // namespace jig::ros1
