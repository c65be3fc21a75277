#pragma once
// Shared by the bench tests: the project's own shapes, and a generated set
// written into a fresh folder.
#include <filesystem>
#include <vector>

#include "jig/bench/generate.hpp"
#include "jig/bench/paths.hpp"
#include "jig/bench/run.hpp"

namespace jig::bench::fixtures {

inline std::vector<Outline> own() { return load_outlines("own", shared_datasets(), project_datasets()); }

// Generates `g` from the project's own shapes into `dir` (emptied first) and opens it.
inline Dataset generated_set(const std::filesystem::path& dir, const GenerateOptions& g) {
  std::filesystem::remove_all(dir);
  write_instances(dir, generate(own(), g), g, {"own"});
  return open_dataset(dir);
}

}  // namespace jig::bench::fixtures
