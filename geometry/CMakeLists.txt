# jig::geometry: exact CGAL geometry (the one kernel, polygons, rigid
# transforms, predicates, translation until contact, simplification), the
# exact scene-polygon check and the independent plan checker.
file(GLOB JIG_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(jig_geometry ${JIG_GEOMETRY_SOURCES})
add_library(jig::geometry ALIAS jig_geometry)
jig_target(jig_geometry)
target_include_directories(jig_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(jig_geometry PUBLIC jig::core CGAL::CGAL PRIVATE fmt::fmt)
if(JIG_SANITIZE)
  # CGAL's arrangement (under the Boolean set operations) static_casts its DCEL
  # records to their derived types, which UBSan's vptr check reports
  # (Arrangement_2_iterators.h). Only this file instantiates it here (and
  # corpus/src/cut.cpp); every other check stays on for it.
  set_source_files_properties(src/boolean.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
endif()
