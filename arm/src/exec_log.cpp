#include "jig/arm/exec_log.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "jig/core/error.hpp"

namespace jig::arm {

ExecLog::ExecLog(std::filesystem::path path) : path_(std::move(path)) {
  partial_ = path_;
  partial_ += ".partial";
  file_ = std::fopen(partial_.c_str(), "wb");
  if (!file_) throw InputError(fmt::format("{}: cannot write the execution log ({})", partial_.string(), std::strerror(errno)));
}

ExecLog::~ExecLog() {
  try {
    finish();
  } catch (...) {
  }
}

void ExecLog::write(nlohmann::json entry) {
  if (!file_) return;
  entry["t"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const std::string line = entry.dump() + "\n";
  std::fwrite(line.data(), 1, line.size(), file_);
  std::fflush(file_);
  ++lines_;
}

void ExecLog::finish() {
  if (!file_) return;
  std::fflush(file_);
  ::fsync(::fileno(file_));
  std::fclose(file_);
  file_ = nullptr;
  std::error_code ec;
  std::filesystem::rename(partial_, path_, ec);
  if (ec) throw InputError(fmt::format("{}: cannot publish the execution log ({})", path_.string(), ec.message()));
}

}  // namespace jig::arm
