#include "jig/vision/render.hpp"

#include <fmt/core.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "jig/core/error.hpp"
#include "jig/geometry/polygon.hpp"

namespace jig::vision {
namespace {

cv::Matx33d rot_x(double a) { return {1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a)}; }
cv::Matx33d rot_y(double a) { return {std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a)}; }
cv::Matx33d rot_z(double a) { return {std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1}; }

Vec2d apply_h(const std::array<double, 9>& H, Vec2d p) {
  const double w = H[6] * p.x + H[7] * p.y + H[8];
  return {(H[0] * p.x + H[1] * p.y + H[2]) / w, (H[3] * p.x + H[4] * p.y + H[5]) / w};
}

std::vector<Vec2d> transform(const std::vector<Vec2d>& local, Vec2d c, double a) {
  const double cs = std::cos(a), sn = std::sin(a);
  std::vector<Vec2d> out;
  for (const auto& p : local) out.push_back({c.x + cs * p.x - sn * p.y, c.y + sn * p.x + cs * p.y});
  return out;
}

// Smooth random field in [-1, 1] of the given size.
cv::Mat smooth_noise(cv::Size size, cv::RNG& rng, int cell) {
  const cv::Size small(std::max(2, size.width / cell + 2), std::max(2, size.height / cell + 2));
  cv::Mat s(small, CV_32F);
  rng.fill(s, cv::RNG::UNIFORM, -1.0, 1.0);
  cv::Mat big;
  cv::resize(s, big, size, 0, 0, cv::INTER_CUBIC);
  return big;
}

}  // namespace

std::array<double, 9> CameraModel::pixel_from_table() const {
  const cv::Matx33d R0(1, 0, 0, 0, -1, 0, 0, 0, -1);  // nadir: camera x = table x, camera y = -table y
  const cv::Matx33d R = rot_z(roll) * rot_x(tilt_x) * rot_y(tilt_y) * R0;
  // Optical axis through the look-at point; camera `height_mm` above the table.
  const cv::Vec3d axis = R.t() * cv::Vec3d(0, 0, 1);  // world direction of the optical axis (z < 0)
  const cv::Vec3d C = cv::Vec3d(look_at_mm.x, look_at_mm.y, 0.0) - axis * (height_mm / -axis[2]);
  const cv::Vec3d t = -(R * C);
  const cv::Matx33d K(focal_px, 0, (width - 1) / 2.0, 0, focal_px, (height - 1) / 2.0, 0, 0, 1);
  const cv::Matx33d M(R(0, 0), R(0, 1), t[0], R(1, 0), R(1, 1), t[1], R(2, 0), R(2, 1), t[2]);
  const cv::Matx33d H = K * M;
  std::array<double, 9> out{};
  for (int i = 0; i < 9; ++i) out[static_cast<std::size_t>(i)] = H(i / 3, i % 3) / H(2, 2);
  return out;
}

Vec2d CameraModel::project(Vec2d p) const { return apply_h(pixel_from_table(), p); }

std::vector<calib::PointPair> calibration_pairs(const CameraModel& cam, int n, double x0, double x1, double y0, double y1) {
  std::vector<calib::PointPair> out;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec2d t{x0 + (x1 - x0) * i / (n - 1), y0 + (y1 - y0) * j / (n - 1)};
      out.push_back({cam.project(t), t});
    }
  return out;
}

cv::Mat coverage(const std::vector<Vec2d>& polygon_mm, const CameraModel& camera, int supersample) {
  const auto H = camera.pixel_from_table();
  const int S = std::max(1, supersample);
  constexpr int kShift = 8;
  std::vector<cv::Point> pts;
  for (const auto& q : polygon_mm) {
    const Vec2d v = apply_h(H, q);
    pts.emplace_back(static_cast<int>(std::lround(((v.x + 0.5) * S - 0.5) * (1 << kShift))),
                     static_cast<int>(std::lround(((v.y + 0.5) * S - 0.5) * (1 << kShift))));
  }
  cv::Mat big = cv::Mat::zeros(camera.height * S, camera.width * S, CV_8U);
  cv::fillPoly(big, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(255), cv::LINE_8, kShift);
  cv::Mat cov;
  big.convertTo(big, CV_32F, 1.0 / 255.0);
  cv::resize(big, cov, {camera.width, camera.height}, 0, 0, cv::INTER_AREA);
  return cov;
}

