# jig::geometry: exact CGAL geometry core and the scene/plan file formats.
file(GLOB JIG_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(jig_geometry ${JIG_GEOMETRY_SOURCES})
add_library(jig::geometry ALIAS jig_geometry)
jig_target(jig_geometry)
target_include_directories(jig_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(jig_geometry PUBLIC CGAL::CGAL nlohmann_json::nlohmann_json fmt::fmt)
if(JIG_SANITIZE)
  # CGAL's arrangement (under the Boolean set operations) static_casts its DCEL
  # records to their derived types, which UBSan's vptr check reports
  # (Arrangement_2_iterators.h). Only these two files instantiate it; every
  # other check stays on for them.
  set_source_files_properties(src/boolean.cpp src/cut.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
endif()
