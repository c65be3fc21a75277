#pragma once
// The demo scene of issue 7: a pen, a cap and a bar on a green sheet, seen by
// the default camera. datasets/vision/demo/ is rendered from this by
// jig_vision_datasets; the cap goes onto the pen's tip.
#include <cmath>
#include <vector>

#include "jig/vision/render.hpp"

namespace jig::vision::demo {

struct DemoScene {
  RenderParams params;
  std::vector<RenderObject> objects;  // bar (support), cap (a), pen (b)
  Vec2d support, a, b;                // a table point inside each [mm]
  std::array<std::array<Vec2d, 2>, 2> point_pairs;  // (cap point, pen point) [mm]
};

inline DemoScene demo_scene() {
  DemoScene d;
  d.params.seed = 42;
  const Vec2d bar_c{250, 60}, cap_c{120, 215}, pen_c{330, 205};
  const double cap_a = 0.4, pen_a = -0.15, cap_len = 50, pen_len = 140;
  d.objects = {{"bar", rectangle(bar_c, 220, 14, 0.0), {120, 120, 128}, 0.03},
               {"cap", cap(cap_c, cap_len, 14, cap_a), {40, 40, 175}, 0.04},
               {"pen", pen(pen_c, pen_len, 10, pen_a), {185, 95, 35}, 0.04}};
  d.support = bar_c;
  d.a = cap_c;
  d.b = pen_c;
  auto on_axis = [](Vec2d c, double a, double s) { return Vec2d{c.x + s * std::cos(a), c.y + s * std::sin(a)}; };
  // The cap's mouth meets the pen 30 mm behind its tip; its closed end sits 20 mm beyond the tip.
  d.point_pairs = {{{on_axis(cap_c, cap_a, -cap_len / 2), on_axis(pen_c, pen_a, pen_len / 2 - 30)},
                    {on_axis(cap_c, cap_a, cap_len / 2), on_axis(pen_c, pen_a, pen_len / 2 + 20)}}};
  return d;
}

}  // namespace jig::vision::demo
