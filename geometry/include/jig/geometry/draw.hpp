#pragma once
// Pictures of a plan: one panel per move (bodies, the moved object at pick and
// at `to`, finger disks at both, the slide arrow, the contact, the support) and
// a final panel with the assembly. Built once as plain shapes in the table
// frame [mm], then rendered to SVG here or to PNG by the app (OpenCV).
#include <string>
#include <vector>

#include "jig/geometry/plan.hpp"
#include "jig/geometry/scene.hpp"

namespace jig {

struct Shape {
  enum class Kind { polygon, circle, arrow, dot, text };
  Kind kind = Kind::polygon;
  std::vector<Vec2d> points;  // polygon vertices; circle/dot/text: [centre]; arrow: [from, to]
  double radius = 0;          // circle [mm]
  std::string fill = "none";  // "#rrggbb" or "none"
  std::string stroke = "#000000";
  bool dashed = false;
  std::string text;           // for text
};

struct Panel {
  std::string title;
  std::vector<Shape> shapes;
};

struct Figure {
  std::vector<Panel> panels;
  double xmin = 0, ymin = 0, xmax = 1, ymax = 1;  // common view of every panel [mm]
};

Figure plan_figure(const Scene& scene, const Plan& plan);
// SVG text: panels in a grid, table y axis pointing up.
std::string figure_to_svg(const Figure& figure);

}  // namespace jig
