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

Box text_box(Vec2d at, const std::string& text, double font_size, Anchor anchor) {
  std::size_t chars = 0;
  for (unsigned char c : text) chars += (c & 0xC0) != 0x80;  // UTF-8 code points
  const double w = kCharWidthEm * font_size * static_cast<double>(chars);
  const double x0 = anchor == Anchor::start ? at.x : anchor == Anchor::middle ? at.x - w / 2 : at.x - w;
  return {x0, at.y - 0.8 * font_size, x0 + w, at.y + 0.25 * font_size};
}

Box text_box(const Item& it) { return text_box(it.points.at(0), it.text, it.font_size, it.anchor); }

int Canvas::begin_panel(Box box) {
  panels_.push_back(box);
  current_panel_ = static_cast<int>(panels_.size()) - 1;
  return current_panel_;
}
void Canvas::end_panel() { current_panel_ = -1; }

std::vector<std::string> layout_problems(const Canvas& canvas) {
  std::vector<std::string> out;
  const Box whole{0, 0, canvas.width(), canvas.height()};
  std::vector<std::pair<Box, const Item*>> texts;
  for (const Item& it : canvas.items()) {
    if (it.kind != Item::Kind::text || it.text.empty()) continue;
    const Box b = text_box(it);
    const Box& room = it.panel >= 0 ? canvas.panels()[static_cast<std::size_t>(it.panel)] : whole;
    if (!b.inside(room) || !b.inside(whole))
      out.push_back(fmt::format("\"{}\" at ({:.1f}, {:.1f})..({:.1f}, {:.1f}) is not inside {} ({:.1f}, {:.1f})..({:.1f}, {:.1f})",
                                it.text, b.x0, b.y0, b.x1, b.y1, it.panel >= 0 ? fmt::format("panel {}", it.panel + 1) : "the picture",
                                room.x0, room.y0, room.x1, room.y1));
    texts.emplace_back(b, &it);
  }
  for (std::size_t i = 0; i < texts.size(); ++i)
    for (std::size_t j = i + 1; j < texts.size(); ++j)
      if (texts[i].first.overlaps(texts[j].first))
        out.push_back(fmt::format("\"{}\" and \"{}\" overlap", texts[i].second->text, texts[j].second->text));
  return out;
}

void Canvas::line(Vec2d from, Vec2d to, const Style& style) { items_.push_back(make_item(Item::Kind::line, {from, to}, 0, style)); items_.back().panel = current_panel_; }
void Canvas::polyline(std::vector<Vec2d> points, const Style& style) {
  items_.push_back(make_item(Item::Kind::polyline, std::move(points), 0, style));
  items_.back().panel = current_panel_;
}
void Canvas::polygon(std::vector<Vec2d> points, const Style& style) {
  items_.push_back(make_item(Item::Kind::polygon, std::move(points), 0, style));
  items_.back().panel = current_panel_;
}
void Canvas::rect(Vec2d c, double w, double h, const Style& style) {
  polygon({c, {c.x + w, c.y}, {c.x + w, c.y + h}, {c.x, c.y + h}}, style);
}
void Canvas::circle(Vec2d centre, double r, const Style& style) {
  items_.push_back(make_item(Item::Kind::circle, {centre}, r, style));
  items_.back().panel = current_panel_;
}
void Canvas::arrow(Vec2d from, Vec2d to, const Style& style) {
  items_.push_back(make_item(Item::Kind::arrow, {from, to}, 0, style));
  items_.back().panel = current_panel_;
}
void Canvas::text(Vec2d at, std::string text, double font_size, Anchor anchor, std::string colour) {
  Style ink;
  ink.stroke = "none";
  ink.fill = std::move(colour);
  Item it = make_item(Item::Kind::text, {at}, 0, ink);
  it.text = std::move(text);
  it.font_size = font_size;
  it.anchor = anchor;
  it.panel = current_panel_;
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
  // Each panel's items in a group clipped to the panel.
  for (std::size_t k = 0; k < panels_.size(); ++k) {
    const Box& b = panels_[k];
    s += fmt::format("<clipPath id=\"panel{}\"><rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\"/></clipPath>\n", k,
                     b.x0, b.y0, b.x1 - b.x0, b.y1 - b.y0);
  }
  int open = -1;
  for (const Item& it : items_) {
    if (it.panel != open) {
      if (open >= 0) s += "</g>\n";
      if (it.panel >= 0) s += fmt::format("<g clip-path=\"url(#panel{})\">\n", it.panel);
      open = it.panel;
    }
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
  if (open >= 0) s += "</g>\n";
  s += "</svg>\n";
  return s;
}

void write_svg(const std::filesystem::path& path, const Canvas& canvas) { write_file_atomic(path, canvas.to_svg()); }

}  // namespace jig::draw
