// Synthetic renders with ground truth: extracted polygons in mm must match the
// truth with IoU >= 0.98 and Hausdorff <= 1 mm at 1280x800 (issue 7).
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "jig/geometry/polygon.hpp"
#include "jig/vision/detect.hpp"
#include "jig/vision/metrics.hpp"
#include "synthetic_cases.hpp"

using namespace jig;
using namespace jig::vision;
using namespace jig::vision::testing;

namespace {

constexpr double kMinIoU = 0.98;
constexpr double kMaxHausdorffMm = 1.0;

struct Scores {
  std::vector<double> iou, hausdorff;
  std::size_t found = 0;
};

// Learns the background from two object-free renders, calibrates from exact
// point pairs, detects, and scores each truth object against the nearest polygon.
Scores run_case(const SyntheticCase& c, bool subpixel, const std::string& overlay = "") {
  RenderParams bgp = c.params;
  std::vector<cv::Mat> bgs;
  for (int k = 0; k < 2; ++k) {
    bgp.seed = c.params.seed + 100 + k;
    bgs.push_back(render({}, bgp));
  }
  const BackgroundModel model = BackgroundModel::learn(bgs, {});
  const auto cal = calib::Calibration::fit(calibration_pairs(c.params.camera, 3, 0, 500, 0, 320));
  const cv::Mat img = render(c.objects, c.params);
  DetectParams dp;
  dp.subpixel = subpixel;
  const Detection det = detect(img, model, &cal, dp);
  for (const auto& w : det.warnings) std::printf("  warning: %s\n", w.c_str());
  if (!overlay.empty()) cv::imwrite(overlay, draw_overlay(img, det, &cal, 1.0));
  Scores s;
  s.found = det.objects.size();
  for (const auto& truth : c.objects) {
    const Polygon t = Polygon::from_points(truth.polygon_mm);
    Vec2d tc{};
    for (const auto& q : truth.polygon_mm) tc = tc + q * (1.0 / truth.polygon_mm.size());
    const DetectedObject* best = nullptr;
    for (const auto& o : det.objects)
      if (!best || (o.centroid_mm - tc).norm() < (best->centroid_mm - tc).norm()) best = &o;
    if (!best) {
      s.iou.push_back(0);
      s.hausdorff.push_back(1e9);
      continue;
    }
    s.iou.push_back(polygon_iou(best->polygon_mm, truth.polygon_mm));
    s.hausdorff.push_back(boundary_hausdorff(best->polygon_mm, truth.polygon_mm));
    std::printf("  %-14s %s IoU %.4f  Hausdorff %.3f mm  (%zu vertices, area %.1f / %.1f mm^2)\n", truth.name.c_str(),
                subpixel ? "sub-pixel " : "whole-px  ", s.iou.back(), s.hausdorff.back(), best->polygon_mm.size(),
                best->area_mm2, CGAL::to_double(t.area()));
  }
  return s;
}

void expect_accurate(const SyntheticCase& c) {
  std::printf("case %s:\n", c.name.c_str());
  const Scores s = run_case(c, true, std::string(JIG_TEST_TMP) + "/synthetic_" + c.name + ".png");
  ASSERT_EQ(s.found, c.objects.size());
  for (std::size_t i = 0; i < c.objects.size(); ++i) {
    EXPECT_GE(s.iou[i], kMinIoU) << c.name << " " << c.objects[i].name;
    EXPECT_LE(s.hausdorff[i], kMaxHausdorffMm) << c.name << " " << c.objects[i].name;
  }
}

}  // namespace

TEST(Synthetic, PartsDefaultConditions) {
  expect_accurate({"parts", RenderParams{}, parts()});
}

TEST(Synthetic, PartsHarshLightingShadowsBlurNoise) {
  expect_accurate({"parts_harsh", harsh(), parts()});
}

TEST(Synthetic, Mpeg7Shapes) {
  const auto shapes = mpeg7_shapes(std::filesystem::path(JIG_SHARED_DATASETS) / "mpeg7");
  if (shapes.empty()) GTEST_SKIP() << "MPEG-7 contours not found under " << JIG_SHARED_DATASETS << "/mpeg7";
  RenderParams p;
  p.seed = 7;
  expect_accurate({"mpeg7", p, shapes});
}

TEST(Synthetic, Mpeg7ShapesHarsh) {
  const auto shapes = mpeg7_shapes(std::filesystem::path(JIG_SHARED_DATASETS) / "mpeg7");
  if (shapes.empty()) GTEST_SKIP() << "MPEG-7 contours not found under " << JIG_SHARED_DATASETS << "/mpeg7";
  expect_accurate({"mpeg7_harsh", harsh(), shapes});
}

// Whole-pixel contours of the thresholded, opened mask are measurably worse:
// the sub-pixel step is what reaches the target.
TEST(Synthetic, SubpixelBeatsWholePixelContours) {
  const SyntheticCase c{"parts", RenderParams{}, parts()};
  std::printf("case %s, whole-pixel contours:\n", c.name.c_str());
  const Scores whole = run_case(c, false);
  const Scores sub = run_case(c, true);
  double mw = 0, ms = 0;
  for (std::size_t i = 0; i < c.objects.size(); ++i) mw += whole.iou[i], ms += sub.iou[i];
  mw /= c.objects.size();
  ms /= c.objects.size();
  std::printf("  mean IoU whole-pixel %.4f, sub-pixel %.4f\n", mw, ms);
  EXPECT_GT(ms, mw + 0.005);
}
