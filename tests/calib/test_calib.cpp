// Calibration: homography exact under perspective, bilinear approximate,
// degenerate input refused with clear messages, CALIB files round-trip.
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include "jig/core/opencv_io.hpp"
#include <opencv2/imgproc.hpp>
#include <random>

#include "jig/calib/calibration.hpp"
#include "jig/core/error.hpp"
#include "../common/test_support.hpp"

using jig::Vec2d;
using namespace jig::calib;

namespace {

// A pinhole camera 600 mm above the table, tilted, 1280x800: table mm -> pixel.
struct Camera {
  cv::Matx33d K{1100, 0, 640, 0, 1100, 400, 0, 0, 1};
  cv::Vec3d rvec{0.18, -0.12, 0.05};
  cv::Vec3d tvec{-250, -160, 620};
  std::vector<double> dist;
  Vec2d project(Vec2d p) const {
    std::vector<cv::Point3d> o{{p.x, p.y, 0.0}};
    std::vector<cv::Point2d> i;
    cv::projectPoints(o, rvec, tvec, K, dist, i);
    return {i[0].x, i[0].y};
  }
};

std::vector<PointPair> grid_pairs(const Camera& cam, int n, double x0, double x1, double y0, double y1) {
  std::vector<PointPair> out;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec2d t{x0 + (x1 - x0) * i / (n - 1), y0 + (y1 - y0) * j / (n - 1)};
      out.push_back({cam.project(t), t});
    }
  return out;
}

}  // namespace

// cv::findHomography works in float internally: "exact" means below 1e-4 mm (0.1 um).
constexpr double kExactMm = 1e-4;

TEST(Homography, ExactOnPerspectiveCamera) {
  const Camera cam;
  for (int n : {2, 3}) {  // 4 corners, then a 3x3 grid
    const auto pairs = grid_pairs(cam, n, 0, 400, 0, 250);
    const Calibration c = Calibration::fit(pairs, Model::homography);
    const FitReport r = evaluate(c, pairs);
    EXPECT_LT(r.max_mm, kExactMm) << n;
    // Points that were not used for the fit map exactly too.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> ux(-50, 450), uy(-40, 290);
    double worst = 0, worst_back = 0;
    for (int k = 0; k < 2000; ++k) {
      const Vec2d t{ux(rng), uy(rng)};
      const Vec2d p = cam.project(t);
      worst = std::max(worst, (c.to_table(p) - t).norm());
      worst_back = std::max(worst_back, (c.to_pixel(t) - p).norm());
    }
    EXPECT_LT(worst, kExactMm);
    EXPECT_LT(worst_back, 1e-3);  // [px]
    std::printf("homography n=%zu: fit max residual %.3g mm, held-out max %.3g mm\n", pairs.size(), r.max_mm, worst);
    if (pairs.size() >= 5) {
      ASSERT_TRUE(r.loo_rms_mm.has_value());
      EXPECT_LT(*r.loo_rms_mm, kExactMm);
    }
  }
}

TEST(Homography, NoisyPairsHaveLeaveOneOutError) {
  const Camera cam;
  auto pairs = grid_pairs(cam, 3, 0, 400, 0, 250);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.5);
  for (auto& p : pairs) p.pixel = p.pixel + Vec2d{noise(rng), noise(rng)};
  const Calibration c = Calibration::fit(pairs);
  const FitReport r = evaluate(c, pairs);
  ASSERT_TRUE(r.loo_rms_mm.has_value());
  EXPECT_GT(r.rms_mm, 0.01);
  EXPECT_GT(*r.loo_rms_mm, r.rms_mm);  // held-out error exceeds the fit residual
  EXPECT_LT(*r.loo_rms_mm, 2.0);
  std::printf("noisy 0.5 px: rms %.3f mm, loo rms %.3f mm\n", r.rms_mm, *r.loo_rms_mm);
}

