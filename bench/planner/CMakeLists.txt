jig_bench(bench_planner SOURCES bench_planner.cpp LIBS jig::grasp jig::geometry jig::corpus)
