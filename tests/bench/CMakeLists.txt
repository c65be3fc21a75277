# bench/runner (jig::bench_runner) is added by app/CMakeLists.txt.
jig_test(cut_tests SOURCES test_cut.cpp LIBS jig::geometry jig::corpus)
jig_test(bench_tests SOURCES test_bench.cpp test_reference.cpp test_shard.cpp LIBS jig::bench_runner jig::grasp jig::geometry jig::corpus)
target_compile_definitions(bench_tests PRIVATE
  JIG_BINARY="$<TARGET_FILE:jig>" JIG_PLANNER_DATA="${CMAKE_SOURCE_DIR}/tests/planner/data"
  JIG_GEOMETRY_DATA="${CMAKE_SOURCE_DIR}/tests/geometry/data")
# The tsan preset builds only bench_tests and runs only its in-process tests
# (BenchRun, Reference: the thread pool), not the ones that run `jig`.
if(NOT JIG_TSAN)
  add_dependencies(bench_tests jig)
endif()
if(JIG_TSAN)
  # grasp/src/ranker.cpp's SVM loops are function multiversioned (ifunc): the
  # dynamic loader runs their resolvers before the TSan runtime is up, and an
  # instrumented resolver segfaults at start-up. That file alone is left
  # uninstrumented (its loops touch only their own arguments).
  set_property(SOURCE ${PROJECT_SOURCE_DIR}/grasp/src/ranker.cpp DIRECTORY ${PROJECT_SOURCE_DIR}/grasp
               APPEND PROPERTY COMPILE_OPTIONS -fno-sanitize=thread)
endif()
