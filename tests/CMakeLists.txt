# One GoogleTest binary per module: tests/<module>/.
include(GoogleTest)

# jig_test(<name> SOURCES ... LIBS ...): a GoogleTest binary registered with ctest.
function(jig_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  jig_target(${name})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    JIG_SHARED_DATASETS="${JIG_SHARED_DATASETS}" JIG_DATASETS="${JIG_DATASETS}"
    JIG_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

foreach(module ${JIG_MODULES} app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
# The planner (part of jig::grasp) has its own suite.
if("grasp" IN_LIST JIG_MODULES)
  add_subdirectory(planner)
endif()

# The benchmark runner (`jig bench`) and its tests.
if("grasp" IN_LIST JIG_MODULES AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# ros/ (jig::ros), only when ROS 1 was found (cmake/JigRos.cmake).
if(TARGET jig::ros)
  add_subdirectory(ros)
endif()

# The CI gate on skipped tests (scripts/check-skips, run by .ci/run) on made-up reports.
add_test(NAME CheckSkips.SelfTest COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/check-skips --self-test)
