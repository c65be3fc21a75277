#pragma once
// Interactive choice of the goal, as the paper's user did (IV-C): click the
// support, object a, object b, then the two point pairs (a-point, b-point).
// GoalPicker is the click logic (no window; testable); pick_goal_interactively
// runs it in an OpenCV HighGUI window.
#include <optional>
#include <string>
#include <vector>

#include "jig/calib/calibration.hpp"
#include "jig/vision/detect.hpp"
#include "jig/vision/scene_from_image.hpp"

namespace jig::vision {

class GoalPicker {
 public:
  GoalPicker(const Detection& det, const calib::Calibration& calib) : det_(det), calib_(calib) {}
  // What the next click means ("click the support ..."), or "" when complete.
  std::string prompt() const;
  // A click at pixel `p` [px]. Returns "" when accepted, else why not (the
  // click is then ignored: outside every object, same object twice...).
  std::string click(Vec2d p);
  void skip_support();  // only as the first step: no support named
  void undo();          // forgets the last accepted click
  bool done() const { return step_ >= kSteps; }
  GoalSpec goal() const;  // precondition: done()
  const std::vector<Vec2d>& clicks() const { return clicks_; }

 private:
  static constexpr int kSteps = 7;  // support, a, b, a1, b1, a2, b2
  const Detection& det_;
  const calib::Calibration& calib_;
  int step_ = 0;
  bool skipped_support_ = false;
  std::vector<Vec2d> clicks_;  // accepted, in step order (support absent when skipped)
  std::vector<int> picked_;    // object index per role click
};

// Shows the overlay in a window and collects the clicks (keys: s = no support,
// u or Backspace = undo, Esc = cancel). Returns nullopt when cancelled.
// Throws InputError when no display is available.
std::optional<GoalSpec> pick_goal_interactively(const cv::Mat& bgr, const Detection& det,
                                                const calib::Calibration& calib);

}  // namespace jig::vision
