jig_test(draw_tests SOURCES test_draw.cpp test_layout.cpp LIBS jig::draw jig::draw_png jig::geometry opencv_core jig::opencv_io)
target_compile_definitions(draw_tests PRIVATE JIG_DRAW_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
