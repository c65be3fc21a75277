#pragma once
// One description of a picture, rendered to SVG or PNG: a canvas of plain
// shapes in pixel coordinates (x right, y down, origin top left). Every
// picture jig writes (plans, arm trajectories, benchmark plots) is built as a
// Canvas and rendered here, so SVG and PNG show the same shapes and text is
// XML-escaped in one place. No CGAL, no OpenCV: the PNG renderer is the
// separate target jig::draw_png (jig/draw/png.hpp), so that a library that
// only draws SVG (jig::arm) does not link OpenCV.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "jig/core/types.hpp"

namespace jig::draw {

// Colours are "#rrggbb" or "none".
struct Style {
  std::string stroke = "#000000";
  std::string fill = "none";
  double width = 1.0;         // stroke width [px]
  bool dashed = false;
  double fill_opacity = 1.0;  // [0, 1]
};

enum class Anchor { start, middle, end };  // where a text's x is: its start, centre or end

// An axis-aligned box [px], x0 <= x1, y0 <= y1.
struct Box {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool overlaps(const Box& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
  bool inside(const Box& o) const { return x0 >= o.x0 && x1 <= o.x1 && y0 >= o.y0 && y1 <= o.y1; }
};

// Per character of text, the width both renderers keep within [em]: the SVG's
// sans-serif glyphs are narrower on average, and the PNG renderer narrows its
// Hershey text when it would be wider (png.cpp).
constexpr double kCharWidthEm = 0.62;
// The box a text may cover [px]: kCharWidthEm per character (UTF-8 code
// point), from 0.8 em above the baseline to 0.25 em below it.
Box text_box(Vec2d at, const std::string& text, double font_size, Anchor anchor);

struct Item {
  enum class Kind { line, polyline, polygon, circle, arrow, text };
  Kind kind = Kind::line;
  std::vector<Vec2d> points;  // [px]; circle/text: [centre or baseline point]; line/arrow: [from, to]
  double radius = 0.0;        // circle [px]
  Style style;
  std::string text;           // text: the string (plain, escaped when written)
  double font_size = 12.0;    // text [px]
  Anchor anchor = Anchor::middle;
  int panel = -1;             // index into Canvas::panels(), or -1: the whole canvas
};

// The box of a text item (text_box of its position, text, size and anchor).
Box text_box(const Item& text_item);

class Canvas {
 public:
  // Precondition: width, height > 0 [px] (checked, InputError).
  Canvas(double width, double height, std::string background = "#ffffff");

  void line(Vec2d from, Vec2d to, const Style& style);
  void polyline(std::vector<Vec2d> points, const Style& style);  // open
  void polygon(std::vector<Vec2d> points, const Style& style);   // closed
  void rect(Vec2d corner, double w, double h, const Style& style);
  void circle(Vec2d centre, double r, const Style& style);
  // A line with a filled head at `to` (head size from the stroke width).
  void arrow(Vec2d from, Vec2d to, const Style& style);
  void text(Vec2d at, std::string text, double font_size = 12.0, Anchor anchor = Anchor::middle,
            std::string colour = "#000000");

  // Starts a panel: items added until end_panel() belong to it and are
  // clipped to `box` in both renderers. Returns its index.
  int begin_panel(Box box);
  void end_panel();
  const std::vector<Box>& panels() const { return panels_; }

  double width() const { return width_; }
  double height() const { return height_; }
  const std::vector<Item>& items() const { return items_; }

  const std::string& background() const { return background_; }

  std::string to_svg() const;  // PNG: jig/draw/png.hpp (target jig::draw_png)

 private:
  double width_, height_;
  std::string background_;
  std::vector<Item> items_;
  std::vector<Box> panels_;
  int current_panel_ = -1;
};

// What is wrong with the text layout of `canvas`, one line each: a text whose
// box (text_box) is not inside its panel (or the canvas), and two texts whose
// boxes overlap. Empty when every label can be read.
std::vector<std::string> layout_problems(const Canvas& canvas);

// Atomic write (temp file + rename). Throws InputError naming the path.
void write_svg(const std::filesystem::path& path, const Canvas& canvas);

// Text made safe for XML character data and attribute values (& < > " ').
std::string xml_escape(std::string_view text);

}  // namespace jig::draw
