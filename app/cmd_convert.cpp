// `jig convert FILE... [-o SCENE] [--goal A,B --relative TX,TY,THETA |
// --point-pairs ...] [--support ID] [--fixed ID,...] [--ids ID,...]
// [--format wkt|geojson|dat] [--json]`: polygons written by other tools
// (WKT, GeoJSON, CGAL .dat; polygon_io.hpp) -> a jig-scene/1 file. Without
// -o, lists the polygons found. The scene is validated as `jig plan` reads it
// (exact simplicity of every ring) before it is written.
#include <fmt/core.h>

#include <cmath>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>

#include "arg_checks.hpp"
#include "command.hpp"
#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"
#include "jig/core/scene.hpp"
#include "jig/geometry/scene_io.hpp"
#include "polygon_io.hpp"
#include "ui.hpp"

namespace {
struct ConvertArgs {
  std::vector<std::string> files, ids, goal, fixed;
  std::vector<double> relative, point_pairs;
  std::string out, format, support, like;
  bool json = false, no_overlap = false;
};

double area(const std::vector<jig::Vec2d>& r) {
  double a = 0;
  for (std::size_t i = 0; i < r.size(); ++i) a += r[i].x * r[(i + 1) % r.size()].y - r[(i + 1) % r.size()].x * r[i].y;
  return a / 2;
}

const bool registered = jig::app::add_command(
    "convert", "WKT, GeoJSON or CGAL .dat polygons -> a jig-scene/1 file (without -o: lists the polygons)",
    [](CLI::App& sub) -> jig::app::Runner {
      auto a = std::make_shared<ConvertArgs>();
      sub.add_option("FILE", a->files, "Polygon files (- stdin): .wkt, .geojson/.json, .dat (CGAL)")->required();
      sub.add_option("-o,--out", a->out, "Scene file to write (jig-scene/1; - stdout); needs --goal");
      sub.add_option("--format", a->format, "Input format (default: from the extension or the text)")
          ->check(CLI::IsMember({"wkt", "geojson", "dat"}));
      sub.add_option("--ids", a->ids, "Names of the polygons in the order read (comma-separated; default the file's ids, else p1, p2, ...)")
          ->delimiter(',');
      sub.add_option("--goal", a->goal, "The goal pair A,B (two ids)")->delimiter(',')->expected(2);
      sub.add_option("--relative", a->relative, "T_rel of the goal: TX,TY,THETA [mm, mm, rad]")
          ->delimiter(',')->expected(3)->check(jig::app::finite_in(-jig::kMaxCoordinate, jig::kMaxCoordinate));
      sub.add_option("--point-pairs", a->point_pairs, "Or the goal's point pairs: AX,AY,BX,BY,AX,AY,BX,BY [mm]")
          ->delimiter(',')->expected(8)->check(jig::app::finite_in(-jig::kMaxCoordinate, jig::kMaxCoordinate));
      sub.add_option("--support", a->support, "The id of the support (a fixed body)");
      sub.add_option("--fixed", a->fixed, "Further fixed bodies (comma-separated ids)")->delimiter(',');
      sub.add_option("--like", a->like, "Take the gripper, friction, clearance and workspace from this scene file (default: jig's defaults)");
      sub.add_flag("--no-overlap", a->no_overlap, "goal.overlap = false (a and b may not overlap when assembled)");
      sub.add_flag("--json", a->json, "Print the polygons found as one JSON object on stdout");
      return [a]() {
        if (!a->out.empty()) jig::check_writable(a->out);
        std::vector<jig::app::NamedPolygon> polys;
        for (const std::string& f : a->files) {
          const std::string text = jig::read_file(f);
          const std::string name = jig::display_name(f);
          const std::string format = a->format.empty() ? jig::app::polygon_format(jig::is_stdio(f) ? "" : f, text) : a->format;
          for (auto& p : jig::app::parse_polygons(text, format, name)) polys.push_back(std::move(p));
        }
        if (!a->ids.empty() && a->ids.size() != polys.size())
          throw jig::InputError(fmt::format("--ids: {} names for {} polygons", a->ids.size(), polys.size()));
        std::set<std::string> seen;
        for (std::size_t i = 0; i < polys.size(); ++i) {
          if (!a->ids.empty()) polys[i].id = a->ids[i];
          if (polys[i].id.empty()) polys[i].id = fmt::format("p{}", i + 1);
          if (!seen.insert(polys[i].id).second) throw jig::InputError(fmt::format("polygon id \"{}\" given twice (use --ids)", polys[i].id));
        }
        nlohmann::json list = nlohmann::json::array();
        for (const auto& p : polys) {
          jig::app::info("  {:>12}  {:4} vertices  area {:10.1f} mm^2{}\n", p.id, p.ring.size(), std::abs(area(p.ring)),
                         p.role.empty() ? "" : "  (" + p.role + ")");
          list.push_back({{"id", p.id}, {"vertices", p.ring.size()}, {"area_mm2", std::abs(area(p.ring))}, {"role", p.role}});
        }
        if (a->out.empty()) {
          if (a->json) fmt::print("{}\n", nlohmann::json{{"polygons", list}}.dump());
          return 0;
        }
        // The scene: support and --fixed (or role support/fixed) are fixed, the rest objects.
        std::string support = a->support;
        for (const auto& p : polys)
          if (p.role == "support") {
            if (!support.empty() && support != p.id)
              throw jig::InputError(fmt::format("two supports: \"{}\" and \"{}\"", support, p.id));
            support = p.id;
          }
        const std::set<std::string> fixed(a->fixed.begin(), a->fixed.end());
        for (const std::string& id : fixed)
          if (!seen.count(id)) throw jig::InputError(fmt::format("--fixed: no polygon \"{}\"", id));
        if (!support.empty() && !seen.count(support)) throw jig::InputError(fmt::format("--support: no polygon \"{}\"", support));
        if (a->goal.size() != 2) throw jig::InputError("-o needs --goal A,B (the pair to assemble)");
        if (a->relative.empty() == a->point_pairs.empty())
          throw jig::InputError("-o needs exactly one of --relative TX,TY,THETA and --point-pairs AX,AY,BX,BY,AX,AY,BX,BY");
        nlohmann::json fixed_j = nlohmann::json::array(), objects_j = nlohmann::json::array();
        for (const auto& p : polys) {
          nlohmann::json ring = nlohmann::json::array();
          for (const auto& v : p.ring) ring.push_back({v.x, v.y});
          const bool is_fixed = p.id == support || fixed.count(p.id) || p.role == "fixed";
          (is_fixed ? fixed_j : objects_j).push_back({{"id", p.id}, {"polygon", ring}});
        }
        nlohmann::json goal{{"a", a->goal[0]}, {"b", a->goal[1]}, {"overlap", !a->no_overlap}};
        if (!a->relative.empty()) goal["relative"] = a->relative;
        else {
          const auto& q = a->point_pairs;
          goal["point_pairs"] = {{{q[0], q[1]}, {q[2], q[3]}}, {{q[4], q[5]}, {q[6], q[7]}}};
        }
        nlohmann::json scene{{"format", "jig-scene/1"}, {"units", "mm"}, {"fixed", fixed_j}, {"objects", objects_j}, {"goal", goal}};
        if (!support.empty()) scene["support"] = support;
        // The rest of the scene: from --like (validated as any scene), else the defaults of jig::Scene (scene.hpp).
        const jig::Scene like = a->like.empty() ? jig::Scene{} : jig::read_scene(a->like);
        scene["gripper"] = {{"max_opening", like.gripper.max_opening},
                            {"min_opening", like.gripper.min_opening},
                            {"finger_radius", like.gripper.finger_radius},
                            {"friction", like.gripper.friction}};
        scene["support_friction"] = like.support_friction;
        scene["clearance"] = like.clearance;
        if (like.workspace)
          scene["workspace"] = {{"center", {like.workspace->center.x, like.workspace->center.y}},
                                {"min_radius", like.workspace->min_radius},
                                {"max_radius", like.workspace->max_radius}};
        // Read back exactly as `jig plan` reads it: the same messages for a bad ring or goal.
        const jig::Scene parsed = jig::parse_scene(scene.dump(), jig::display_name(a->out, true));
        jig::write_scene(a->out, parsed);
        jig::app::info("scene: {} fixed, {} objects, goal {} + {} -> {}\n", parsed.fixed.size(), parsed.objects.size(),
                       a->goal[0], a->goal[1], jig::display_name(a->out, true));
        if (a->json) fmt::print("{}\n", nlohmann::json{{"polygons", list}, {"scene", jig::display_name(a->out, true)}}.dump());
        return 0;
      };
    });
}  // namespace
