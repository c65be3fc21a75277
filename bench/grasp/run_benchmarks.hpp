#pragma once
// The main of the grasp benchmark binaries: runs Google Benchmark and returns
// the path given as --jig_out=FILE (empty if none), where the binary then
// writes its own JSON table. Header-only: both binaries include it once.
#include <benchmark/benchmark.h>

#include <optional>
#include <string>
#include <vector>

namespace jig::bench {

// nullopt when Google Benchmark rejected an argument (exit 1 then).
inline std::optional<std::string> run_benchmarks(int argc, char** argv) {
  std::string out;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--jig_out=", 0) == 0) out = a.substr(10);
    else args.push_back(argv[i]);
  }
  int n_args = static_cast<int>(args.size());
  benchmark::Initialize(&n_args, args.data());
  if (benchmark::ReportUnrecognizedArguments(n_args, args.data())) return std::nullopt;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return out;
}

}  // namespace jig::bench
