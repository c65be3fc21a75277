jig_bench(bench_planner SOURCES bench_planner.cpp LIBS jig::grasp jig::geometry jig::corpus)
if(TARGET jig::arm)
  # The profile issue's ratios in one run (bench/results/speed.json); uses the app's arm rule (header only).
  jig_bench(bench_speed SOURCES bench_speed.cpp LIBS jig::arm jig::grasp jig::geometry jig::corpus nlohmann_json::nlohmann_json)
  target_compile_definitions(bench_speed PRIVATE JIG_BENCH_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data" JIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
