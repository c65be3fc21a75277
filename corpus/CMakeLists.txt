# jig::corpus: what tests and benchmarks build instances from, kept out of the
# libraries a planner user links: readers of the real outline datasets
# (../shared/datasets), seeded random polygons, and the outline cutter that
# makes mating parts (`jig bench --generate`).
file(GLOB JIG_CORPUS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(jig_corpus ${JIG_CORPUS_SOURCES})
add_library(jig::corpus ALIAS jig_corpus)
jig_target(jig_corpus)
target_include_directories(jig_corpus PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(jig_corpus PUBLIC jig::core PRIVATE jig::geometry Boost::boost fmt::fmt nlohmann_json::nlohmann_json)
if(JIG_SANITIZE)
  # See geometry/CMakeLists.txt: CGAL's arrangement DCEL casts under Boolean set operations.
  set_source_files_properties(src/cut.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
endif()
