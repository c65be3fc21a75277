# The `jig` command. Each cmd_*.cpp registers one subcommand (command.hpp).
file(GLOB JIG_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(jig ${JIG_APP_SOURCES})
jig_target(jig)
target_link_libraries(jig PRIVATE jig::core jig::geometry jig::draw jig::draw_png jig::corpus CLI11::CLI11 fmt::fmt
  opencv_core opencv_imgproc opencv_imgcodecs)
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
