// Real images (issue 7): objects found (count, rough area) against what a
// person verified in the committed overlays datasets/vision/real/*.png.
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <map>
#include <opencv2/imgcodecs.hpp>

#include "jig/vision/detect.hpp"
#include "jig/vision/image_io.hpp"
#include "real_cases.hpp"  // vision/tools

using namespace jig::vision;
using namespace jig::vision::cases;

namespace {

// One model per set of learning images (the 20 Cornell photos share one).
const BackgroundModel& model_for(const RealCase& c, const cv::Mat& img) {
  static std::map<std::string, BackgroundModel> cache;
  const std::string key = c.learn.empty() ? c.image.string() : c.learn.front().string() + "+" + std::to_string(c.learn.size());
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  std::vector<cv::Mat> bgs;
  for (const auto& p : c.learn) bgs.push_back(read_image(p));
  if (bgs.empty()) bgs.push_back(img);
  return cache.emplace(key, BackgroundModel::learn(bgs, {poly_mask(img.size(), c.background)})).first->second;
}

Detection run(const RealCase& c, cv::Mat* image_out = nullptr) {
  const cv::Mat img = read_image(c.image);
  const BackgroundModel& model = model_for(c, img);
  DetectParams dp;
  dp.threshold_sigma = c.threshold_sigma;
  dp.min_area_px = c.min_area_px;
  dp.open_radius = c.open_radius;
  dp.close_radius = c.close_radius;
  dp.fill_holes = c.fill_holes;
  if (!c.region.empty()) dp.region = poly_mask(img.size(), c.region, 4);
  if (image_out) *image_out = img;
  return detect(img, model, nullptr, dp);
}

bool available(const RealCase& c) {
  if (!std::filesystem::exists(c.image)) return false;
  for (const auto& p : c.learn)
    if (!std::filesystem::exists(p)) return false;
  return true;
}

}  // namespace

namespace jig::vision::cases {
void PrintTo(const RealCase& c, std::ostream* os) { *os << c.name; }
}  // namespace jig::vision::cases

class RealImage : public ::testing::TestWithParam<RealCase> {};

TEST_P(RealImage, CountAndRoughArea) {
  const RealCase& c = GetParam();
  if (!available(c))
    GTEST_SKIP() << c.image << " not found (Cornell: ../shared/datasets; others: Debian packages opencv-doc, "
                                "python3-skimage; scripts/install-deps installs them)";
  cv::Mat img;
  const Detection det = run(c, &img);
  cv::imwrite(std::string(JIG_TEST_TMP) + "/real_" + c.name + ".png", draw_overlay(img, det, nullptr));
  std::string areas;
  for (const auto& o : det.objects) areas += fmt::format(" {:.0f}", o.area_px);
  std::printf("%s: %zu objects, areas [px]:%s\n", c.name.c_str(), det.objects.size(), areas.c_str());
  bool merged = false;
  for (const auto& w : det.warnings) {
    std::printf("  warning: %s\n", w.c_str());
    merged = merged || w.find("touching objects merged") != std::string::npos;
  }
  EXPECT_EQ(static_cast<int>(det.objects.size()), c.count) << c.name;
  for (const auto& o : det.objects) {
    if (c.merged_warning.value_or(false) && o.area_px > c.max_area) continue;  // the merged ones
    EXPECT_GE(o.area_px, c.min_area) << c.name << " object " << o.label;
    EXPECT_LE(o.area_px, c.max_area) << c.name << " object " << o.label;
  }
  if (c.merged_warning) {
    EXPECT_EQ(merged, *c.merged_warning) << c.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Issue7, RealImage, ::testing::ValuesIn(real_cases(JIG_SHARED_DATASETS)),
                         [](const auto& info) { return info.param.name; });
