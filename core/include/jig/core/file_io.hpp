#pragma once
// Whole-file reads and atomic writes (temp file in the same folder + rename),
// so a failed run never leaves a half-written output file.
#include <filesystem>
#include <string>
#include <string_view>

namespace jig {

// Reads a whole file. Throws InputError naming the path if it cannot be read.
std::string read_file(const std::filesystem::path& path);

// Writes `content` to `path` atomically. Throws InputError naming the path
// when the folder is missing or not writable; the target is then untouched.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

}  // namespace jig