cv::Mat render(const std::vector<RenderObject>& objects, const RenderParams& p) {
  const int W = p.camera.width, Hh = p.camera.height;
  const auto H = p.camera.pixel_from_table();
  const int S = std::max(1, p.supersample);
  cv::RNG rng(p.seed);
  const cv::Rect whole(0, 0, W, Hh);

  // Coverage of each object (anti-aliased by supersampling), and its colour field.
  cv::Mat cover_all = cv::Mat::zeros(Hh, W, CV_32F);
  cv::Mat obj_col = cv::Mat::zeros(Hh, W, CV_32FC3);
  for (const auto& o : objects) {
    (void)Polygon::from_points(o.polygon_mm, o.name.empty() ? "render object" : o.name);  // validates
    std::vector<Vec2d> px;
    for (const auto& q : o.polygon_mm) px.push_back(apply_h(H, q));
    double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
    for (const auto& q : px) {
      x0 = std::min(x0, q.x), y0 = std::min(y0, q.y), x1 = std::max(x1, q.x), y1 = std::max(y1, q.y);
    }
    const cv::Rect box = cv::Rect(static_cast<int>(std::floor(x0)) - 2, static_cast<int>(std::floor(y0)) - 2,
                                  static_cast<int>(std::ceil(x1 - x0)) + 5, static_cast<int>(std::ceil(y1 - y0)) + 5) &
                         whole;
    if (box.area() == 0) continue;
    constexpr int kShift = 8;
    std::vector<cv::Point> pts;
    // Supersample pixel i has its centre at source coordinate (i + 0.5)/S - 0.5.
    for (const auto& q : px)
      pts.emplace_back(static_cast<int>(std::lround(((q.x - box.x + 0.5) * S - 0.5) * (1 << kShift))),
                       static_cast<int>(std::lround(((q.y - box.y + 0.5) * S - 0.5) * (1 << kShift))));
    cv::Mat big = cv::Mat::zeros(box.height * S, box.width * S, CV_8U);
    cv::fillPoly(big, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(255), cv::LINE_8, kShift);
    cv::Mat cov;
    big.convertTo(big, CV_32F, 1.0 / 255.0);
    cv::resize(big, cov, box.size(), 0, 0, cv::INTER_AREA);
    const cv::Mat tex = smooth_noise(box.size(), rng, 12);
    cv::Mat roi_all = cover_all(box);
    cv::Mat roi_col = obj_col(box);
    for (int y = 0; y < box.height; ++y)
      for (int x = 0; x < box.width; ++x) {
        const float a = cov.at<float>(y, x);
        if (a <= 0) continue;
        const float f = static_cast<float>(1.0 + o.texture * tex.at<float>(y, x));
        roi_all.at<float>(y, x) += a;
        roi_col.at<cv::Vec3f>(y, x) += cv::Vec3f(static_cast<float>(o.bgr[0]), static_cast<float>(o.bgr[1]),
                                                 static_cast<float>(o.bgr[2])) * (a * f);
      }
  }
  cv::min(cover_all, 1.0, cover_all);

  // Soft shadow: the objects' coverage shifted away from the light and blurred.
  const Vec2d c0 = p.camera.look_at_mm;
  const Vec2d off = apply_h(H, c0 + p.shadow_offset_mm) - apply_h(H, c0);
  const double mm_px = 1.0 / (apply_h(H, c0 + Vec2d{1, 0}) - apply_h(H, c0)).norm();
  cv::Mat shadow;
  const cv::Matx23d T(1, 0, off.x, 0, 1, off.y);
  cv::warpAffine(cover_all, shadow, T, cover_all.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
  if (p.shadow_blur_mm > 0) cv::GaussianBlur(shadow, shadow, {0, 0}, p.shadow_blur_mm / mm_px);

  cv::Mat img(Hh, W, CV_32FC3);
  const cv::Vec3f sheet(static_cast<float>(p.sheet_bgr[0]), static_cast<float>(p.sheet_bgr[1]),
                        static_cast<float>(p.sheet_bgr[2]));
  const cv::Vec3f desk(static_cast<float>(p.desk_bgr[0]), static_cast<float>(p.desk_bgr[1]),
                       static_cast<float>(p.desk_bgr[2]));
  const cv::Mat sheet_tex = smooth_noise(img.size(), rng, 80);
  // The sheet's coverage (1 everywhere without an outline); the desk has a grain.
  cv::Mat sheet_cover;
  cv::Mat grain;
  if (!p.sheet_mm.empty()) {
    (void)Polygon::from_points(p.sheet_mm, "sheet");
    sheet_cover = coverage(p.sheet_mm, p.camera, 4);
    grain = smooth_noise(img.size(), rng, 6);
  }
  for (int y = 0; y < Hh; ++y)
    for (int x = 0; x < W; ++x) {
      const double u = x / (W - 1.0) - 0.5, v = y / (Hh - 1.0) - 0.5;
      const double light = 1.0 + p.gradient * (0.8 * u + 0.6 * v) - p.vignette * 2.0 * (u * u + v * v) +
                           0.01 * sheet_tex.at<float>(y, x);
      const float a = cover_all.at<float>(y, x);
      const float sh = static_cast<float>(1.0 - p.shadow_strength * shadow.at<float>(y, x));
      cv::Vec3f ground = sheet;
      if (!sheet_cover.empty()) {
        const float c = sheet_cover.at<float>(y, x);
        ground = sheet * c + desk * ((1.0f - c) * (1.0f + 0.08f * grain.at<float>(y, x)));
      }
      img.at<cv::Vec3f>(y, x) = (ground * (sh * (1.0f - a)) + obj_col.at<cv::Vec3f>(y, x)) * static_cast<float>(light);
    }
  if (p.blur_px > 0) cv::GaussianBlur(img, img, {0, 0}, p.blur_px);
  cv::Mat noise(img.size(), CV_32FC3);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, p.noise);
  img += noise;
  cv::Mat out;
  img.convertTo(out, CV_8UC3);  // rounds and saturates
  return out;
}

