jig_test(draw_tests SOURCES test_draw.cpp LIBS jig::draw jig::draw_png opencv_core opencv_imgcodecs)
