jig_bench(bench_grasp SOURCES bench_enumerate.cpp LIBS jig::grasp jig::geometry)
