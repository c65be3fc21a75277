#include "messages.hpp"

namespace jig::ros1 {

static_assert(static_cast<int>(MarkerData::arrow) == static_cast<int>(visualization_msgs::Marker::ARROW));
static_assert(static_cast<int>(MarkerData::line_strip) == static_cast<int>(visualization_msgs::Marker::LINE_STRIP));
static_assert(static_cast<int>(MarkerData::sphere_list) == static_cast<int>(visualization_msgs::Marker::SPHERE_LIST));
static_assert(static_cast<int>(MarkerData::text_view_facing) == static_cast<int>(visualization_msgs::Marker::TEXT_VIEW_FACING));
static_assert(static_cast<int>(MarkerData::add) == static_cast<int>(visualization_msgs::Marker::ADD));
static_assert(static_cast<int>(MarkerData::delete_all) == static_cast<int>(visualization_msgs::Marker::DELETEALL));

namespace {
geometry_msgs::Point point(const Point3& p) {
  geometry_msgs::Point q;
  q.x = p.x;
  q.y = p.y;
  q.z = p.z;
  return q;
}
}  // namespace

visualization_msgs::MarkerArray to_message(const std::vector<MarkerData>& markers, const ::ros::Time& stamp) {
  visualization_msgs::MarkerArray out;
  out.markers.reserve(markers.size());
  for (const MarkerData& d : markers) {
    visualization_msgs::Marker m;
    m.header.frame_id = kTableFrame;
    m.header.stamp = stamp;
    m.ns = d.ns;
    m.id = d.id;
    m.type = d.type;
    m.action = d.action;
    m.pose.position = point(d.position);
    m.pose.orientation.w = 1.0;  // identity: points and position carry the table coordinates
    m.scale.x = d.scale.x;
    m.scale.y = d.scale.y;
    m.scale.z = d.scale.z;
    m.color.r = d.color.r;
    m.color.g = d.color.g;
    m.color.b = d.color.b;
    m.color.a = d.color.a;
    m.points.reserve(d.points.size());
    for (const Point3& p : d.points) m.points.push_back(point(p));
    m.text = d.text;
    out.markers.push_back(std::move(m));
  }
  return out;
}

trajectory_msgs::JointTrajectory to_message(const TrajectoryData& trajectory, const ::ros::Time& stamp) {
  trajectory_msgs::JointTrajectory out;
  out.header.stamp = stamp;
  out.header.frame_id = kTableFrame;
  out.joint_names = trajectory.joint_names;
  for (const TrajectoryPointData& d : trajectory.points) {
    trajectory_msgs::JointTrajectoryPoint p;
    p.positions = d.positions;
    p.time_from_start = ::ros::Duration(d.time_from_start_s);
    out.points.push_back(std::move(p));
  }
  return out;
}

ImageView view(const sensor_msgs::Image& image) {
  ImageView v;
  v.encoding = image.encoding;
  v.width = image.width;
  v.height = image.height;
  v.step = image.step;
  v.data = image.data.data();
  v.size = image.data.size();
  return v;
}

}  // namespace jig::ros1
