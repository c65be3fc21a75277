#include "jig/geometry/outlines.hpp"

#include <fmt/core.h>

#include <sstream>

#include "jig/geometry/error.hpp"
#include "jig/geometry/file_io.hpp"
#include "jig/geometry/json_fields.hpp"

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

}  // namespace jig
