jig_bench(bench_vision SOURCES bench_vision.cpp LIBS jig::vision jig::calib jig::corpus opencv_core opencv_imgproc opencv_video fmt::fmt)
target_include_directories(bench_vision PRIVATE ${PROJECT_SOURCE_DIR}/vision/tools)
