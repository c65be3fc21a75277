# `jig demo` end to end (the binary, into a temporary folder), and the
# consistency of the shipped demo set (datasets/demo) with its scene.
if(TARGET jig AND TARGET jig::vision AND TARGET jig::calib)
  jig_test(app_demo_tests SOURCES test_demo.cpp test_label_camera.cpp
    LIBS jig::vision jig::calib jig::grasp jig::geometry jig::corpus jig::draw opencv_core jig::opencv_io fmt::fmt nlohmann_json::nlohmann_json)
  target_include_directories(app_demo_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/common ${PROJECT_SOURCE_DIR}/vision/tools)
  target_compile_definitions(app_demo_tests PRIVATE JIG_BINARY="$<TARGET_FILE:jig>")
  add_dependencies(app_demo_tests jig)
endif()

# The write contract of cli.md for every writing command, and `plan --arm`
# judged by `exec --dry-run` (the binary as a child process).
if(TARGET jig)
  jig_test(app_write_tests SOURCES test_writes.cpp test_limits.cpp test_plan_arm.cpp test_calib_arm.cpp LIBS nlohmann_json::nlohmann_json)
  target_include_directories(app_write_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
  target_compile_definitions(app_write_tests PRIVATE JIG_BINARY="$<TARGET_FILE:jig>")
  add_dependencies(app_write_tests jig)
endif()

# The bad-input corpus (issue 14): the binary on generated bad inputs, against cli.md's error contract.
if(TARGET jig)
  jig_test(app_bad_inputs_tests SOURCES test_bad_inputs.cpp
    LIBS opencv_core jig::opencv_io fmt::fmt nlohmann_json::nlohmann_json)
  target_compile_definitions(app_bad_inputs_tests PRIVATE JIG_BINARY="$<TARGET_FILE:jig>")
  add_dependencies(app_bad_inputs_tests jig)
endif()

# The command line as a user meets it: suggestions, help, version, `-` as
# stdin/stdout, every --json, progress and colour on a pty, completion, man,
# convert and plan --geojson (the binary as a child process).
if(TARGET jig)
  jig_test(app_cli_tests SOURCES test_cli.cpp LIBS nlohmann_json::nlohmann_json)
  target_include_directories(app_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
  target_compile_definitions(app_cli_tests PRIVATE JIG_BINARY="$<TARGET_FILE:jig>" JIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CMAKE_COMMAND="${CMAKE_COMMAND}")
  add_dependencies(app_cli_tests jig)
endif()

# libFuzzer target of `jig convert`'s polygon readers (-DJIG_FUZZ=ON, scripts/fuzz):
# app/polygon_io.cpp instrumented, on core's (tests/core).
if(JIG_FUZZ)
  jig_fuzz(fuzz_polygons SOURCES fuzz/polygons_fuzz.cpp ${PROJECT_SOURCE_DIR}/app/polygon_io.cpp
    INCLUDES ${PROJECT_SOURCE_DIR}/app ${PROJECT_SOURCE_DIR}/tests/core/fuzz
    LIBS jig_fuzz_core fmt::fmt nlohmann_json::nlohmann_json Boost::boost)
endif()

# `jig convert`'s polygon readers in-process (app/polygon_io.cpp compiled in).
jig_test(app_polygon_io_tests SOURCES test_polygon_io.cpp ${PROJECT_SOURCE_DIR}/app/polygon_io.cpp
  LIBS jig::core fmt::fmt nlohmann_json::nlohmann_json Boost::boost)
target_include_directories(app_polygon_io_tests PRIVATE ${PROJECT_SOURCE_DIR}/app)
