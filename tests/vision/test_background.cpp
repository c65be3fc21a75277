// Background model, foreground, components, normals, warnings.
#include <numbers>
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/background_segm.hpp>
#include <numeric>
#include <random>

#include "jig/core/error.hpp"
#include "jig/vision/background.hpp"
#include "jig/vision/detect.hpp"
#include "jig/vision/render.hpp"
#include "../common/test_support.hpp"

using namespace jig;
using namespace jig::vision;
using jig::test::error_of;

namespace {

// Pixels from a known Gaussian (seeded), as an image.
cv::Mat gaussian_pixels(int n, cv::Vec3d mean, cv::Matx33d L, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0, 1);
  cv::Mat img(1, n, CV_8UC3);
  for (int i = 0; i < n; ++i) {
    const cv::Vec3d z(N(rng), N(rng), N(rng));
    const cv::Vec3d v = mean + L * z;
    img.at<cv::Vec3b>(0, i) = cv::Vec3b(cv::saturate_cast<uchar>(v[0]), cv::saturate_cast<uchar>(v[1]), cv::saturate_cast<uchar>(v[2]));
  }
  return img;
}

const std::string kTmp = JIG_TEST_TMP;

}  // namespace

TEST(Background, FitsTheGaussianOfTheHistogram) {
  const cv::Vec3d mean(60, 150, 50);
  const cv::Matx33d L(6, 0, 0, 3, 10, 0, 1, 2, 4);  // covariance L L^T
  const BackgroundModel m = BackgroundModel::learn({gaussian_pixels(200000, mean, L, 1)}, {}, 32);
  const cv::Matx33d C = L * L.t();
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(m.mean()[a], mean[a], 0.3) << a;
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(m.covariance()(a, b) - (a == b ? kVarianceFloor : 0), C(a, b) + (a == b ? 1.0 / 12 : 0), 1.5) << a << b;
  }
  EXPECT_EQ(m.pixel_count(), 200000);
}

// Fast path (per-bin decision + shifts) against a per-pixel brute force.
TEST(Background, ForegroundMatchesBruteForceReference) {
  std::mt19937 rng(2);
  std::uniform_int_distribution<int> U(0, 255);
  for (int bins : {32, 24, 16}) {
    const BackgroundModel m = BackgroundModel::learn({gaussian_pixels(50000, {80, 160, 70}, {8, 0, 0, 4, 12, 0, 2, 3, 6}, 3)}, {}, bins);
    cv::Mat img(100, 100, CV_8UC3);
    for (int i = 0; i < img.rows * img.cols; ++i) {
      // Half near the background colour, half anywhere.
      cv::Vec3b& p = img.at<cv::Vec3b>(i);
      if (i % 2) p = cv::Vec3b(U(rng), U(rng), U(rng));
      else p = cv::Vec3b(cv::saturate_cast<uchar>(80 + U(rng) % 61 - 30), cv::saturate_cast<uchar>(160 + U(rng) % 61 - 30),
                         cv::saturate_cast<uchar>(70 + U(rng) % 61 - 30));
    }
    for (double sigma : {2.0, 4.0, 20.0}) {
      const cv::Mat fg = m.foreground(img, sigma);
      const cv::Matx33d Ci = m.covariance().inv();
      const double w = 256.0 / bins;
      int differ = 0, fg_count = 0;
      for (int i = 0; i < img.rows * img.cols; ++i) {
        const cv::Vec3b p = img.at<cv::Vec3b>(i);
        cv::Vec3d c;
        for (int k = 0; k < 3; ++k) c[k] = (std::floor(p[k] / w) + 0.5) * w - 0.5 - m.mean()[k];
        const double d2 = (c.t() * Ci * c)(0);
        const bool ref = std::exp(-0.5 * d2) < std::exp(-0.5 * sigma * sigma);
        differ += ref != (fg.at<uchar>(i) != 0);
        fg_count += ref;
      }
      EXPECT_EQ(differ, 0) << "bins " << bins << " sigma " << sigma;
      EXPECT_GT(fg_count, 100);
      EXPECT_LT(fg_count, img.rows * img.cols);
    }
  }
}

