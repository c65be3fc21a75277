#include "plan_output.hpp"

#include "jig/draw/plan_figure.hpp"
#include "jig/draw/png.hpp"

namespace jig::app {

void write_plan_outputs(const Scene& scene, const Plan& plan, const std::string& plan_path, const std::string& svg,
                        const std::string& png) {
  write_plan(plan_path, plan);
  if (svg.empty() && png.empty()) return;
  const draw::Canvas canvas = draw::plan_canvas(scene, plan);
  if (!svg.empty()) draw::write_svg(svg, canvas);
  if (!png.empty()) draw::write_png(png, canvas);
}

}  // namespace jig::app
