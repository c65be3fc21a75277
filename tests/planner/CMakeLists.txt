jig_test(planner_tests SOURCES test_planner.cpp LIBS jig::grasp jig::geometry jig::corpus)
target_compile_definitions(planner_tests PRIVATE
  JIG_PLANNER_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data" JIG_GEOMETRY_DATA="${CMAKE_SOURCE_DIR}/tests/geometry/data"
  JIG_REGRESSION_DATA="${CMAKE_SOURCE_DIR}/datasets/regression"
  JIG_BINARY="$<TARGET_FILE:jig>")
add_dependencies(planner_tests jig)
if(TARGET jig::arm)
  jig_test(planner_arm_tests SOURCES test_planner_arm.cpp LIBS jig::arm jig::grasp jig::geometry jig::corpus)
endif()