TEST(Background, SaveLoadAndBadFiles) {
  RenderParams p;
  const cv::Mat bg = render({}, p);
  const BackgroundModel m = BackgroundModel::learn({bg}, {});
  m.save(kTmp + "/bg.yml");
  const BackgroundModel r = BackgroundModel::load(kTmp + "/bg.yml");
  EXPECT_EQ(r.bins(), m.bins());
  const cv::Mat img = render({{"r", rectangle({250, 160}, 40, 30, 0.2), {30, 30, 200}, 0.0}}, p);
  EXPECT_EQ(cv::countNonZero(r.foreground(img, 4) != m.foreground(img, 4)), 0);

  // Another format version.
  {
    std::ifstream in(kTmp + "/bg.yml");
    std::string text((std::istreambuf_iterator<char>(in)), {});
    const auto at = text.find("format_version: 2");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 17, "format_version: 3");
    std::ofstream(kTmp + "/bg_v3.yml") << text;
  }
  auto msg = error_of<InputError>([&] { BackgroundModel::load(kTmp + "/bg_v3.yml"); });
  EXPECT_NE(msg.find("bg_v3.yml: background model format version 3, this jig reads versions 1 to 2"), std::string::npos) << msg;
  std::ofstream(kTmp + "/bg_corrupt.yml") << "%YAML:1.0\njig_background_model: {format_version: 1, bins: [";
  msg = error_of<InputError>([&] { BackgroundModel::load(kTmp + "/bg_corrupt.yml"); });
  EXPECT_NE(msg.find("bg_corrupt.yml: not a readable background model"), std::string::npos) << msg;
  std::ofstream(kTmp + "/bg_other.yml") << "%YAML:1.0\n---\nsomething: 3\n";
  msg = error_of<InputError>([&] { BackgroundModel::load(kTmp + "/bg_other.yml"); });
  EXPECT_NE(msg.find("not a jig background model"), std::string::npos) << msg;
  msg = error_of<InputError>([&] { BackgroundModel::load(kTmp + "/missing.yml"); });
  EXPECT_NE(msg.find("missing.yml: background model file not found"), std::string::npos) << msg;
}

TEST(Background, LearnErrors) {
  const cv::Mat img(80, 100, CV_8UC3, cv::Scalar(50, 150, 60));
  auto msg = error_of<InputError>([&] { BackgroundModel::learn({img}, {cv::Mat(40, 50, CV_8U, cv::Scalar(255))}); });
  EXPECT_NE(msg.find("size 50x40 differs from image 0 size 100x80"), std::string::npos) << msg;
  msg = error_of<InputError>([&] { BackgroundModel::learn({img}, {cv::Mat(80, 100, CV_8U, cv::Scalar(0))}); });
  EXPECT_NE(msg.find("only 0 background pixels"), std::string::npos) << msg;
  msg = error_of<InputError>([&] { BackgroundModel::learn({img}, {}, 2); });
  EXPECT_NE(msg.find("bins 2 not in [4, 128]"), std::string::npos) << msg;
}

// Unlike MOG2, the model does not adapt: a still object stays foreground.
TEST(Background, StillObjectDoesNotFadeUnlikeMog2) {
  RenderParams p;
  p.camera.width = 320, p.camera.height = 200, p.camera.focal_px = 350;
  const cv::Mat bg = render({}, p);
  const cv::Mat img = render({{"r", rectangle({250, 160}, 80, 60, 0.2), {30, 30, 200}, 0.0}}, p);
  const BackgroundModel m = BackgroundModel::learn({bg}, {});
  auto mog = cv::createBackgroundSubtractorMOG2(100, 16, false);
  cv::Mat fg;
  for (int i = 0; i < 5; ++i) mog->apply(bg, fg, 0.2);
  int first = 0, last = 0;
  for (int i = 0; i < 60; ++i) {
    mog->apply(img, fg, 0.1);
    if (i == 0) first = cv::countNonZero(fg);
    last = cv::countNonZero(fg);
  }
  const int ours = cv::countNonZero(m.foreground(img, 4));
  std::printf("object pixels: ours %d; MOG2 first frame %d, after 60 frames %d\n", ours, first, last);
  EXPECT_GT(first, ours / 2);
  EXPECT_LT(last, first / 10);
  // Ours against the object's own area in the image: the rectangle's corners
  // projected by the camera (shoelace area). All of it is foreground except at most
  // half a pixel of the anti-aliased rim; beyond it come the blurred rim and the
  // shadow (3 mm offset, 3 mm blur: about 2 px at this scale) on the sheet, so at
  // most 3 px times the perimeter more (measured: 2221 against 1834 + 3 * 173).
  std::vector<cv::Point2f> corners;
  for (const Vec2d& t : rectangle({250, 160}, 80, 60, 0.2)) {
    const Vec2d q = p.camera.project(t);
    corners.emplace_back(static_cast<float>(q.x), static_cast<float>(q.y));
  }
  const double area = cv::contourArea(corners), perimeter = cv::arcLength(corners, true);
  std::printf("object area %.0f px, perimeter %.0f px\n", area, perimeter);
  EXPECT_GT(area, 1000);  // the object is large against its rim
  EXPECT_GE(ours, area - 0.5 * perimeter);
  EXPECT_LE(ours, area + 3.0 * perimeter);
}

