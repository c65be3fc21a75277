#pragma once
// A real table as issue 17 describes it: the demo bodies (datasets/demo/scene.json)
// on a green sheet smaller than the camera's view (the desk shows around it),
// lit with shadows of a given darkening, hard or soft. Shared by
// tests/vision/test_real_table.cpp and jig_vision_datasets (datasets/vision/table/).
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "demo_case.hpp"
#include "jig/vision/goal.hpp"
#include "jig/vision/render.hpp"

namespace jig::vision::table {

struct TableCase {
  demo::DemoScene d;           // camera, bodies, clicks [mm], calibration marks
  Scene truth;                 // the scene the bodies come from
  std::vector<Vec2d> sheet_mm; // the sheet's outline, table frame [mm]
};

// `strength`: fraction of light a full shadow removes (0.2, 0.4, 0.6); `blur_mm`: 0 = hard.
inline TableCase make_table(const Scene& truth, double strength, double blur_mm) {
  TableCase t;
  t.truth = truth;
  t.d = demo::demo_scene(truth);
  // The sheet: 30 mm around the marks' area, turned by 2 degrees; the desk shows left and right.
  t.sheet_mm = rectangle(t.d.params.camera.look_at_mm, (t.d.x1 - t.d.x0) + 60, (t.d.y1 - t.d.y0) + 60, 0.035);
  t.d.params.sheet_mm = t.sheet_mm;
  t.d.params.shadow_strength = strength;
  t.d.params.shadow_blur_mm = blur_mm;
  t.d.params.shadow_offset_mm = {4.0, -3.5};  // [mm] a low light from the upper left
  return t;
}

// The sheet's mask as a user paints it: the sheet, 4 px inside its edge (CV_8U 255/0).
inline cv::Mat sheet_mask(const TableCase& t) {
  cv::Mat mask = coverage(t.sheet_mm, t.d.params.camera, 4) > 0.99f;
  cv::erode(mask, mask, cv::getStructuringElement(cv::MORPH_ELLIPSE, {9, 9}));
  return mask;
}

// GOAL.json's clicks [px]: inside each body, and the point pairs, as the camera sees them.
inline GoalSpec clicks(const TableCase& t) {
  const CameraModel& cam = t.d.params.camera;
  GoalSpec g;
  g.support = cam.project(t.d.support);
  g.a = cam.project(t.d.a);
  g.b = cam.project(t.d.b);
  for (std::size_t i = 0; i < 2; ++i) g.point_pairs[i] = {cam.project(t.d.point_pairs[i][0]), cam.project(t.d.point_pairs[i][1])};
  g.overlap = t.truth.goal.overlap;
  return g;
}

}  // namespace jig::vision::table
