// Real images (issue 7): objects found (count, rough area) against what a
// person sees in the image; the Cornell areas against an independent measure
// (Otsu's threshold inside the human-labelled grasp rectangles).
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include "jig/core/opencv_io.hpp"
#include <opencv2/imgproc.hpp>

#include "jig/vision/detect.hpp"
#include "jig/vision/image_io.hpp"
#include "real_cases.hpp"  // vision/tools

using namespace jig::vision;
using namespace jig::vision::cases;

namespace {

// One model per set of learning images (the 20 Cornell photos share one).
const BackgroundModel& model_for(const RealCase& c, const cv::Mat& img) {
  static std::map<std::string, BackgroundModel> cache;
  const std::string key = model_key(c);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  return cache.emplace(key, learn_model(c, img)).first->second;
}

Detection run(const RealCase& c, cv::Mat* image_out = nullptr) {
  const cv::Mat img = read_image(c.image);
  if (image_out) *image_out = img;
  return detect(img, model_for(c, img), nullptr, detect_params(c, img.size()));
}

// The points of a Cornell rectangle file (4 lines `x y` per rectangle; NaN lines skipped).
std::vector<cv::Point2f> grasp_points(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<cv::Point2f> out;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    double x = 0, y = 0;
    if (!(ss >> x >> y) || std::isnan(x) || std::isnan(y)) continue;
    out.emplace_back(static_cast<float>(x), static_cast<float>(y));
  }
  return out;
}

// The object's area measured without the project's detector: inside the bounding box
// of the human-labelled grasp rectangles grown by 40 px (the object with board around
// it), the darkest channel (white board: high in all; dark or saturated objects: low
// in one) split by Otsu's threshold; the largest 8-connected dark component [px].
// (The area changes by < 3% for margins 20 to 60 px.)
double otsu_area(const cv::Mat& img, const std::vector<cv::Point2f>& grasps) {
  const cv::Rect box = cv::boundingRect(grasps);
  const int m = 40;
  const cv::Rect roi = cv::Rect(box.x - m, box.y - m, box.width + 2 * m, box.height + 2 * m) & cv::Rect({}, img.size());
  std::vector<cv::Mat> ch;
  cv::split(img(roi), ch);
  const cv::Mat darkest = cv::min(cv::min(ch[0], ch[1]), ch[2]);
  cv::Mat dark, labels, stats, centroids;
  cv::threshold(darkest, dark, 0, 255, cv::THRESH_BINARY_INV | cv::THRESH_OTSU);
  const int n = cv::connectedComponentsWithStats(dark, labels, stats, centroids, 8);
  int best = 0;
  for (int i = 1; i < n; ++i) best = std::max(best, stats.at<int>(i, cv::CC_STAT_AREA));
  return best;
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
  jig::cvio::imwrite(std::string(JIG_TEST_TMP) + "/real_" + c.name + ".png", draw_overlay(img, det, nullptr));
  std::string areas;
  for (const auto& o : det.objects) areas += fmt::format(" {:.0f}", o.area_px);
  std::printf("%s: %zu objects, areas [px]:%s\n", c.name.c_str(), det.objects.size(), areas.c_str());
  bool merged = false;
  for (const auto& w : det.warnings) {
    std::printf("  warning: %s\n", w.c_str());
    merged = merged || w.find("touching objects merged") != std::string::npos;
  }
  EXPECT_EQ(static_cast<int>(det.objects.size()), c.count) << c.name;
  if (c.max_area > 0)
    for (const auto& o : det.objects) {
      if (c.merged_warning.value_or(false) && o.area_px > c.max_area) continue;  // the merged ones
      EXPECT_GE(o.area_px, c.min_area) << c.name << " object " << o.label;
      EXPECT_LE(o.area_px, c.max_area) << c.name << " object " << o.label;
    }
  if (!c.grasps.empty()) {
    const auto grasps = grasp_points(c.grasps);
    ASSERT_GE(grasps.size(), 4u) << c.grasps;
    const double truth = otsu_area(img, grasps);
    for (const auto& o : det.objects) {
      std::printf("  object %d: %.0f px, %.2f of the Otsu area %.0f px\n", o.label, o.area_px, o.area_px / truth, truth);
      EXPECT_GE(o.area_px, c.min_fraction * truth) << c.name << " object " << o.label;
      EXPECT_LE(o.area_px, c.max_fraction * truth) << c.name << " object " << o.label;
    }
  }
  if (c.merged_warning) {
    EXPECT_EQ(merged, *c.merged_warning) << c.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Issue7, RealImage, ::testing::ValuesIn(real_cases(JIG_SHARED_DATASETS)),
                         [](const auto& info) { return info.param.name; });
