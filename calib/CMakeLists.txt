# jig::calib: image pixel <-> table mm mappings (homography, bilinear), optional lens distortion,
# calibration from a printed chessboard or ChArUco board (opencv_aruco: libopencv-contrib-dev).
file(GLOB JIG_CALIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(jig_calib ${JIG_CALIB_SOURCES})
add_library(jig::calib ALIAS jig_calib)
jig_target(jig_calib)
target_include_directories(jig_calib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(jig_calib PUBLIC jig::core PRIVATE opencv_core opencv_calib3d opencv_imgproc jig::opencv_io opencv_aruco fmt::fmt nlohmann_json::nlohmann_json)