std::vector<Vec2d> rectangle(Vec2d c, double w, double h, double a) {
  return transform({{-w / 2, -h / 2}, {w / 2, -h / 2}, {w / 2, h / 2}, {-w / 2, h / 2}}, c, a);
}

std::vector<Vec2d> pen(Vec2d c, double L, double w, double a) {
  const double tip = 1.6 * w;
  return transform({{-L / 2, -w / 2}, {L / 2 - tip, -w / 2}, {L / 2, -0.15 * w}, {L / 2, 0.15 * w},
                    {L / 2 - tip, w / 2}, {-L / 2, w / 2}},
                   c, a);
}

std::vector<Vec2d> cap(Vec2d c, double L, double w, double a) {
  return transform({{-L / 2, -w / 2},
                    {L / 2, -w / 2},
                    {L / 2, w / 2},
                    {L / 2 - 0.12 * L, w / 2},
                    {L / 2 - 0.12 * L, 0.8 * w},
                    {-L / 2 + 0.25 * L, 0.8 * w},
                    {-L / 2 + 0.25 * L, w / 2},
                    {-L / 2, w / 2}},
                   c, a);
}

std::vector<Vec2d> place(const std::vector<Vec2d>& shape, Vec2d c, double size, double a) {
  double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
  for (const auto& q : shape) x0 = std::min(x0, q.x), y0 = std::min(y0, q.y), x1 = std::max(x1, q.x), y1 = std::max(y1, q.y);
  const double s = size / std::max(x1 - x0, y1 - y0);
  std::vector<Vec2d> local;
  for (const auto& q : shape) local.push_back({(q.x - 0.5 * (x0 + x1)) * s, -(q.y - 0.5 * (y0 + y1)) * s});  // image y down -> table y up
  return transform(local, c, a);
}

}  // namespace jig::vision
