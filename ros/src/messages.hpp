#pragma once
// The node's message data (jig/ros/data.hpp) as ROS 1 messages, and back for
// images. C++17: ROS 1's message headers do not compile as C++20 (data.hpp).
#include <sensor_msgs/Image.h>
#include <trajectory_msgs/JointTrajectory.h>
#include <visualization_msgs/MarkerArray.h>

#include <vector>

#include "jig/ros/data.hpp"

namespace jig::ros1 {

// Every marker with header (frame "table", `stamp`), identity orientation.
visualization_msgs::MarkerArray to_message(const std::vector<MarkerData>& markers, const ::ros::Time& stamp);
trajectory_msgs::JointTrajectory to_message(const TrajectoryData& trajectory, const ::ros::Time& stamp);
// A view of the image's fields and bytes (valid while `image` lives).
ImageView view(const sensor_msgs::Image& image);

}  // namespace jig::ros1
