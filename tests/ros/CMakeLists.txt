# Tests of ros/ without a roscore: jig::ros (markers, the joint trajectory, images, plan requests,
# the vision chain; C++20) and the node's message conversion (C++17, as ROS 1's headers need).
# The node itself, with a real roscore, is scripts/ros-test (CI runs it).
jig_test(ros_tests SOURCES test_convert.cpp test_service.cpp
  LIBS jig::ros jig::arm jig::calib jig::vision jig::core jig::geometry nlohmann_json::nlohmann_json fmt::fmt
       opencv_core jig::opencv_io)
target_include_directories(ros_tests PRIVATE ${PROJECT_SOURCE_DIR}/ros/include)

add_executable(ros_msgs_tests test_messages.cpp ${PROJECT_SOURCE_DIR}/ros/src/messages.cpp)
set_target_properties(ros_msgs_tests PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(ros_msgs_tests PRIVATE -Wall -Wextra -Wpedantic $<$<BOOL:${JIG_WERROR}>:-Werror>)
target_include_directories(ros_msgs_tests PRIVATE ${PROJECT_SOURCE_DIR}/ros/include ${PROJECT_SOURCE_DIR}/ros/src)
target_link_libraries(ros_msgs_tests PRIVATE jig_ros_deps GTest::gtest GTest::gtest_main)
gtest_discover_tests(ros_msgs_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
