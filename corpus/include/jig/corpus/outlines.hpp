#pragma once
// Readers for the real outline datasets in ../shared/datasets (see its README):
// ESICUP nesting instances (JSON) and MPEG-7 CE-Shape-1 contours (x y lines).
// Outlines come back as read (not validated, orientation as in the file).
#include <filesystem>
#include <string>
#include <vector>

#include "jig/core/types.hpp"

namespace jig {

struct Outline {
  std::string name;           // "albano#3", "Bone-1"
  std::vector<Vec2d> points;  // closing repeated point removed; file units scaled by `scale`
};

// items[].shape.data of an ESICUP instance. Throws InputError naming file and field.
std::vector<Outline> read_esicup(const std::filesystem::path& file, double scale = 1.0);
// One MPEG-7 contour (unit box), scaled by `scale` [mm per unit]. Throws InputError
// naming the file and line on a malformed line.
Outline read_mpeg7(const std::filesystem::path& file, double scale = 1.0);

// The real outlines of ../shared/datasets (ESICUP items, then MPEG-7 contours
// numbered 1..max_mpeg7_per_class of each class), appended to `outlines` with
// their names ("albano#3", "Bone-1"). Nothing is added when the folder is absent.
void real_outlines(const std::filesystem::path& shared_datasets, std::vector<std::vector<Vec2d>>& outlines,
                   std::vector<std::string>& names, std::size_t max_mpeg7_per_class = 2);

// The shared datasets folder given at build time if it exists, else empty.
std::filesystem::path shared_datasets_dir(const std::string& compiled_default);

}  // namespace jig
