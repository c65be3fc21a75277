# jig::vision: background model, foreground, components, sub-pixel contours,
# polygons in mm, scenes from images, and the synthetic renderer for tests.
file(GLOB JIG_VISION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(jig_vision ${JIG_VISION_SOURCES})
add_library(jig::vision ALIAS jig_vision)
jig_target(jig_vision)
target_include_directories(jig_vision PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# libjpeg (libjpeg62-turbo-dev, OpenCV's own JPEG library): image_io decodes a JPEG's data once
# itself to reject damage that OpenCV accepts with only a printed warning (src/jpeg_check.hpp).
find_package(JPEG REQUIRED)
target_link_libraries(jig_vision PUBLIC jig::calib jig::core jig::geometry opencv_core
  PRIVATE opencv_imgproc jig::opencv_io fmt::fmt nlohmann_json::nlohmann_json JPEG::JPEG)

# Generator of the project's own images (datasets/vision): synthetic scenes and the demo.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/make_datasets.cpp)
add_executable(jig_vision_datasets ${CMAKE_CURRENT_SOURCE_DIR}/tools/make_datasets.cpp)
jig_target(jig_vision_datasets)
target_link_libraries(jig_vision_datasets PRIVATE jig::vision jig::corpus opencv_imgproc opencv_imgcodecs fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(jig_vision_datasets PRIVATE JIG_SHARED_DATASETS="${JIG_SHARED_DATASETS}" JIG_DATASETS="${JIG_DATASETS}")
endif()
