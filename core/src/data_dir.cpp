// Run-time data folder (data_dir.hpp).
#include "jig/core/data_dir.hpp"

#include <system_error>

#ifndef JIG_BUILD_DATASETS
#define JIG_BUILD_DATASETS "datasets"
#endif

namespace jig {

namespace fs = std::filesystem;

fs::path installed_data_dir(const fs::path& exe) { return exe.parent_path().parent_path() / "share" / "jig"; }

fs::path executable_path() {
  std::error_code ec;
  // Symlinks resolved: a `jig` symlinked into ~/bin still finds its prefix.
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe;
}

fs::path data_dir() {
  static const fs::path dir = [] {
    const fs::path exe = executable_path();
    std::error_code ec;
    if (!exe.empty()) {
      const fs::path installed = installed_data_dir(exe);
      if (fs::is_directory(installed, ec)) return installed;
    }
    return fs::path(JIG_BUILD_DATASETS);
  }();
  return dir;
}

}  // namespace jig
