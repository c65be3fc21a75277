#pragma once
// Synthetic scenes with ground truth shared by the vision tests.
#include <filesystem>
#include <string>
#include <vector>

#include "jig/geometry/outlines.hpp"
#include "jig/vision/render.hpp"

namespace jig::vision::testing {

struct SyntheticCase {
  std::string name;
  RenderParams params;
  std::vector<RenderObject> objects;
};

inline std::vector<RenderObject> parts() {
  return {{"part25x60", rectangle({110, 230}, 25, 60, 0.35), {30, 120, 230}, 0.04},
          {"pen", pen({300, 250}, 140, 10, -0.2), {190, 90, 40}, 0.04},
          {"cap", cap({400, 120}, 50, 14, 1.2), {40, 40, 170}, 0.04},
          {"bar", rectangle({200, 60}, 200, 12, 0.05), {130, 130, 140}, 0.04}};
}

// MPEG-7 silhouettes scaled to 45..80 mm; empty when the dataset is absent.
inline std::vector<RenderObject> mpeg7_shapes(const std::filesystem::path& dir) {
  struct S { const char* file; Vec2d c; double size, angle; cv::Scalar bgr; };
  const std::vector<S> shapes{{"apple-1.txt", {70, 250}, 60, 0.2, {40, 50, 200}},
                              {"Bone-1.txt", {200, 260}, 80, -0.4, {200, 200, 210}},
                              {"Heart-1.txt", {340, 250}, 55, 0.1, {60, 40, 180}},
                              {"hammer-1.txt", {440, 190}, 80, 1.3, {40, 90, 140}},
                              {"device0-1.txt", {90, 90}, 60, 0.0, {180, 60, 40}},
                              {"key-1.txt", {230, 110}, 70, 2.2, {50, 170, 210}},
                              {"cup-1.txt", {360, 80}, 55, -0.3, {150, 40, 150}}};
  std::vector<RenderObject> out;
  for (const auto& s : shapes) {
    const auto path = dir / s.file;
    if (!std::filesystem::exists(path)) return {};
    const Outline o = read_mpeg7(path, 1.0);
    out.push_back({s.file, place(o.points, s.c, s.size, s.angle), s.bgr, 0.04});
  }
  return out;
}

inline RenderParams harsh() {
  RenderParams p;
  p.gradient = 0.40;
  p.vignette = 0.15;
  p.shadow_strength = 0.45;
  p.blur_px = 1.3;
  p.noise = 5.0;
  p.seed = 3;
  return p;
}

}  // namespace jig::vision::testing
