#pragma once
// Synthetic scenes with ground truth shared by the vision tests.
#include <filesystem>
#include <string>
#include <vector>

#include <cstdio>

#include "jig/corpus/outlines.hpp"
#include "jig/vision/detect.hpp"
#include "jig/vision/metrics.hpp"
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

struct CaseResult {
  cv::Mat image;
  Detection det;
  calib::Calibration calib;
  std::vector<double> iou, hausdorff;  // per truth object (0 / 1e9 when nothing matched)
  std::vector<int> matched;            // index into det.objects, or -1
};

// The background model of `c`'s camera, learnt from two object-free renders
// (noise seeds seed + 100 and seed + 101).
inline BackgroundModel learn_case_background(const SyntheticCase& c) {
  RenderParams bgp = c.params;
  std::vector<cv::Mat> bgs;
  for (int k = 0; k < 2; ++k) {
    bgp.seed = c.params.seed + 100 + static_cast<std::uint64_t>(k);
    bgs.push_back(render({}, bgp));
  }
  return BackgroundModel::learn(bgs, {});
}

// Learns the background (learn_case_background), calibrates from exact point
// pairs, detects, and scores each truth object against the detected polygon
// nearest to its centroid.
inline CaseResult run_case(const SyntheticCase& c, bool subpixel, bool verbose = true) {
  const BackgroundModel model = learn_case_background(c);
  CaseResult r;
  r.calib = calib::Calibration::fit(calibration_pairs(c.params.camera, 3, 0, 500, 0, 320));
  r.image = render(c.objects, c.params);
  DetectParams dp;
  dp.subpixel = subpixel;
  r.det = detect(r.image, model, &r.calib, dp);
  if (verbose)
    for (const auto& w : r.det.warnings) std::printf("  warning: %s\n", w.c_str());
  for (const auto& truth : c.objects) {
    Vec2d tc{};
    for (const auto& q : truth.polygon_mm) tc = tc + q * (1.0 / static_cast<double>(truth.polygon_mm.size()));
    int best = -1;
    for (std::size_t i = 0; i < r.det.objects.size(); ++i)
      if (best < 0 || (r.det.objects[i].centroid_mm - tc).norm() < (r.det.objects[static_cast<std::size_t>(best)].centroid_mm - tc).norm())
        best = static_cast<int>(i);
    r.matched.push_back(best);
    if (best < 0) {
      r.iou.push_back(0);
      r.hausdorff.push_back(1e9);
      continue;
    }
    const auto& o = r.det.objects[static_cast<std::size_t>(best)];
    r.iou.push_back(polygon_iou(o.polygon_mm, truth.polygon_mm));
    r.hausdorff.push_back(boundary_hausdorff(o.polygon_mm, truth.polygon_mm));
    if (verbose)
      std::printf("  %-14s %s IoU %.4f  Hausdorff %.3f mm  (%zu vertices, area %.1f mm^2)\n", truth.name.c_str(),
                  subpixel ? "sub-pixel " : "whole-px  ", r.iou.back(), r.hausdorff.back(), o.polygon_mm.size(), o.area_mm2);
  }
  return r;
}

inline std::vector<SyntheticCase> synthetic_cases(const std::filesystem::path& shared) {
  std::vector<SyntheticCase> out{{"parts", RenderParams{}, parts()}, {"parts_harsh", harsh(), parts()}};
  const auto shapes = mpeg7_shapes(shared / "mpeg7");
  if (!shapes.empty()) {
    RenderParams p;
    p.seed = 7;
    out.push_back({"mpeg7", p, shapes});
    out.push_back({"mpeg7_harsh", harsh(), shapes});
  }
  return out;
}

}  // namespace jig::vision::testing
