# jig::draw: one description of a picture (draw::Canvas), its SVG, and the
# picture of a plan. jig::draw_png: the same canvas rasterised to PNG with
# OpenCV, a separate target so that SVG-only users (jig::arm) link no OpenCV.
# No CGAL in either.
add_library(jig_draw src/canvas.cpp src/plan_figure.cpp)
add_library(jig::draw ALIAS jig_draw)
jig_target(jig_draw)
target_include_directories(jig_draw PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(jig_draw PUBLIC jig::core PRIVATE fmt::fmt)

add_library(jig_draw_png src/png.cpp)
add_library(jig::draw_png ALIAS jig_draw_png)
jig_target(jig_draw_png)
target_include_directories(jig_draw_png PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(jig_draw_png PUBLIC jig::draw PRIVATE opencv_core opencv_imgproc jig::opencv_io fmt::fmt)
