#pragma once
// Where jig's own data (demo images, default arm, regression set) is found at run time.
#include <filesystem>

namespace jig {

// <folder of the running executable>/../share/jig when that folder exists (an
// installed jig: PREFIX/bin/jig finds PREFIX/share/jig wherever PREFIX was
// moved); otherwise the datasets/ folder of the source tree the binary was
// built from (a build-tree binary). Never throws; the folder may be missing.
std::filesystem::path data_dir();

// The running executable, symlinks resolved (Linux: /proc/self/exe); empty
// when it cannot be read. Never throws.
std::filesystem::path executable_path();

// The installed layout's folder for `exe` (EXE_DIR/../share/jig), whether or not it exists.
std::filesystem::path installed_data_dir(const std::filesystem::path& exe);

}  // namespace jig
