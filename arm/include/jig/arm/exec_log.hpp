#pragma once
// The execution log: JSON lines, one per command, reply, step and stop,
// each with "t" [s since start]. Lines go to PATH.partial and are flushed as
// they are written, so a crash loses nothing; finish() publishes the file
// under PATH by rename (no half-written output file under the final name).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

namespace jig::arm {

class ExecLog {
 public:
  // Throws InputError naming the path when it cannot be created.
  explicit ExecLog(std::filesystem::path path);
  ~ExecLog();  // finishes if finish() was not called
  ExecLog(const ExecLog&) = delete;
  ExecLog& operator=(const ExecLog&) = delete;
  void write(nlohmann::json entry);
  void finish();  // fsync, close, rename PATH.partial -> PATH
  std::size_t lines() const { return lines_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_, partial_;
  std::FILE* file_ = nullptr;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::size_t lines_ = 0;
};

}  // namespace jig::arm
