#pragma once
// Data folders: the shared real datasets (compiled-in path) and the project's own data (found at run time).
#include <filesystem>

namespace jig::bench {

// ../shared/datasets if it exists, else empty (callers skip with a message).
std::filesystem::path shared_datasets();
// The project's own data: jig::data_dir() (PREFIX/share/jig when installed, else the source tree's datasets/).
std::filesystem::path project_datasets();
// datasets/regression: the committed regression set run by `jig bench` with no DATASET.
std::filesystem::path regression_set();

}  // namespace jig::bench
