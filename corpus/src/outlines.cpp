#include "jig/corpus/outlines.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"
#include "jig/core/json_fields.hpp"

namespace jig {

namespace {
void drop_closing_point(std::vector<Vec2d>& pts) {
  if (pts.size() > 1 && pts.front() == pts.back()) pts.pop_back();
}
}  // namespace

std::vector<Outline> read_esicup(const std::filesystem::path& file, double scale) {
  const json::Json doc = json::parse(read_file(file), file.string());
  const json::Field root(doc, file.string());
  const json::Field items = root["items"];
  std::vector<Outline> out;
  const std::string stem = file.stem().string();
  for (std::size_t i = 0; i < items.array_size(); ++i) {
    Outline o;
    o.name = fmt::format("{}#{}", stem, i);
    for (Vec2d p : items[i]["shape"]["data"].points()) o.points.push_back(p * scale);
    drop_closing_point(o.points);
    out.push_back(std::move(o));
  }
  return out;
}

Outline read_mpeg7(const std::filesystem::path& file, double scale) {
  const std::string text = read_file(file);
  std::istringstream in(text);
  Outline o;
  o.name = file.stem().string();
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream ls(line);
    double x, y;
    if (!(ls >> x >> y) || !std::isfinite(x) || !std::isfinite(y))
      throw InputError(fmt::format("{}:{}: expected \"x y\", got \"{}\"", file.string(), lineno, line));
    o.points.push_back({x * scale, y * scale});
  }
  drop_closing_point(o.points);
  return o;
}

std::filesystem::path shared_datasets_dir(const std::string& compiled_default) {
  std::error_code ec;
  if (!compiled_default.empty() && std::filesystem::is_directory(compiled_default, ec)) return compiled_default;
  return {};
}

void real_outlines(const std::filesystem::path& dir, std::vector<std::vector<Vec2d>>& outlines,
                   std::vector<std::string>& names, std::size_t max_mpeg7_per_class) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return;
  std::vector<std::filesystem::path> files;
  if (std::filesystem::is_directory(dir / "esicup", ec))
    for (const auto& e : std::filesystem::directory_iterator(dir / "esicup")) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files)
    if (f.extension() == ".json")
      for (const Outline& o : read_esicup(f)) outlines.push_back(o.points), names.push_back(o.name);
  files.clear();
  if (std::filesystem::is_directory(dir / "mpeg7", ec))
    for (const auto& e : std::filesystem::directory_iterator(dir / "mpeg7")) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    const std::string stem = f.stem().string();
    const auto dash = stem.rfind('-');
    if (dash == std::string::npos || f.extension() != ".txt") continue;
    const int k = std::atoi(stem.c_str() + dash + 1);
    if (k < 1 || static_cast<std::size_t>(k) > max_mpeg7_per_class) continue;
    const Outline o = read_mpeg7(f);
    outlines.push_back(o.points);
    names.push_back(o.name);
  }
}

}  // namespace jig
