#pragma once
// Synthetic top-down camera images with ground truth, for tests, benchmarks
// and the demo: known polygons [mm] on a flat green sheet, seen through a known
// homography (a tilted pinhole camera), with a lighting gradient, soft
// shadows, optics blur and sensor noise. Deterministic for a given seed.
#include <array>
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "jig/calib/calibration.hpp"
#include "jig/core/types.hpp"

namespace jig::vision {

struct RenderObject {
  std::string name;
  std::vector<Vec2d> polygon_mm;   // simple polygon, table frame [mm]
  cv::Scalar bgr{40, 40, 200};     // base colour [grey level]
  double texture = 0.04;           // relative amplitude of a smooth colour variation
};

// A pinhole camera above the table: pixel <- table homography.
struct CameraModel {
  int width = 1280, height = 800;           // [px]
  double focal_px = 1400.0;                 // [px]
  Vec2d look_at_mm{250.0, 160.0};           // table point under the optical centre [mm]
  double height_mm = 560.0;                 // camera above the table [mm]
  double tilt_x = 0.10, tilt_y = -0.07;     // [rad] small rotations away from nadir
  double roll = 0.03;                       // [rad]
  std::array<double, 9> pixel_from_table() const;  // row-major 3x3
  Vec2d project(Vec2d table_mm) const;             // [px]
};

struct RenderParams {
  CameraModel camera;
  cv::Scalar sheet_bgr{70, 150, 55};  // green sheet [grey level]
  std::vector<Vec2d> sheet_mm;        // the sheet's outline, table frame [mm]; empty: the sheet fills the view
  cv::Scalar desk_bgr{80, 120, 160};  // the desk around the sheet (wood) [grey level]
  double gradient = 0.25;             // relative brightness change across the image
  double vignette = 0.10;             // relative darkening at the corners
  double shadow_strength = 0.30;      // fraction of light removed under a full shadow (on sheet and desk)
  Vec2d shadow_offset_mm{3.0, -2.5};  // light from the upper left
  double shadow_blur_mm = 3.0;        // softness (Gaussian sigma) [mm]; 0: a hard shadow
  double blur_px = 0.9;               // optics blur (Gaussian sigma) [px]
  double noise = 3.0;                 // sensor noise sigma [grey level]
  int supersample = 8;                // coverage anti-aliasing per axis
  std::uint64_t seed = 1;
};

// Renders the objects (empty list: a background image). Throws InputError
// on an invalid polygon (names it).
// Coverage [0, 1] of each pixel by a polygon [mm] seen by the camera (anti-aliased, `supersample` per axis).
cv::Mat coverage(const std::vector<Vec2d>& polygon_mm, const CameraModel& camera, int supersample = 8);
cv::Mat render(const std::vector<RenderObject>& objects, const RenderParams& params);

// Exact correspondences for calibration: table points on a grid of n x n over
// [x0, x1] x [y0, y1] mm, seen by the camera (no noise).
std::vector<calib::PointPair> calibration_pairs(const CameraModel& cam, int n, double x0, double x1, double y0, double y1);

// Shapes used by tests and the demo [mm], in the table frame.
std::vector<Vec2d> rectangle(Vec2d centre, double w, double h, double angle_rad);
std::vector<Vec2d> pen(Vec2d centre, double length, double width, double angle_rad);  // body + conical tip
std::vector<Vec2d> cap(Vec2d centre, double length, double width, double angle_rad);      // with a clip
std::vector<Vec2d> place(const std::vector<Vec2d>& shape, Vec2d centre, double size_mm, double angle_rad);  // unit shape -> mm

}  // namespace jig::vision
