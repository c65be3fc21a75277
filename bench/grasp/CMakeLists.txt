jig_bench(bench_grasp SOURCES bench_enumerate.cpp LIBS jig::grasp jig::geometry jig::corpus nlohmann_json::nlohmann_json)
jig_bench(bench_grasp_svm SOURCES bench_svm.cpp LIBS jig::grasp jig::geometry jig::corpus nlohmann_json::nlohmann_json)
