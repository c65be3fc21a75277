#pragma once
// The PNG renderer of a Canvas (OpenCV): the same shapes as its SVG. Target jig::draw_png.
#include <filesystem>
#include <vector>

#include "jig/draw/canvas.hpp"

namespace jig::draw {

// PNG bytes at `scale` device pixels per canvas pixel. Precondition: scale > 0
// (checked, InputError).
std::vector<unsigned char> to_png(const Canvas& canvas, double scale = 1.0);
// Atomic write (temp file + rename). Throws InputError naming the path.
void write_png(const std::filesystem::path& path, const Canvas& canvas, double scale = 1.0);

}  // namespace jig::draw
