// ros/src/messages.cpp (C++17, ROS 1 message headers): the node's marker and
// trajectory data become messages field for field, in the frame "table".
#include <gtest/gtest.h>

#include "messages.hpp"

namespace {

using jig::ros1::MarkerData;

TEST(RosMessages, MarkersCarryEveryFieldWithHeaderAndIdentityPose) {
  MarkerData d;
  d.ns = "scene/cap";
  d.id = 7;
  d.type = MarkerData::line_strip;
  d.position = {0.1, 0.2, 0.005};
  d.scale = {0.001, 0.002, 0.003};
  d.color = {0.25f, 0.5f, 0.75f, 1.0f};
  d.points = {{0.094, 0.033, 0}, {0.106, 0.033, 0}};
  d.text = "cap";
  MarkerData clear;
  clear.action = MarkerData::delete_all;
  const ::ros::Time stamp(42, 7);
  const auto a = jig::ros1::to_message({clear, d}, stamp);
  ASSERT_EQ(a.markers.size(), 2u);
  EXPECT_EQ(a.markers[0].action, visualization_msgs::Marker::DELETEALL);
  const auto& m = a.markers[1];
  EXPECT_EQ(m.header.frame_id, "table");
  EXPECT_EQ(m.header.stamp, stamp);
  EXPECT_EQ(m.ns, "scene/cap");
  EXPECT_EQ(m.id, 7);
  EXPECT_EQ(m.type, visualization_msgs::Marker::LINE_STRIP);
  EXPECT_EQ(m.action, visualization_msgs::Marker::ADD);
  EXPECT_EQ(m.pose.position.z, 0.005);
  EXPECT_EQ(m.pose.orientation.w, 1.0);
  EXPECT_EQ(m.pose.orientation.x, 0.0);
  EXPECT_EQ(m.scale.y, 0.002);
  EXPECT_FLOAT_EQ(m.color.b, 0.75f);
  ASSERT_EQ(m.points.size(), 2u);
  EXPECT_EQ(m.points[1].x, 0.106);
  EXPECT_EQ(m.text, "cap");
}

TEST(RosMessages, TrajectoryTimesAndImageView) {
  jig::ros1::TrajectoryData t;
  t.joint_names = {"pan", "gripper"};
  t.points = {{{0.0, 0.03}, 0.0}, {{0.5, 0.02}, 1.25}};
  const auto m = jig::ros1::to_message(t, ::ros::Time(3, 0));
  EXPECT_EQ(m.header.stamp, ::ros::Time(3, 0));
  ASSERT_EQ(m.points.size(), 2u);
  EXPECT_EQ(m.points[1].positions[1], 0.02);
  EXPECT_EQ(m.points[1].time_from_start, ::ros::Duration(1.25));
  EXPECT_EQ(m.joint_names[1], "gripper");
  sensor_msgs::Image im;
  im.encoding = "rgb8";
  im.width = 2;
  im.height = 1;
  im.step = 6;
  im.data = {1, 2, 3, 4, 5, 6};
  const auto v = jig::ros1::view(im);
  EXPECT_EQ(v.encoding, "rgb8");
  EXPECT_EQ(v.data, im.data.data());
  EXPECT_EQ(v.size, 6u);
  EXPECT_EQ(v.step, 6u);
}

}  // namespace
