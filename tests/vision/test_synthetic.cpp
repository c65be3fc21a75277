// Synthetic renders with ground truth: extracted polygons in mm must match the
// truth with IoU >= 0.98 and Hausdorff <= 1 mm at 1280x800 (issue 7).
#include <fmt/core.h>
#include <gtest/gtest.h>

#include "jig/core/opencv_io.hpp"

#include "jig/geometry/polygon.hpp"
#include "jig/vision/detect.hpp"
#include "jig/vision/metrics.hpp"
#include "synthetic_cases.hpp"  // vision/tools

using namespace jig;
using namespace jig::vision;
using namespace jig::vision::testing;

namespace {

constexpr double kMinIoU = 0.98;
constexpr double kMaxHausdorffMm = 1.0;

void expect_accurate(const SyntheticCase& c) {
  std::printf("case %s:\n", c.name.c_str());
  const CaseResult s = run_case(c, true);
  jig::cvio::imwrite(std::string(JIG_TEST_TMP) + "/synthetic_" + c.name + ".png", draw_overlay(s.image, s.det, &s.calib));
  ASSERT_EQ(s.det.objects.size(), c.objects.size());
  for (std::size_t i = 0; i < c.objects.size(); ++i) {
    EXPECT_GE(s.matched[i], 0) << c.objects[i].name;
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
  const CaseResult whole = run_case(c, false);
  const CaseResult sub = run_case(c, true);
  double mw = 0, ms = 0;
  for (std::size_t i = 0; i < c.objects.size(); ++i) mw += whole.iou[i], ms += sub.iou[i];
  mw /= c.objects.size();
  ms /= c.objects.size();
  std::printf("  mean IoU whole-pixel %.4f, sub-pixel %.4f\n", mw, ms);
  EXPECT_GT(ms, mw + 0.005);
}
