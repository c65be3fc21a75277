#pragma once
// `jig calib pick`: click calibration marks in an image whose table
// coordinates are known, in a given order. MarkPicker is the click logic (no
// window; testable); pick_marks_interactively runs it in an OpenCV HighGUI
// window.
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "jig/calib/calibration.hpp"
#include "jig/core/types.hpp"

namespace jig::vision {

class MarkPicker {
 public:
  // Precondition: `table_mm` non-empty (the marks' table points [mm], in click order).
  explicit MarkPicker(std::vector<Vec2d> table_mm);
  // "click mark 2 of 9 (table 20, 45 mm)", or "" when done.
  std::string prompt() const;
  // A click at pixel p [px] names the next mark. Returns "" when accepted, else
  // why not (outside the image of `size`, on a mark already clicked).
  std::string click(Vec2d p, int width, int height);
  void undo();  // forgets the last click
  bool done() const { return clicks_.size() == table_.size(); }
  const std::vector<Vec2d>& clicks() const { return clicks_; }
  std::vector<calib::PointPair> pairs() const;  // precondition: done()

 private:
  std::vector<Vec2d> table_;
  std::vector<Vec2d> clicks_;
};

// Shows `bgr` (scaled by `scale` to fit a screen; clicks are mapped back to
// full-resolution pixels) and collects one click per mark (keys: u or
// Backspace = undo, Esc = cancel). Returns nullopt when cancelled. Throws
// InputError when no display is available.
std::optional<std::vector<calib::PointPair>> pick_marks_interactively(const cv::Mat& bgr, const std::vector<Vec2d>& table_mm,
                                                                      double scale = 1.0);

}  // namespace jig::vision
