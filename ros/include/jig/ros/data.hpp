#pragma once
// ROS messages as plain data, between the jig side of ros/ (C++20) and the
// ROS side (C++17): ROS 1's generated message headers do not compile as C++20
// (they use std::allocator<void>::rebind, removed in C++20), so the node and
// ros/src/messages.cpp, which include them, are C++17 and see jig only through
// this header and bridge.hpp (std types only; valid C++17 and C++20).
//
// Units and frame: metres (REP 103: jig's millimetres * kMetresPerMm), in the
// frame "table" (jig's table frame: x, y on the table, z up, angles CCW).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace jig::ros1 {

inline constexpr double kMetresPerMm = 1e-3;                // [m/mm]
inline constexpr const char* kTableFrame = "table";
inline constexpr const char* kGripperJoint = "gripper";     // the finger opening, a prismatic joint [m]

struct Point3 {
  double x = 0, y = 0, z = 0;  // [m]
};

struct Rgba {
  float r = 0, g = 0, b = 0, a = 1;
};

// One visualization_msgs/Marker in the frame "table" (its pose: `position`,
// identity orientation). Type and action codes are visualization_msgs::Marker's
// (messages.cpp static_asserts them).
struct MarkerData {
  enum Type : std::int32_t { arrow = 0, line_strip = 4, sphere_list = 7, text_view_facing = 9 };
  enum Action : std::int32_t { add = 0, delete_all = 3 };
  std::string ns;
  std::int32_t id = 0;
  std::int32_t type = line_strip;
  std::int32_t action = add;
  Point3 position;              // [m]
  Point3 scale;                 // [m] line width (x), arrow shaft/head, sphere diameter, text height (z)
  Rgba color;
  std::vector<Point3> points;   // [m]
  std::string text;
};

// trajectory_msgs/JointTrajectory without the header.
struct TrajectoryPointData {
  std::vector<double> positions;  // [rad] per arm joint, then the gripper opening [m]
  double time_from_start_s = 0;   // [s]
};
struct TrajectoryData {
  std::vector<std::string> joint_names;
  std::vector<TrajectoryPointData> points;
};

// A sensor_msgs/Image's fields (the bytes stay the message's).
struct ImageView {
  std::string encoding;
  std::uint32_t width = 0, height = 0, step = 0;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;  // bytes at data
};

}  // namespace jig::ros1
