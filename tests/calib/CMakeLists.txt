jig_test(test_calib SOURCES test_calib.cpp LIBS jig::calib jig::geometry jig::core opencv_core opencv_imgproc opencv_calib3d jig::opencv_io fmt::fmt)
# Calibration from a printed chessboard, on boards rendered through a known camera (board_render.hpp).
jig_test(test_board SOURCES test_board.cpp LIBS jig::calib jig::core opencv_core opencv_imgproc jig::opencv_io fmt::fmt nlohmann_json::nlohmann_json)
if(TARGET jig)
  target_compile_definitions(test_board PRIVATE JIG_EXE="$<TARGET_FILE:jig>")
endif()
# `jig calib pick`: the click logic, and the HighGUI window under Xvfb + xdotool.
jig_test(test_pick SOURCES test_pick.cpp LIBS jig::vision jig::calib jig::core fmt::fmt)
if(TARGET jig)
  target_compile_definitions(test_pick PRIVATE JIG_EXE="$<TARGET_FILE:jig>")
endif()
