#include "jig/vision/mark_picker.hpp"

#include <fmt/core.h>

#include <cmath>
#include <cstdlib>
#include "jig/core/opencv_io.hpp"
#include <opencv2/imgproc.hpp>

#include "jig/core/assert.hpp"
#include "jig/core/error.hpp"

namespace jig::vision {

MarkPicker::MarkPicker(std::vector<Vec2d> table_mm) : table_(std::move(table_mm)) {
  JIG_ASSERT(!table_.empty(), "MarkPicker: no marks");
}

std::string MarkPicker::prompt() const {
  if (done()) return "";
  const Vec2d t = table_[clicks_.size()];
  return fmt::format("click mark {} of {} (table {:g}, {:g} mm)", clicks_.size() + 1, table_.size(), t.x, t.y);
}

std::string MarkPicker::click(Vec2d p, int width, int height) {
  if (done()) return "all marks are clicked";
  if (!(p.x >= 0 && p.y >= 0 && p.x <= width - 1 && p.y <= height - 1))
    return fmt::format("({:.0f}, {:.0f}) is outside the image", p.x, p.y);
  for (std::size_t i = 0; i < clicks_.size(); ++i)
    if ((clicks_[i] - p).norm() < calib::kRepeatedPixelTol)
      return fmt::format("({:.0f}, {:.0f}) is mark {} already (u: undo)", p.x, p.y, i + 1);
  clicks_.push_back(p);
  return "";
}

void MarkPicker::undo() {
  if (!clicks_.empty()) clicks_.pop_back();
}

std::vector<calib::PointPair> MarkPicker::pairs() const {
  JIG_ASSERT(done(), "MarkPicker::pairs before every mark is clicked");
  std::vector<calib::PointPair> out;
  for (std::size_t i = 0; i < table_.size(); ++i) out.push_back({clicks_[i], table_[i]});
  return out;
}

std::optional<std::vector<calib::PointPair>> pick_marks_interactively(const cv::Mat& bgr, const std::vector<Vec2d>& table_mm,
                                                                      double scale) {
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display) throw InputError("calib pick needs a display (DISPLAY is not set; try xvfb-run for tests)");
  MarkPicker picker(table_mm);
  cv::Mat base;
  if (scale == 1.0)
    base = bgr;
  else
    cv::resize(bgr, base, cv::Size(), scale, scale, scale < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  const std::string win = "jig calib pick";
  std::string status;
  struct Ctx {
    MarkPicker* picker;
    std::string* status;
    double scale;
    int w, h;
  } ctx{&picker, &status, scale, bgr.cols, bgr.rows};
  try {
    jig::cvio::namedWindow(win, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);  // no Qt toolbar: window = image pixels
  } catch (const cv::Exception& e) {
    throw InputError(fmt::format("calib pick: cannot open a window ({})", e.msg));
  }
  jig::cvio::setMouseCallback(
      win,
      [](int event, int x, int y, int, void* user) {
        if (event != cv::EVENT_LBUTTONDOWN) return;
        auto* c = static_cast<Ctx*>(user);
        // The centre of the clicked screen pixel, in full-resolution pixels.
        const Vec2d p{(x + 0.5) / c->scale - 0.5, (y + 0.5) / c->scale - 0.5};
        const std::string why = c->picker->click(p, c->w, c->h);
        *c->status = why;
        fmt::print(stderr, "click ({:.1f}, {:.1f}): {}\n", p.x, p.y, why.empty() ? "ok" : why);
      },
      &ctx);
  std::string last_prompt;
  while (!picker.done()) {
    if (picker.prompt() != last_prompt) {
      last_prompt = picker.prompt();
      fmt::print(stderr, "calib pick: {}\n", last_prompt);
    }
    cv::Mat view = base.clone();
    for (std::size_t i = 0; i < picker.clicks().size(); ++i) {
      const cv::Point q(static_cast<int>(std::lround((picker.clicks()[i].x + 0.5) * scale - 0.5)),
                        static_cast<int>(std::lround((picker.clicks()[i].y + 0.5) * scale - 0.5)));
      cv::drawMarker(view, q, cv::Scalar(0, 0, 255), cv::MARKER_CROSS, 16, 1);
      cv::putText(view, std::to_string(i + 1), q + cv::Point(6, -6), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 255), 1,
                  cv::LINE_AA);
    }
    cv::putText(view, picker.prompt(), {10, 28}, cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(0, 0, 0), 4, cv::LINE_AA);
    cv::putText(view, picker.prompt(), {10, 28}, cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
    if (!status.empty())
      cv::putText(view, status, {10, 56}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 255), 2, cv::LINE_AA);
    jig::cvio::imshow(win, view);
    const int key = jig::cvio::waitKey(30);
    if (key == 27) {
      jig::cvio::destroyWindow(win);
      return std::nullopt;
    }
    if (key == 'u' || key == 8) {
      picker.undo();
      status.clear();
    }
  }
  jig::cvio::destroyWindow(win);
  jig::cvio::waitKey(1);
  return picker.pairs();
}

}  // namespace jig::vision
