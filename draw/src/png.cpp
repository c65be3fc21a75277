#include "jig/draw/png.hpp"

#include <fmt/core.h>

#include "jig/core/opencv_io.hpp"
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>

#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"
#include "shapes.hpp"

namespace jig::draw {

namespace {
using detail::arrow_head;
using detail::kDash;
using detail::kGap;

// "#rrggbb" -> OpenCV BGR; anything else (a malformed colour is a bug of the caller) -> black.
cv::Scalar bgr(const std::string& hex) {
  if (hex.size() != 7 || hex[0] != '#') return {0, 0, 0};
  unsigned v = 0;
  for (char c : hex.substr(1)) {
    const int d = std::isdigit(static_cast<unsigned char>(c)) ? c - '0' : (std::tolower(c) - 'a' + 10);
    if (d < 0 || d > 15) return {0, 0, 0};
    v = v * 16 + static_cast<unsigned>(d);
  }
  return {static_cast<double>(v & 0xff), static_cast<double>((v >> 8) & 0xff), static_cast<double>((v >> 16) & 0xff)};
}

struct Raster {
  cv::Mat img;           // where items are drawn: the whole picture or the view of one panel (clipped to it)
  double scale;
  Vec2d origin{0, 0};    // [canvas px] the top left corner of `img`
  cv::Point at(Vec2d p) const {
    // OpenCV's fractional-bit coordinates (shift 4) keep sub-pixel positions.
    return {static_cast<int>(std::lround((p.x - origin.x) * scale * 16)),
            static_cast<int>(std::lround((p.y - origin.y) * scale * 16))};
  }
  int thickness(double w) const { return std::max(1, static_cast<int>(std::lround(w * scale))); }

  void segment(Vec2d a, Vec2d b, const Style& s) {
    if (s.stroke == "none") return;
    const cv::Scalar c = bgr(s.stroke);
    if (!s.dashed) {
      cv::line(img, at(a), at(b), c, thickness(s.width), cv::LINE_AA, 4);
      return;
    }
    const Vec2d d = b - a;
    const double len = d.norm();
    if (len == 0) return;
    const Vec2d u = d * (1.0 / len);
    // OpenCV's lines have round caps: shorten each dash by half the width at
    // both ends so that the gaps stay as wide as in the SVG (butt caps).
    const double cap = 0.5 * s.width;
    for (double t = 0; t < len; t += kDash + kGap) {
      const double t0 = t + cap, t1 = std::min(len, t + kDash) - cap;
      if (t1 > t0) cv::line(img, at(a + u * t0), at(a + u * t1), c, thickness(s.width), cv::LINE_AA, 4);
    }
  }
  void path(const std::vector<Vec2d>& pts, bool closed, const Style& s) {
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) segment(pts[i], pts[i + 1], s);
    if (closed && pts.size() > 2) segment(pts.back(), pts.front(), s);
  }
  void fill(const std::vector<Vec2d>& pts, const Style& s) {
    if (s.fill == "none" || pts.size() < 3) return;
    std::vector<cv::Point> poly;
    for (Vec2d p : pts) poly.push_back(at(p));
    const std::vector<std::vector<cv::Point>> polys{poly};
    if (s.fill_opacity >= 1.0) {
      cv::fillPoly(img, polys, bgr(s.fill), cv::LINE_AA, 4);
      return;
    }
    cv::Mat layer = img.clone();
    cv::fillPoly(layer, polys, bgr(s.fill), cv::LINE_AA, 4);
    cv::addWeighted(layer, s.fill_opacity, img, 1.0 - s.fill_opacity, 0.0, img);
  }
};

}  // namespace

