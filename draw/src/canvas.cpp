#include "jig/draw/canvas.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"
#include "shapes.hpp"

namespace jig::draw {

namespace {
using detail::arrow_head;
using detail::kDash;
using detail::kGap;

std::string svg_style(const Style& s) {
  std::string out = fmt::format(" fill=\"{}\"", s.fill);
  if (s.fill != "none" && s.fill_opacity < 1.0) out += fmt::format(" fill-opacity=\"{:g}\"", s.fill_opacity);
  out += fmt::format(" stroke=\"{}\"", s.stroke);
  if (s.stroke != "none" && s.width != 1.0) out += fmt::format(" stroke-width=\"{:g}\"", s.width);
  if (s.dashed) out += fmt::format(" stroke-dasharray=\"{:g},{:g}\"", kDash, kGap);
  return out;
}

std::string svg_points(const std::vector<Vec2d>& pts) {
  std::string out;
  for (std::size_t i = 0; i < pts.size(); ++i) out += fmt::format("{}{:.2f},{:.2f}", i ? " " : "", pts[i].x, pts[i].y);
  return out;
}

}  // namespace

namespace {
Item make_item(Item::Kind kind, std::vector<Vec2d> points, double radius, const Style& style) {
  Item it;
  it.kind = kind;
  it.points = std::move(points);
  it.radius = radius;
  it.style = style;
  return it;
}
}  // namespace

Canvas::Canvas(double width, double height, std::string background)
    : width_(width), height_(height), background_(std::move(background)) {
  if (!(width > 0) || !(height > 0) || !std::isfinite(width) || !std::isfinite(height))
    throw InputError(fmt::format("picture size must be > 0 px, got {:g} x {:g}", width, height));
}

void Canvas::line(Vec2d from, Vec2d to, const Style& style) { items_.push_back(make_item(Item::Kind::line, {from, to}, 0, style)); }
void Canvas::polyline(std::vector<Vec2d> points, const Style& style) {
  items_.push_back(make_item(Item::Kind::polyline, std::move(points), 0, style));
}
void Canvas::polygon(std::vector<Vec2d> points, const Style& style) {
  items_.push_back(make_item(Item::Kind::polygon, std::move(points), 0, style));
}
void Canvas::rect(Vec2d c, double w, double h, const Style& style) {
  polygon({c, {c.x + w, c.y}, {c.x + w, c.y + h}, {c.x, c.y + h}}, style);
}
void Canvas::circle(Vec2d centre, double r, const Style& style) {
  items_.push_back(make_item(Item::Kind::circle, {centre}, r, style));
}
void Canvas::arrow(Vec2d from, Vec2d to, const Style& style) { items_.push_back(make_item(Item::Kind::arrow, {from, to}, 0, style)); }
void Canvas::text(Vec2d at, std::string text, double font_size, Anchor anchor, std::string colour) {
  Style ink;
  ink.stroke = "none";
  ink.fill = std::move(colour);
  Item it = make_item(Item::Kind::text, {at}, 0, ink);
  it.text = std::move(text);
  it.font_size = font_size;
  it.anchor = anchor;
  items_.push_back(std::move(it));
}

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string Canvas::to_svg() const {
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" viewBox=\"0 0 {:.1f} {:.1f}\" "
      "font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"{}\"/>\n",
      std::ceil(width_), std::ceil(height_), width_, height_, background_);
  for (const Item& it : items_) {
    switch (it.kind) {
      case Item::Kind::line:
        s += fmt::format("<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\"{}/>\n", it.points[0].x, it.points[0].y,
                         it.points[1].x, it.points[1].y, svg_style(it.style));
        break;
      case Item::Kind::polyline:
        s += fmt::format("<polyline points=\"{}\"{}/>\n", svg_points(it.points), svg_style(it.style));
        break;
      case Item::Kind::polygon:
        s += fmt::format("<polygon points=\"{}\"{}/>\n", svg_points(it.points), svg_style(it.style));
        break;
      case Item::Kind::circle:
        s += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"{:.2f}\"{}/>\n", it.points[0].x, it.points[0].y, it.radius,
                         svg_style(it.style));
        break;
      case Item::Kind::arrow: {
        const auto head = arrow_head(it.points[0], it.points[1], it.style.width);
        Style shaft = it.style;
        shaft.fill = "none";
        s += fmt::format("<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\"{}/>\n", it.points[0].x, it.points[0].y,
                         head[1].x / 2 + head[2].x / 2, head[1].y / 2 + head[2].y / 2, svg_style(shaft));
        s += fmt::format("<polygon points=\"{}\" fill=\"{}\" stroke=\"none\"/>\n",
                         svg_points(std::vector<Vec2d>(head.begin(), head.end())), it.style.stroke);
        break;
      }
      case Item::Kind::text: {
        const char* anchor = it.anchor == Anchor::start ? "start" : it.anchor == Anchor::end ? "end" : "middle";
        s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"{:g}\" text-anchor=\"{}\" fill=\"{}\">{}</text>\n",
                         it.points[0].x, it.points[0].y, it.font_size, anchor, it.style.fill, xml_escape(it.text));
        break;
      }
    }
  }
  s += "</svg>\n";
  return s;
}

void write_svg(const std::filesystem::path& path, const Canvas& canvas) { write_file_atomic(path, canvas.to_svg()); }

}  // namespace jig::draw
