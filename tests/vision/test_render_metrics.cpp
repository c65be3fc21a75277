// The ground truth behind the IoU claims: the renderer's coverage equals the
// polygon's area, and the metrics agree with closed-form answers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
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

// Reference: area of the intersection by dense point sampling of random
// (non-convex, star-shaped) polygon pairs.
TEST(Metrics, IoUAgreesWithSampling) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> R(0.5, 1.0), U(-0.6, 0.6);
  auto star = [&](Vec2d c) {
    std::vector<Vec2d> v;
    for (int i = 0; i < 12; ++i) {
      const double r = R(rng), t = i * std::numbers::pi / 6;
      v.push_back({c.x + r * std::cos(t), c.y + r * std::sin(t)});
    }
    return v;
  };
  auto in = [](const std::vector<Vec2d>& poly, Vec2d p) {
    bool r = false;
    for (std::size_t i = 0, n = poly.size(), j = n - 1; i < n; j = i++)
      if ((poly[i].y > p.y) != (poly[j].y > p.y) &&
          p.x < (poly[j].x - poly[i].x) * (p.y - poly[i].y) / (poly[j].y - poly[i].y) + poly[i].x)
        r = !r;
    return r;
  };
  for (int k = 0; k < 30; ++k) {
    const auto a = star({0, 0}), b = star({U(rng), U(rng)});
    int ia = 0, iu = 0;
    const int N = 400;
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) {
        const Vec2d p{-2 + 4.0 * (i + 0.5) / N, -2 + 4.0 * (j + 0.5) / N};
        const bool x = in(a, p), y = in(b, p);
        ia += x && y;
        iu += x || y;
      }
    EXPECT_NEAR(polygon_iou(a, b), static_cast<double>(ia) / iu, 0.01) << k;
  }
}
