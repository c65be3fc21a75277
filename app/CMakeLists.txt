# The `jig` command. Each cmd_*.cpp registers one subcommand (command.hpp).
file(GLOB JIG_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The commit for `jig --version`, from git at every build ("unknown" from a tarball).
set(JIG_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/jig_commit.cpp)
add_custom_target(jig_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${JIG_VERSION_CPP} -P ${PROJECT_SOURCE_DIR}/cmake/JigVersion.cmake
  BYPRODUCTS ${JIG_VERSION_CPP}
  COMMENT "jig --version: the git commit" VERBATIM)
add_executable(jig ${JIG_APP_SOURCES} ${JIG_VERSION_CPP})
add_dependencies(jig jig_commit)
jig_target(jig)
target_compile_definitions(jig PRIVATE JIG_VERSION="${PROJECT_VERSION}")
target_link_libraries(jig PRIVATE jig::core jig::geometry jig::draw jig::draw_png jig::corpus CLI11::CLI11 fmt::fmt
  nlohmann_json::nlohmann_json Boost::boost opencv_core opencv_imgproc)
foreach(module grasp pair physics calib vision arm)
  if(TARGET jig::${module})
    target_link_libraries(jig PRIVATE jig::${module})
    target_compile_definitions(jig PRIVATE JIG_HAVE_${module})
  endif()
endforeach()
target_compile_definitions(jig PRIVATE JIG_DATASETS="${JIG_DATASETS}")
# `jig bench`'s runner library (bench/runner) is linked into `jig`; it needs no
# Google Benchmark, so it is built whenever the planner is.
if(TARGET jig::grasp)
  add_subdirectory(${CMAKE_SOURCE_DIR}/bench/runner ${CMAKE_BINARY_DIR}/bench_runner)
endif()
