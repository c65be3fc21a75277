# jig_pair_bench: pairing accuracy and planning from the proposed goal on generated
# instances with distractors (not Google Benchmark: a measurement run; results in results/).
if(TARGET jig::bench_runner)
  add_executable(jig_pair_bench pair_bench.cpp)
  jig_target(jig_pair_bench)
  target_link_libraries(jig_pair_bench PRIVATE jig::pair jig::bench_runner jig::grasp jig::geometry jig::corpus jig::draw jig::draw_png jig::draw_png
                        fmt::fmt nlohmann_json::nlohmann_json)
  target_compile_definitions(jig_pair_bench PRIVATE JIG_SHARED_DATASETS="${JIG_SHARED_DATASETS}" JIG_DATASETS="${JIG_DATASETS}")
endif()
