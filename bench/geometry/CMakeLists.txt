jig_bench(bench_geometry SOURCES bench_geometry.cpp LIBS jig::geometry jig::corpus)