TEST(Bilinear, ExactAtCornersApproximateUnderPerspective) {
  const Camera cam;
  auto pairs = grid_pairs(cam, 2, 0, 400, 0, 250);
  std::swap(pairs[1], pairs[3]);  // any order of the corners is accepted
  const Calibration c = Calibration::fit(pairs, Model::bilinear);
  const FitReport r = evaluate(c, pairs);
  EXPECT_LT(r.max_mm, 1e-9);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(0, 400), uy(0, 250);
  double worst = 0, sum = 0;
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    const Vec2d t{ux(rng), uy(rng)};
    const double e = (c.to_table(cam.project(t)) - t).norm();
    worst = std::max(worst, e);
    sum += e;
  }
  std::printf("bilinear under perspective (400x250 mm quad): mean error %.3f mm, max %.3f mm\n", sum / n, worst);
  RecordProperty("bilinear_max_mm", fmt::format("{:.4f}", worst));
  EXPECT_GT(worst, 0.05);  // only approximate under perspective ...
  EXPECT_LT(worst, 30.0);  // ... but in the right place
}

TEST(Bilinear, InverseRoundTripsOnRandomConvexQuads) {
  // Reference: the forward bilinear map; the quadratic inverse must recover (s, t).
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-30, 30), unit(0, 1);
  int tested = 0;
  for (int k = 0; k < 3000; ++k) {
    const std::array<Vec2d, 4> px{Vec2d{100 + jitter(rng), 100 + jitter(rng)}, Vec2d{500 + jitter(rng), 100 + jitter(rng)},
                                  Vec2d{500 + jitter(rng), 400 + jitter(rng)}, Vec2d{100 + jitter(rng), 400 + jitter(rng)}};
    const std::array<Vec2d, 4> mm{Vec2d{0, 0}, Vec2d{200, 0}, Vec2d{200, 150}, Vec2d{0, 150}};
    std::vector<PointPair> pairs;
    for (int i = 0; i < 4; ++i) pairs.push_back({px[i], mm[i]});
    const Calibration c = Calibration::fit(pairs, Model::bilinear);
    const double s = unit(rng), t = unit(rng);
    const Vec2d p = px[0] * ((1 - s) * (1 - t)) + px[1] * (s * (1 - t)) + px[2] * (s * t) + px[3] * ((1 - s) * t);
    const Vec2d x = c.to_table(p);
    ASSERT_NEAR(x.x, 200 * s, 1e-7) << k;
    ASSERT_NEAR(x.y, 150 * t, 1e-7) << k;
    ++tested;
  }
  EXPECT_EQ(tested, 3000);
}

TEST(Bilinear, PointOutsideQuadIsRefused) {
  const std::vector<PointPair> pairs{{{100, 100}, {0, 0}}, {{500, 110}, {200, 0}}, {{490, 400}, {200, 150}}, {{110, 390}, {0, 150}}};
  const Calibration c = Calibration::fit(pairs, Model::bilinear);
  EXPECT_NO_THROW(c.to_table({300, 250}));
  const std::string m = jig::test::error_of<jig::InputError>([&] { c.to_table({600, 250}); });
  EXPECT_NE(m.find("outside the quad"), std::string::npos) << m;
  EXPECT_NE(m.find("600"), std::string::npos) << m;
}

TEST(Degenerate, ClearErrors) {
  const std::vector<PointPair> ok{{{100, 100}, {0, 0}}, {{500, 110}, {200, 0}}, {{490, 400}, {200, 150}}, {{110, 390}, {0, 150}}};
  auto m = jig::test::error_of<jig::InputError>([&] { Calibration::fit({ok[0], ok[1], ok[2]}); });
  EXPECT_NE(m.find("3 point pairs, need at least 4"), std::string::npos) << m;

  auto collinear = ok;
  collinear[2].pixel = {300, 105};  // between pixels 0 and 1
  for (Model model : {Model::homography, Model::bilinear}) {
    m = jig::test::error_of<jig::InputError>([&] { Calibration::fit(collinear, model); });
    EXPECT_NE(m.find("collinear in the image"), std::string::npos) << m;
    EXPECT_NE(m.find("0, 1, 2"), std::string::npos) << m;
  }
  auto collinear_table = ok;
  collinear_table[3].table = {100, 0};
  m = jig::test::error_of<jig::InputError>([&] { Calibration::fit(collinear_table); });
  EXPECT_NE(m.find("collinear in the table"), std::string::npos) << m;

  auto repeated = ok;
  repeated[3].pixel = repeated[1].pixel;
  m = jig::test::error_of<jig::InputError>([&] { Calibration::fit(repeated); });
  EXPECT_NE(m.find("pairs 1 and 3: repeated pixel"), std::string::npos) << m;
  repeated = ok;
  repeated[2].table = repeated[0].table;
  m = jig::test::error_of<jig::InputError>([&] { Calibration::fit(repeated); });
  EXPECT_NE(m.find("pairs 0 and 2: repeated table point"), std::string::npos) << m;

  auto crossed = ok;
  std::swap(crossed[1].table, crossed[2].table);  // the table quad folds over
  m = jig::test::error_of<jig::InputError>([&] { Calibration::fit(crossed, Model::bilinear); });
  EXPECT_NE(m.find("do not form a convex quad"), std::string::npos) << m;

  m = jig::test::error_of<jig::InputError>([&] { Calibration::fit({ok[0], ok[1], ok[2], ok[3], {{300, 300}, {100, 75}}}, Model::bilinear); });
  EXPECT_NE(m.find("need exactly 4"), std::string::npos) << m;

  std::vector<PointPair> line5;
  for (int i = 0; i < 5; ++i) line5.push_back({{100.0 + 50 * i, 100.0 + 20 * i}, {10.0 * i, 3.0 * i * i}});
  m = jig::test::error_of<jig::InputError>([&] { Calibration::fit(line5); });
  EXPECT_NE(m.find("general position"), std::string::npos) << m;

  auto nan = ok;
  nan[1].pixel.x = std::nan("");
  m = jig::test::error_of<jig::InputError>([&] { Calibration::fit(nan); });
  EXPECT_NE(m.find("pair 1: value not finite"), std::string::npos) << m;
}

