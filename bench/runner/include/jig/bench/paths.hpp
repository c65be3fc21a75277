#pragma once
// Folders compiled in at build time.
#include <filesystem>

namespace jig::bench {

// ../shared/datasets if it exists, else empty (callers skip with a message).
std::filesystem::path shared_datasets();
// The project's datasets/ folder.
std::filesystem::path project_datasets();
// datasets/regression: the committed regression set run by `jig bench` with no DATASET.
std::filesystem::path regression_set();

}  // namespace jig::bench
