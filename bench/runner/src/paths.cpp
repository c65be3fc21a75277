#include "jig/bench/paths.hpp"

#include "jig/core/data_dir.hpp"
#include "jig/corpus/outlines.hpp"

namespace jig::bench {

std::filesystem::path shared_datasets() { return shared_datasets_dir(JIG_SHARED_DATASETS); }
std::filesystem::path project_datasets() { return data_dir(); }
std::filesystem::path regression_set() { return project_datasets() / "regression"; }

}  // namespace jig::bench