TEST(CalibFile, RoundTripAndBadFiles) {
  const Camera cam;
  const auto pairs = grid_pairs(cam, 3, 0, 400, 0, 250);
  const std::filesystem::path dir = std::filesystem::path(JIG_TEST_TMP) / "calib_files";
  std::filesystem::create_directories(dir);
  for (Model model : {Model::homography, Model::bilinear}) {
    const auto use = model == Model::bilinear ? grid_pairs(cam, 2, 0, 400, 0, 250) : pairs;
    const Calibration c = Calibration::fit(use, model);
    save(dir / "c.json", c);
    const Calibration d = load(dir / "c.json");
    EXPECT_EQ(d.model(), model);
    for (const auto& p : pairs) EXPECT_LT((d.to_table(p.pixel) - c.to_table(p.pixel)).norm(), 1e-9);
  }
  {
    std::ofstream(dir / "v2.json") << R"({"format": "jig-calib/2", "model": "homography", "pairs": []})";
    const auto m = jig::test::error_of<jig::InputError>([&] { load(dir / "v2.json"); });
    EXPECT_NE(m.find("v2.json"), std::string::npos) << m;
    EXPECT_NE(m.find("jig-calib/2"), std::string::npos) << m;
  }
  {
    std::ofstream(dir / "corrupt.json") << R"({"format": "jig-calib/1", "model": )";
    const auto m = jig::test::error_of<jig::InputError>([&] { load(dir / "corrupt.json"); });
    EXPECT_NE(m.find("corrupt.json: not JSON"), std::string::npos) << m;
  }
  {
    const auto m = jig::test::error_of<jig::InputError>([&] { load(dir / "missing.json"); });
    EXPECT_NE(m.find("missing.json: cannot read"), std::string::npos) << m;
  }
  {
    std::ofstream(dir / "points.json") << R"({"pairs": [[[1, 2], [3, 4]], [[5, 6]]]})";
    const auto m = jig::test::error_of<jig::InputError>([&] { read_point_pairs(dir / "points.json"); });
    EXPECT_NE(m.find("pairs[1]"), std::string::npos) << m;
  }
}