std::vector<unsigned char> to_png(const Canvas& canvas, double scale) {
  if (!(scale > 0) || !std::isfinite(scale)) throw InputError(fmt::format("picture scale must be > 0, got {:g}", scale));
  Raster r{cv::Mat(static_cast<int>(std::ceil(canvas.height() * scale)), static_cast<int>(std::ceil(canvas.width() * scale)), CV_8UC3,
                   bgr(canvas.background())),
           scale};
  const cv::Mat full = r.img;
  int view = -2;
  for (const Item& it : canvas.items()) {
    if (it.panel != view) {  // drawing into a panel's view clips to it
      view = it.panel;
      r.img = full, r.origin = {0, 0};
      if (view >= 0) {
        const Box& b = canvas.panels()[static_cast<std::size_t>(view)];
        const int x0 = std::clamp(static_cast<int>(std::floor(b.x0 * scale)), 0, full.cols);
        const int y0 = std::clamp(static_cast<int>(std::floor(b.y0 * scale)), 0, full.rows);
        const int x1 = std::clamp(static_cast<int>(std::ceil(b.x1 * scale)), x0, full.cols);
        const int y1 = std::clamp(static_cast<int>(std::ceil(b.y1 * scale)), y0, full.rows);
        if (x1 > x0 && y1 > y0) {
          r.img = full(cv::Rect(x0, y0, x1 - x0, y1 - y0));
          r.origin = {x0 / scale, y0 / scale};
        }
      }
    }
    switch (it.kind) {
      case Item::Kind::line: r.segment(it.points[0], it.points[1], it.style); break;
      case Item::Kind::polyline: r.path(it.points, false, it.style); break;
      case Item::Kind::polygon:
        r.fill(it.points, it.style);
        r.path(it.points, true, it.style);
        break;
      case Item::Kind::circle: {
        const int rad = std::max(1, static_cast<int>(std::lround(it.radius * scale * 16)));
        if (it.style.fill != "none") cv::circle(r.img, r.at(it.points[0]), rad, bgr(it.style.fill), cv::FILLED, cv::LINE_AA, 4);
        if (it.style.stroke != "none" && !it.style.dashed)
          cv::circle(r.img, r.at(it.points[0]), rad, bgr(it.style.stroke), r.thickness(it.style.width), cv::LINE_AA, 4);
        if (it.style.stroke != "none" && it.style.dashed) {
          std::vector<Vec2d> ring;
          const int n = std::max(12, static_cast<int>(it.radius * 2));
          for (int k = 0; k < n; ++k) {
            const double a = 2 * std::numbers::pi * k / n;
            ring.push_back(it.points[0] + Vec2d{std::cos(a), std::sin(a)} * it.radius);
          }
          r.path(ring, true, it.style);
        }
        break;
      }
      case Item::Kind::arrow: {
        const auto head = arrow_head(it.points[0], it.points[1], it.style.width);
        r.segment(it.points[0], (head[1] + head[2]) * 0.5, it.style);
        r.fill(std::vector<Vec2d>(head.begin(), head.end()), Style{"none", it.style.stroke});
        break;
      }
      case Item::Kind::text: {
        // Hershey simplex: a cap height of about 22 px at font scale 1;
        // narrowed when wider than the text's box (text_box), which layout
        // checks rely on.
        double fs = it.font_size * scale / 30.0;
        int base = 0;
        cv::Size sz = cv::getTextSize(it.text, cv::FONT_HERSHEY_SIMPLEX, fs, 1, &base);
        const Box box = text_box(it);
        const double room = (box.x1 - box.x0) * scale;
        if (sz.width > room && sz.width > 0) {
          fs *= room / sz.width;
          sz = cv::getTextSize(it.text, cv::FONT_HERSHEY_SIMPLEX, fs, 1, &base);
        }
        double x = it.points[0].x * scale;
        if (it.anchor == Anchor::middle) x -= sz.width / 2.0;
        if (it.anchor == Anchor::end) x -= sz.width;
        x -= r.origin.x * scale;
        cv::putText(r.img, it.text, {static_cast<int>(x), static_cast<int>((it.points[0].y - r.origin.y) * scale)},
                    cv::FONT_HERSHEY_SIMPLEX, fs, bgr(it.style.fill), 1, cv::LINE_AA);
        break;
      }
    }
  }
  std::vector<unsigned char> out;
  if (!jig::cvio::imencode(".png", full, out)) throw InputError("picture: PNG encoding failed");
  return out;
}

void write_png(const std::filesystem::path& path, const Canvas& canvas, double scale) {
  const std::vector<unsigned char> bytes = to_png(canvas, scale);
  write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace jig::draw
