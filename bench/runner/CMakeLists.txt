# jig::bench_runner: instance generator and benchmark runner behind `jig bench`.
# Added from app/CMakeLists.txt, which links it into the `jig` executable.
# No Google Benchmark here.
file(GLOB JIG_BENCH_RUNNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(jig_bench_runner ${JIG_BENCH_RUNNER_SOURCES})
add_library(jig::bench_runner ALIAS jig_bench_runner)
jig_target(jig_bench_runner)
target_include_directories(jig_bench_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(jig_bench_runner PUBLIC jig::grasp jig::geometry jig::corpus jig::draw fmt::fmt nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(jig_bench_runner PRIVATE
  JIG_SHARED_DATASETS="${JIG_SHARED_DATASETS}" JIG_DATASETS="${JIG_DATASETS}")
if(TARGET jig)
  target_link_libraries(jig PRIVATE jig::bench_runner)
  target_compile_definitions(jig PRIVATE JIG_HAVE_bench_runner)
endif()
