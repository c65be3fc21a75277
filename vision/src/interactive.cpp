#include "jig/vision/interactive.hpp"

#include <fmt/core.h>

#include <cstdlib>
#include "jig/core/opencv_io.hpp"
#include <opencv2/imgproc.hpp>

#include "jig/core/error.hpp"

namespace jig::vision {
namespace {
constexpr const char* kPrompts[] = {"click the support (s: none)",
                                    "click object a (the one to move onto b)",
                                    "click object b",
                                    "click point 1 on a",
                                    "click the point on b where a's point 1 goes",
                                    "click point 2 on a",
                                    "click the point on b where a's point 2 goes"};
constexpr const char* kRoles[] = {"support", "a", "b"};
}  // namespace

std::string GoalPicker::prompt() const { return done() ? "" : kPrompts[step_]; }

void GoalPicker::skip_support() {
  if (step_ == 0) {
    skipped_support_ = true;
    step_ = 1;
    picked_.push_back(-1);
  }
}

void GoalPicker::undo() {
  if (step_ == 0) return;
  if (step_ == 1 && skipped_support_) {
    skipped_support_ = false;
    picked_.clear();
    step_ = 0;
    return;
  }
  clicks_.pop_back();
  if (step_ <= 3) picked_.pop_back();
  --step_;
}

std::string GoalPicker::click(Vec2d p) {
  if (done()) return "all points are chosen";
  if (step_ < 3) {
    const int i = object_at(det_, calib_, p, false);
    if (i < 0) return fmt::format("({:.0f}, {:.0f}) is not inside any object found", p.x, p.y);
    for (std::size_t k = 0; k < picked_.size(); ++k)
      if (picked_[k] == i) return fmt::format("object {} is already the {}", det_.objects[i].label, kRoles[k]);
    picked_.push_back(i);
  }
  // Point pairs may lie off the objects (e.g. where a cap's end goes beyond a pen's tip).
  clicks_.push_back(p);
  ++step_;
  return "";
}

GoalSpec GoalPicker::goal() const {
  GoalSpec g;
  g.units_mm = false;
  std::size_t k = 0;
  if (!skipped_support_) g.support = clicks_[k++];
  g.a = clicks_[k++];
  g.b = clicks_[k++];
  g.point_pairs = {{{clicks_[k], clicks_[k + 1]}, {clicks_[k + 2], clicks_[k + 3]}}};
  return g;
}

std::optional<GoalSpec> pick_goal_interactively(const cv::Mat& bgr, const Detection& det, const calib::Calibration& calib) {
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display) throw InputError("--interactive needs a display (DISPLAY is not set; try xvfb-run for tests)");
  GoalPicker picker(det, calib);
  const cv::Mat base = draw_overlay(bgr, det, &calib, 1.0);
  const std::string win = "jig scene";
  std::string status;
  struct Ctx {
    GoalPicker* picker;
    std::string* status;
  } ctx{&picker, &status};
  try {
    jig::cvio::namedWindow(win, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);  // no Qt toolbar: window = image pixels
  } catch (const cv::Exception& e) {
    throw InputError(fmt::format("--interactive: cannot open a window ({})", e.msg));
  }
  jig::cvio::setMouseCallback(
      win,
      [](int event, int x, int y, int, void* user) {
        if (event != cv::EVENT_LBUTTONDOWN) return;
        auto* c = static_cast<Ctx*>(user);
        const std::string why = c->picker->click({static_cast<double>(x), static_cast<double>(y)});
        *c->status = why;
        fmt::print(stderr, "click ({}, {}): {}\n", x, y, why.empty() ? "ok" : why);
      },
      &ctx);
  fmt::print(stderr, "interactive: {}\n", picker.prompt());
  std::string last_prompt = picker.prompt();
  while (!picker.done()) {
    cv::Mat view = base.clone();
    for (const auto& q : picker.clicks())
      cv::drawMarker(view, cv::Point(static_cast<int>(q.x), static_cast<int>(q.y)), cv::Scalar(0, 255, 0), cv::MARKER_CROSS, 14, 2);
    cv::putText(view, picker.prompt(), {10, 28}, cv::FONT_HERSHEY_SIMPLEX, 0.8, cv::Scalar(0, 0, 0), 4, cv::LINE_AA);
    cv::putText(view, picker.prompt(), {10, 28}, cv::FONT_HERSHEY_SIMPLEX, 0.8, cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
    if (!status.empty())
      cv::putText(view, status, {10, 58}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 255), 2, cv::LINE_AA);
    jig::cvio::imshow(win, view);
    const int key = jig::cvio::waitKey(30);
    if (key == 27) {
      jig::cvio::destroyWindow(win);
      return std::nullopt;
    }
    if (key == 's') picker.skip_support();
    if (key == 'u' || key == 8) picker.undo();
    if (picker.prompt() != last_prompt && !picker.done()) {
      last_prompt = picker.prompt();
      fmt::print(stderr, "interactive: {}\n", last_prompt);
    }
  }
  jig::cvio::destroyWindow(win);
  jig::cvio::waitKey(1);
  return picker.goal();
}

}  // namespace jig::vision
