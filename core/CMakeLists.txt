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
