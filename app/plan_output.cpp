#include "plan_output.hpp"

#include "jig/core/file_io.hpp"
#include "jig/draw/plan_figure.hpp"
#include "jig/draw/png.hpp"
#include "polygon_io.hpp"

namespace jig::app {

void check_plan_outputs(const std::string& plan_path, const std::string& svg, const std::string& png,
                        const std::string& geojson) {
  for (const std::string& p : {plan_path, svg, png, geojson})
    if (!p.empty()) check_writable(p);
}

void write_plan_outputs(const Scene& scene, const Plan& plan, const std::string& plan_path, const std::string& svg,
                        const std::string& png, const std::string& geojson) {
  std::vector<std::pair<std::filesystem::path, std::string>> out;
  out.emplace_back(plan_path, plan_to_json(plan));
  if (!svg.empty() || !png.empty()) {
    const draw::Canvas canvas = draw::plan_canvas(scene, plan);
    if (!svg.empty()) out.emplace_back(svg, canvas.to_svg());
    if (!png.empty()) {
      const std::vector<unsigned char> bytes = draw::to_png(canvas);
      out.emplace_back(png, std::string(bytes.begin(), bytes.end()));
    }
  }
  if (!geojson.empty()) out.emplace_back(geojson, final_poses_geojson(scene, plan));
  write_files_atomic(out);
}

}  // namespace jig::app