// Checkerboards rendered through a camera with barrel distortion: the fitted
// lens model makes the planar homography exact again.
TEST(Lens, CheckerboardRemovesDistortion) {
  const int cols = 9, rows = 6;
  const double sq = 25.0;
  const cv::Size size(640, 480);
  const cv::Matx33d K{560, 0, 320, 0, 560, 240, 0, 0, 1};
  const std::vector<double> dist{-0.25, 0.08, 0, 0, 0};
  // Board image: 11x8 squares (10x7 inner corners would be 10 x 7; we want 9x6), 40 px per square.
  const int ppsq = 40;
  cv::Mat board((rows + 1) * ppsq + 2 * ppsq, (cols + 1) * ppsq + 2 * ppsq, CV_8U, cv::Scalar(255));
  for (int r = 0; r < rows + 1; ++r)
    for (int c = 0; c < cols + 1; ++c)
      if ((r + c) % 2 == 0) cv::rectangle(board, cv::Rect(ppsq + c * ppsq, ppsq + r * ppsq, ppsq, ppsq), 0, cv::FILLED);
  // Board pixel (bx, by) <-> board mm ((bx - 2 ppsq)/ppsq * sq, ...): first inner corner at (2 ppsq, 2 ppsq).
  const std::filesystem::path dir = std::filesystem::path(JIG_TEST_TMP) / "lens";
  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> files;
  const std::vector<std::pair<cv::Vec3d, cv::Vec3d>> poses{
      {{0.1, -0.2, 0.0}, {-110, -70, 420}}, {{-0.3, 0.1, 0.1}, {-100, -60, 450}}, {{0.25, 0.25, -0.1}, {-120, -80, 480}},
      {{0.0, 0.0, 0.3}, {-90, -90, 400}},   {{-0.2, -0.3, 0.0}, {-80, -50, 440}}, {{0.35, 0.0, 0.0}, {-100, -30, 430}}};
  // Undistorted normalised coordinates of every output pixel.
  std::vector<cv::Point2f> pix;
  for (int v = 0; v < size.height; ++v)
    for (int u = 0; u < size.width; ++u) pix.emplace_back(static_cast<float>(u), static_cast<float>(v));
  std::vector<cv::Point2f> und;
  cv::undistortPoints(pix, und, K, dist);
  for (std::size_t k = 0; k < poses.size(); ++k) {
    cv::Matx33d R;
    cv::Rodrigues(poses[k].first, R);
    const cv::Vec3d t = poses[k].second;
    // Plane z=0: ray (x, y, 1) hits board point solving [r1 r2 t] [X Y 1]^T ~ (x, y, 1).
    const cv::Matx33d M{R(0, 0), R(0, 1), t[0], R(1, 0), R(1, 1), t[1], R(2, 0), R(2, 1), t[2]};
    const cv::Matx33d Minv = M.inv();
    cv::Mat mapx(size, CV_32F), mapy(size, CV_32F);
    for (int i = 0; i < size.area(); ++i) {
      const cv::Vec3d b = Minv * cv::Vec3d(und[i].x, und[i].y, 1.0);
      const double X = b[0] / b[2], Y = b[1] / b[2];  // [mm]
      mapx.at<float>(i) = static_cast<float>(X / sq * ppsq + 2 * ppsq);
      mapy.at<float>(i) = static_cast<float>(Y / sq * ppsq + 2 * ppsq);
    }
    cv::Mat img;
    cv::remap(board, img, mapx, mapy, cv::INTER_LINEAR, cv::BORDER_CONSTANT, 255);
    files.push_back(dir / fmt::format("board{}.png", k));
    jig::cvio::imwrite(files.back().string(), img);
  }
  std::vector<std::string> warnings;
  const LensDistortion lens = calibrate_lens(files, cols, rows, sq, &warnings);
  for (const auto& w : warnings) std::printf("warning: %s\n", w.c_str());
  std::printf("lens: rms %.3f px, k1 %.3f (true -0.25), fx %.1f (true 560)\n", lens.rms_px, lens.coefficients[0],
              lens.camera_matrix[0]);
  EXPECT_LT(lens.rms_px, 0.5);
  EXPECT_NEAR(lens.coefficients[0], -0.25, 0.05);

  // A table seen through the same distorted camera: homography alone vs with lens.
  Camera cam;
  cam.K = K;
  cam.dist = dist;
  cam.rvec = {0.1, -0.05, 0.0};
  cam.tvec = {-150, -110, 500};
  const auto pairs = grid_pairs(cam, 5, 0, 300, 0, 220);
  Calibration plain = Calibration::fit(pairs);
  const double err_plain = evaluate(plain, pairs).max_mm;
  const Calibration corrected = Calibration::fit(pairs, Model::homography, lens);
  const double err_lens = evaluate(corrected, pairs).max_mm;
  std::printf("table residual max: homography only %.3f mm, with lens %.3f mm\n", err_plain, err_lens);
  EXPECT_GT(err_plain, 0.5);
  EXPECT_LT(err_lens, 0.3);
  // to_pixel inverts to_table with distortion.
  for (const auto& p : pairs) EXPECT_LT((corrected.to_pixel(corrected.to_table(p.pixel)) - p.pixel).norm(), 1e-3);
}
