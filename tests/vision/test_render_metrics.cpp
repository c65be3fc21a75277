// The ground truth behind the IoU claims: the renderer's coverage equals the
// polygon's area, and the metrics agree with closed-form answers.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "jig/vision/metrics.hpp"
#include "jig/vision/render.hpp"

using namespace jig;
using namespace jig::vision;

TEST(Render, CoverageEqualsPolygonArea) {
  RenderParams p;
  p.gradient = p.vignette = p.shadow_strength = p.blur_px = p.noise = 0.0;
  p.sheet_bgr = {0, 0, 0};
  const RenderObject o{"r", rectangle({250, 160}, 25, 60, 0.35), {0, 0, 250}, 0.0};
  const cv::Mat img = render({o}, p);
  // Red channel = 250 * coverage (rounded): sum over pixels ~ 250 * area [px^2].
  double sum = 0;
  for (int i = 0; i < img.rows * img.cols; ++i) sum += img.at<cv::Vec3b>(i)[2] / 250.0;
  std::vector<Vec2d> px;
  for (const auto& q : o.polygon_mm) px.push_back(p.camera.project(q));
  double area = 0;
  for (std::size_t i = 0; i < px.size(); ++i) area += px[i].cross(px[(i + 1) % px.size()]);
  area = std::abs(area) / 2;
  std::printf("coverage sum %.1f px^2, polygon area %.1f px^2\n", sum, area);
  EXPECT_NEAR(sum / area, 1.0, 0.003);
  // The object sits where the homography says: coverage centroid vs the projected polygon's centroid.
  double cx = 0, cy = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const double a = img.at<cv::Vec3b>(y, x)[2] / 250.0;
      cx += a * x, cy += a * y;
    }
  Vec2d c{};
  double a6 = 0;
  for (std::size_t i = 0; i < px.size(); ++i) {
    const Vec2d u = px[i], v = px[(i + 1) % px.size()];
    const double w = u.cross(v);
    a6 += 3 * w;
    c = c + (u + v) * w;
  }
  c = c * (1.0 / a6);
  EXPECT_NEAR(cx / sum, c.x, 0.05);
  EXPECT_NEAR(cy / sum, c.y, 0.05);
}

TEST(Metrics, ClosedFormIoUAndHausdorff) {
  const std::vector<Vec2d> a{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> U(-3, 3);
  for (int k = 0; k < 200; ++k) {
    const double dx = U(rng), dy = U(rng);
    std::vector<Vec2d> b;
    for (const auto& q : a) b.push_back({q.x + dx, q.y + dy});
    const double inter = (10 - std::abs(dx)) * (10 - std::abs(dy));
    ASSERT_NEAR(polygon_iou(a, b), inter / (200 - inter), 1e-9);
    // A translated square: between max(|dx|, |dy|) (edge to parallel edge) and |d|.
    const double h = boundary_hausdorff(a, b, 0.01);
    ASSERT_GE(h, std::max(std::abs(dx), std::abs(dy)) - 0.01);
    ASSERT_LE(h, std::hypot(dx, dy) + 1e-9);
  }
  // Concentric squares 10 and 12 wide: Hausdorff 1 (edges), IoU 100/144.
  const std::vector<Vec2d> c{{-1, -1}, {11, -1}, {11, 11}, {-1, 11}};
  EXPECT_NEAR(boundary_hausdorff(a, c), std::sqrt(2.0), 0.02);  // corners are sqrt(2) apart
  EXPECT_NEAR(polygon_iou(a, c), 100.0 / 144.0, 1e-12);
}
