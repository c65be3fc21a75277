# The benchmark runner library lives in bench/runner; it is added here (tests/ is
# always configured, after app/) so `jig bench` exists without Google Benchmark.
if(NOT TARGET jig_bench_runner)
  add_subdirectory(${CMAKE_SOURCE_DIR}/bench/runner ${CMAKE_BINARY_DIR}/bench_runner)
endif()
jig_test(cut_tests SOURCES test_cut.cpp LIBS jig::geometry)
jig_test(bench_tests SOURCES test_bench.cpp LIBS jig::bench_runner jig::grasp jig::geometry)
target_compile_definitions(bench_tests PRIVATE
  JIG_BINARY="$<TARGET_FILE:jig>" JIG_PLANNER_DATA="${CMAKE_SOURCE_DIR}/tests/planner/data")
add_dependencies(bench_tests jig)