// Exact count: a background of the model's mean colour with N pixels painted a
// colour far from it (magenta against green, > 20 sigma): exactly N foreground.
TEST(Background, ForegroundCountsPaintedPixelsExactly) {
  const BackgroundModel m = BackgroundModel::learn({gaussian_pixels(50000, {80, 160, 70}, {8, 0, 0, 4, 12, 0, 2, 3, 6}, 5)}, {});
  std::mt19937 rng(6);
  for (int n : {0, 1, 137, 2500}) {
    cv::Mat img(100, 100, CV_8UC3, cv::Scalar(80, 160, 70));
    std::vector<int> cells(static_cast<std::size_t>(img.rows * img.cols));
    std::iota(cells.begin(), cells.end(), 0);
    std::shuffle(cells.begin(), cells.end(), rng);
    for (int i = 0; i < n; ++i) img.at<cv::Vec3b>(cells[static_cast<std::size_t>(i)]) = cv::Vec3b(250, 10, 250);
    for (double sigma : {2.0, 4.0, 8.0}) EXPECT_EQ(cv::countNonZero(m.foreground(img, sigma)), n) << "n " << n << " sigma " << sigma;
  }
}

TEST(Detect, NormalsFromMaskGradientAndPolygonAgree) {
  RenderParams p;
  const std::vector<RenderObject> objs{{"r", rectangle({250, 160}, 60, 30, 0.3), {30, 30, 200}, 0.0}};
  const BackgroundModel m = BackgroundModel::learn({render({}, p)}, {});
  const auto cal = calib::Calibration::fit(calibration_pairs(p.camera, 3, 0, 500, 0, 320));
  const cv::Mat img = render(objs, p);
  DetectParams dp;
  const Detection det = detect(img, m, &cal, dp);
  ASSERT_EQ(det.objects.size(), 1u);
  const auto& o = det.objects[0];
  const cv::Mat mask = det.labels == o.label;
  const auto ng = contour_normals(o.contour_px, mask, NormalSource::mask_gradient);
  const auto np = contour_normals(o.contour_px, mask, NormalSource::polygon);
  ASSERT_EQ(ng.size(), o.contour_px.size());
  int compared = 0, agree = 0, outward = 0;
  for (std::size_t i = 0; i < ng.size(); ++i) {
    EXPECT_NEAR(ng[i].norm(), 1.0, 1e-6);
    const Vec2d q = o.contour_px[i] + ng[i] * 3.0;
    const int u = static_cast<int>(std::lround(q.x)), v = static_cast<int>(std::lround(q.y));
    outward += mask.at<uchar>(v, u) == 0;
    // Polygon normals of a sub-pixel contour are noisy point to point; compare smoothed.
    Vec2d s{};
    for (int k = -4; k <= 4; ++k) s = s + np[(i + ng.size() + k) % ng.size()];
    if (s.norm() == 0) continue;
    s = s * (1.0 / s.norm());
    ++compared;
    agree += s.dot(ng[i]) > std::cos(20.0 * std::numbers::pi / 180);
  }
  EXPECT_GE(outward, static_cast<int>(0.98 * ng.size()));
  EXPECT_GE(agree, static_cast<int>(0.9 * compared));
  std::printf("normals: %d/%zu outward, %d/%d within 20 deg of the polygon's\n", outward, ng.size(), agree, compared);
}

TEST(Detect, TouchingObjectsWarnNoForegroundWarns) {
  RenderParams p;
  const BackgroundModel m = BackgroundModel::learn({render({}, p)}, {});
  const auto cal = calib::Calibration::fit(calibration_pairs(p.camera, 3, 0, 500, 0, 320));
  // Two discs (as 64-gons) touching at a narrow neck, and one alone.
  auto disc = [](Vec2d c, double r) {
    std::vector<Vec2d> v;
    for (int i = 0; i < 64; ++i) v.push_back({c.x + r * std::cos(i * std::numbers::pi / 32), c.y + r * std::sin(i * std::numbers::pi / 32)});
    return v;
  };
  const cv::Mat img = render({{"d1", disc({150, 160}, 20), {30, 30, 200}, 0.0},
                              {"d2", disc({189.97, 160}, 20), {30, 30, 200}, 0.0},
                              {"d3", disc({350, 160}, 20), {30, 30, 200}, 0.0}},
                             p);
  const Detection det = detect(img, m, &cal);
  EXPECT_EQ(det.objects.size(), 2u);
  int merged = 0;
  for (const auto& w : det.warnings) merged += w.find("2 touching objects merged") != std::string::npos;
  EXPECT_EQ(merged, 1);

  const Detection none = detect(render({}, p), m, &cal);
  EXPECT_TRUE(none.objects.empty());
  ASSERT_EQ(none.warnings.size(), 1u);
  EXPECT_NE(none.warnings[0].find("no foreground"), std::string::npos) << none.warnings[0];

  DetectParams bad;
  bad.region = cv::Mat(10, 10, CV_8U, cv::Scalar(255));
  const auto msg = error_of<InputError>([&] { detect(img, m, &cal, bad); });
  EXPECT_NE(msg.find("region mask is 10x10, the image is 1280x800"), std::string::npos) << msg;
}
