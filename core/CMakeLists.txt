# jig::core: the small ground floor with no CGAL: value types (Vec2d, Pose2d),
# errors and JIG_ASSERT, the spec's named tolerances, the jig-scene/1 and
# jig-plan/1 file formats, JSON field access and atomic file I/O.
file(GLOB JIG_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(jig_core ${JIG_CORE_SOURCES})
add_library(jig::core ALIAS jig_core)
jig_target(jig_core)
target_include_directories(jig_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(jig_core PUBLIC nlohmann_json::nlohmann_json PRIVATE fmt::fmt)
# The build tree's datasets/, used at run time only when no installed PREFIX/share/jig
# sits next to the executable (core/include/jig/core/data_dir.hpp).
set_source_files_properties(src/data_dir.cpp PROPERTIES COMPILE_DEFINITIONS JIG_BUILD_DATASETS="${JIG_DATASETS}")

# jig::opencv_io (jig/core/opencv_io.hpp): OpenCV's imgcodecs, videoio and highgui behind
# functions that dlopen a plugin on first use, so that a command which reads or shows no
# image does not load their ~240 shared libraries (GDAL, FFmpeg, GStreamer, Qt) at start-up.
# The plugins are MODULE libraries in BUILD/lib/jig (installed in PREFIX/LIBDIR/jig, JigInstall).
include(GNUInstallDirs)
set(JIG_PLUGIN_BUILD_DIR ${PROJECT_BINARY_DIR}/lib/jig)
add_library(jig_opencv_io opencv_io/opencv_io.cpp)
add_library(jig::opencv_io ALIAS jig_opencv_io)
jig_target(jig_opencv_io)
target_include_directories(jig_opencv_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(jig_opencv_io PUBLIC jig::core opencv_core PRIVATE fmt::fmt ${CMAKE_DL_LIBS})
target_compile_definitions(jig_opencv_io PRIVATE JIG_PLUGIN_BUILD_DIR="${JIG_PLUGIN_BUILD_DIR}"
  JIG_PLUGIN_INSTALL_REL="../${CMAKE_INSTALL_LIBDIR}/jig")
foreach(part imgcodecs videoio highgui)
  add_library(jig_opencv_${part} MODULE opencv_io/plugin_${part}.cpp)
  jig_target(jig_opencv_${part})
  target_link_libraries(jig_opencv_${part} PRIVATE opencv_core opencv_${part})
  set_target_properties(jig_opencv_${part} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${JIG_PLUGIN_BUILD_DIR}
    CXX_VISIBILITY_PRESET hidden)
  add_dependencies(jig_opencv_io jig_opencv_${part})  # built whenever something links the facade
endforeach()
