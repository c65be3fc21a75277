#pragma once
// Test support: a pinhole camera with radial distortion in closed form, and a
// renderer of a chessboard printed on a sheet lying on the table, seen through
// it. Written here without OpenCV's projection code, so that it is an oracle
// independent of what the calibration uses.
//
// Camera model (the same family as OpenCV's, k1 only): table point p (z = 0)
// -> camera X_c = R p + t -> x = X/Z, y = Y/Z -> distorted (x, y)(1 + k1 r^2),
// r^2 = x^2 + y^2 -> pixel (f x_d + cx, f y_d + cy). The inverse solves
// r_d = r (1 + k1 r^2) for r by Newton's method (to 1e-14).
#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "jig/calib/board.hpp"
#include "jig/core/types.hpp"

namespace jig::test {

struct SimCamera {
  int width = 640, height = 480;
  double f = 610, cx = 320, cy = 240, k1 = 0.0;
  std::array<double, 9> R{1, 0, 0, 0, -1, 0, 0, 0, -1};  // camera <- table, row-major
  std::array<double, 3> t{0, 0, 500};                    // [mm]

  // Camera at C [mm] looking at table point T, its image x axis near direction `yaw` [rad] on the table.
  static SimCamera looking_at(std::array<double, 3> C, Vec2d T, double yaw) {
    SimCamera c;
    std::array<double, 3> z{T.x - C[0], T.y - C[1], -C[2]};
    const double nz = std::sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
    for (auto& v : z) v /= nz;
    std::array<double, 3> a{std::cos(yaw), std::sin(yaw), 0.0};
    const double az = a[0] * z[0] + a[1] * z[1] + a[2] * z[2];
    std::array<double, 3> x{a[0] - az * z[0], a[1] - az * z[1], a[2] - az * z[2]};
    const double nx = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    for (auto& v : x) v /= nx;
    const std::array<double, 3> y{z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]};
    c.R = {x[0], x[1], x[2], y[0], y[1], y[2], z[0], z[1], z[2]};
    for (int i = 0; i < 3; ++i) c.t[i] = -(c.R[3 * i] * C[0] + c.R[3 * i + 1] * C[1] + c.R[3 * i + 2] * C[2]);
    return c;
  }

  Vec2d project(Vec2d p) const {
    const double X = R[0] * p.x + R[1] * p.y + t[0], Y = R[3] * p.x + R[4] * p.y + t[1], Z = R[6] * p.x + R[7] * p.y + t[2];
    const double x = X / Z, y = Y / Z, d = 1 + k1 * (x * x + y * y);
    return {f * x * d + cx, f * y * d + cy};
  }

  // Pixel -> table point (z = 0).
  Vec2d back_project(Vec2d px) const {
    const double xd = (px.x - cx) / f, yd = (px.y - cy) / f, rd = std::sqrt(xd * xd + yd * yd);
    double r = rd;
    for (int it = 0; it < 30 && k1 != 0.0; ++it) {
      const double g = r * (1 + k1 * r * r) - rd, dg = 1 + 3 * k1 * r * r;
      const double step = g / dg;
      r -= step;
      if (std::abs(step) < 1e-15) break;
    }
    const double s = rd > 0 ? r / rd : 1.0;
    const double x = xd * s, y = yd * s;
    // Ray d_c = (x, y, 1); table point: C + lambda R^T d_c with z = 0.
    const double dx = R[0] * x + R[3] * y + R[6], dy = R[1] * x + R[4] * y + R[7], dz = R[2] * x + R[5] * y + R[8];
    const double Cx = -(R[0] * t[0] + R[3] * t[1] + R[6] * t[2]), Cy = -(R[1] * t[0] + R[4] * t[1] + R[7] * t[2]),
                 Cz = -(R[2] * t[0] + R[5] * t[1] + R[8] * t[2]);
    const double lambda = -Cz / dz;
    return {Cx + lambda * dx, Cy + lambda * dy};
  }
};

// The table seen from above: a white sheet [0, sheet.x] x [0, sheet.y] mm on a
// darker table, the chessboard printed on it at board.origin_W / angle_rad
// (its frame as jig/calib/board.hpp defines it: the black corner squares on the
// side with an odd number of squares, at y_B < 0).
struct SheetScene {
  Vec2d sheet{300, 220};
  calib::Board board;
  int odd() const { return board.squares_w % 2 == 1 ? board.squares_w : board.squares_h; }
  int even() const { return board.squares_w % 2 == 1 ? board.squares_h : board.squares_w; }
  // Instead of the chessboard drawn here: a picture of the board (calib::draw_board,
  // its origin 2 squares from the left and the bottom), nearest pixel.
  const calib::GreyImage* picture = nullptr;
  double picture_px_per_mm = 0;
  // Grey level at table point p.
  double grey(Vec2d p) const {
    if (p.x < 0 || p.y < 0 || p.x > sheet.x || p.y > sheet.y) return 70.0;
    const double c = std::cos(board.angle_rad), s = std::sin(board.angle_rad);
    const Vec2d d = p - board.origin_W;
    const double xb = c * d.x + s * d.y, yb = -s * d.x + c * d.y;
    const double q = board.square_mm;
    if (picture) {
      const int tx = static_cast<int>(std::floor((xb + 2 * q) * picture_px_per_mm));
      const int ty = picture->height - 1 - static_cast<int>(std::floor((yb + 2 * q) * picture_px_per_mm));
      if (tx < 0 || ty < 0 || tx >= picture->width || ty >= picture->height) return 225.0;
      return 25.0 + (215.0 - 25.0) * picture->pixels[static_cast<std::size_t>(ty) * picture->width + tx] / 255.0;
    }
    const int ix = static_cast<int>(std::floor(xb / q)), iy = static_cast<int>(std::floor(yb / q));
    if (ix < -1 || iy < -1 || ix > odd() - 2 || iy > even() - 2) return 225.0;
    return ((ix + iy) % 2 == 0) ? 25.0 : 215.0;  // square (-1, -1) black
  }
  // Every inner corner's table point, and the board's own frame points.
  std::vector<Vec2d> corners_W() const {
    std::vector<Vec2d> out;
    const double c = std::cos(board.angle_rad), s = std::sin(board.angle_rad), q = board.square_mm;
    for (int j = 0; j <= even() - 2; ++j)
      for (int i = 0; i <= odd() - 2; ++i)
        out.push_back(board.origin_W + Vec2d{c * i * q - s * j * q, s * i * q + c * j * q});
    return out;
  }
};

// Renders the scene: 2x2 samples per pixel (box filter), a lighting gradient,
// Gaussian blur (sigma px) and Gaussian noise (sd grey levels), seeded.
inline cv::Mat render(const SimCamera& cam, const SheetScene& scene, double blur_sigma, double noise_sd, unsigned seed) {
  cv::Mat img(cam.height, cam.width, CV_32F);
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      double sum = 0;
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) sum += scene.grey(cam.back_project({u - 0.25 + 0.5 * a, v - 0.25 + 0.5 * b}));
      const double light = 0.85 + 0.15 * (u + v) / (cam.width + cam.height);
      img.at<float>(v, u) = static_cast<float>(sum / 4.0 * light);
    }
  if (blur_sigma > 0) cv::GaussianBlur(img, img, cv::Size(0, 0), blur_sigma);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise_sd);
  for (int i = 0; i < img.rows * img.cols; ++i) img.at<float>(i) += static_cast<float>(n(rng));
  cv::Mat out;
  img.convertTo(out, CV_8U);  // saturates
  return out;
}

}  // namespace jig::test
