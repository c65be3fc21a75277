# jig::pair: which two objects mate and their relative pose, from the outlines
# (complementary boundary matching; widths for insertion pairs). Doubles in the
# matching, the exact kernel (through jig::geometry) in the check of each mate.
file(GLOB JIG_PAIR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(jig_pair ${JIG_PAIR_SOURCES})
add_library(jig::pair ALIAS jig_pair)
jig_target(jig_pair)
target_include_directories(jig_pair PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(jig_pair PUBLIC jig::core jig::draw PRIVATE jig::geometry Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json)
if(JIG_SANITIZE)
  # verify.cpp calls intersection_area only (no arrangement instantiated here), but keep
  # the same vptr exception as the other Boolean users in case CGAL inlines DCEL code.
  set_source_files_properties(src/verify.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
endif()
