jig_test(test_vision
  SOURCES test_synthetic.cpp test_background.cpp test_real.cpp test_scene.cpp test_render_metrics.cpp test_interactive.cpp
    test_real_table.cpp test_iso_contour.cpp test_detect_steps.cpp
  LIBS jig::vision jig::calib jig::geometry jig::corpus opencv_core opencv_imgproc jig::opencv_io opencv_video fmt::fmt nlohmann_json::nlohmann_json)
target_include_directories(test_vision PRIVATE ${PROJECT_SOURCE_DIR}/vision/tools ${PROJECT_SOURCE_DIR}/vision/src)
# The command-line tests run the `jig` binary (bad input: one line, exit 2); they
# skip when it is not built (no build dependency, so a broken other subcommand
# does not stop these tests from building).
if(TARGET jig)
  target_compile_definitions(test_vision PRIVATE JIG_EXE="$<TARGET_FILE:jig>")
  # `--background -`: the model from stdin gives the same objects as from its file; empty stdin is bad input.
  set(_d ${JIG_DATASETS}/demo)
  add_test(NAME vision_cli_background_stdin COMMAND sh -c
    "$<TARGET_FILE:jig> bg learn ${_d}/background1.jpg ${_d}/background2.jpg -o bgs.yml 2>/dev/null && $<TARGET_FILE:jig> calib fit ${_d}/points.json -o cs.json >/dev/null 2>&1 && $<TARGET_FILE:jig> scene ${_d}/image.jpg --background bgs.yml --calib cs.json --json 2>/dev/null > f.json && $<TARGET_FILE:jig> scene ${_d}/image.jpg --background - --calib cs.json --json < bgs.yml 2>/dev/null > s.json && cmp f.json s.json && grep -q area_mm2 s.json && ! $<TARGET_FILE:jig> scene ${_d}/image.jpg --background - --calib cs.json < /dev/null 2>e.txt && grep -q 'stdin: empty input' e.txt")
  set_tests_properties(vision_cli_background_stdin PROPERTIES WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} TIMEOUT 300)
endif()

# libFuzzer target of the GOAL.json reader (-DJIG_FUZZ=ON, scripts/fuzz): goal.cpp
# (no OpenCV), instrumented, on core's (tests/core).
if(JIG_FUZZ)
  jig_fuzz(fuzz_goal SOURCES fuzz/goal_fuzz.cpp ${PROJECT_SOURCE_DIR}/vision/src/goal.cpp
    INCLUDES ${PROJECT_SOURCE_DIR}/vision/include ${PROJECT_SOURCE_DIR}/tests/core/fuzz
    LIBS jig_fuzz_core fmt::fmt)
endif()

# Frames through cv::VideoCapture (`--camera`), with a video file written by cv::VideoWriter as the source.
jig_test(test_capture SOURCES test_capture.cpp
  LIBS jig::vision jig::core opencv_core opencv_imgproc opencv_videoio fmt::fmt nlohmann_json::nlohmann_json)
if(TARGET jig)
  target_compile_definitions(test_capture PRIVATE JIG_EXE="$<TARGET_FILE:jig>")
endif()
