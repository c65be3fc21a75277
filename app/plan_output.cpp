#include "plan_output.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <fmt/core.h>

#include "jig/geometry/draw.hpp"
#include "jig/geometry/error.hpp"
#include "jig/geometry/file_io.hpp"

namespace jig::app {

namespace {
cv::Scalar colour(const std::string& hex) {
  if (hex.size() != 7 || hex[0] != '#') return {0, 0, 0};
  const int v = std::stoi(hex.substr(1), nullptr, 16);
  return {static_cast<double>(v & 0xff), static_cast<double>((v >> 8) & 0xff), static_cast<double>((v >> 16) & 0xff)};
}

// The same figure as the SVG, rasterised with OpenCV.
cv::Mat figure_to_image(const Figure& f) {
  const int cols = std::min<int>(3, static_cast<int>(f.panels.size()));
  const int rows = (static_cast<int>(f.panels.size()) + cols - 1) / cols;
  const double w = f.xmax - f.xmin, h = f.ymax - f.ymin;
  const double scale = 400.0 / std::max(w, h);
  const int pw = static_cast<int>(w * scale), ph = static_cast<int>(h * scale) + 24;
  cv::Mat img(rows * ph, cols * pw, CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t k = 0; k < f.panels.size(); ++k) {
    const int ox = static_cast<int>(k % cols) * pw, oy = static_cast<int>(k / cols) * ph;
    auto X = [&](Vec2d p) { return cv::Point(static_cast<int>(ox + (p.x - f.xmin) * scale), static_cast<int>(oy + 24 + (f.ymax - p.y) * scale)); };
    cv::rectangle(img, {ox, oy, pw - 1, ph - 1}, {204, 204, 204});
    cv::putText(img, f.panels[k].title, {ox + 6, oy + 17}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
    for (const Shape& s : f.panels[k].shapes) {
      switch (s.kind) {
        case Shape::Kind::polygon: {
          std::vector<cv::Point> pts;
          for (Vec2d p : s.points) pts.push_back(X(p));
          if (s.fill != "none") cv::fillPoly(img, std::vector<std::vector<cv::Point>>{pts}, colour(s.fill), cv::LINE_AA);
          cv::polylines(img, pts, true, colour(s.stroke), 1, cv::LINE_AA);
          break;
        }
        case Shape::Kind::circle:
          cv::circle(img, X(s.points[0]), std::max(1, static_cast<int>(s.radius * scale)), colour(s.stroke), s.dashed ? 1 : 2, cv::LINE_AA);
          break;
        case Shape::Kind::dot:
          cv::circle(img, X(s.points[0]), std::max(3, static_cast<int>(s.radius * scale)), colour(s.fill), cv::FILLED, cv::LINE_AA);
          break;
        case Shape::Kind::arrow:
          cv::arrowedLine(img, X(s.points[0]), X(s.points[1]), colour(s.stroke), 2, cv::LINE_AA, 0, 0.2);
          break;
        case Shape::Kind::text: {
          const cv::Size sz = cv::getTextSize(s.text, cv::FONT_HERSHEY_SIMPLEX, 0.4, 1, nullptr);
          cv::putText(img, s.text, X(s.points[0]) - cv::Point(sz.width / 2, 0), cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1, cv::LINE_AA);
          break;
        }
      }
    }
  }
  return img;
}
}  // namespace

void write_plan_outputs(const Scene& scene, const Plan& plan, const std::string& plan_path, const std::string& svg,
                        const std::string& png) {
  write_plan(plan_path, plan);
  if (svg.empty() && png.empty()) return;
  const Figure fig = plan_figure(scene, plan);
  if (!svg.empty()) write_file_atomic(svg, figure_to_svg(fig));
  if (!png.empty()) {
    std::vector<uchar> buf;
    if (!cv::imencode(".png", figure_to_image(fig), buf)) throw InputError(fmt::format("{}: cannot encode PNG", png));
    write_file_atomic(png, std::string_view(reinterpret_cast<const char*>(buf.data()), buf.size()));
  }
}

}  // namespace jig::app
