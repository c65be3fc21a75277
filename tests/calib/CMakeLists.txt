jig_test(test_calib SOURCES test_calib.cpp LIBS jig::calib jig::geometry jig::core opencv_core opencv_imgproc opencv_calib3d opencv_imgcodecs fmt::fmt)
