// `jig check SCENE PLAN [--json]`: validates a plan by spec section 5 with the
// independent checker; prints every violation. Exit 0 valid, 1 invalid.
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/geometry/check.hpp"

namespace {
struct Options {
  std::string scene, plan;
  bool json = false;
};

const bool registered = jig::app::add_command(
    "check", "Validate a plan against its scene (spec section 5), independently of the planner",
    [](CLI::App& sub) -> jig::app::Runner {
      auto o = std::make_shared<Options>();
      sub.add_option("SCENE", o->scene, "Scene file (jig-scene/1)")->required();
      sub.add_option("PLAN", o->plan, "Plan file (jig-plan/1)")->required();
      sub.add_flag("--json", o->json, "Print {\"valid\": bool, \"violations\": [...]} on stdout");
      return [o]() {
        std::vector<std::string> warnings;
        const jig::Scene scene = jig::read_scene(o->scene, &warnings);
        const jig::Plan plan = jig::read_plan(o->plan, &warnings);
        for (const auto& w : warnings) fmt::print(stderr, "warning: {}\n", w);
        const jig::CheckReport report = jig::check_plan(scene, plan);
        nlohmann::json lines = nlohmann::json::array();
        for (const auto& v : report.violations) {
          const std::string line = jig::to_string(v, plan);
          fmt::print(stderr, "{}\n", line);
          lines.push_back(line);
        }
        if (report.valid())
          fmt::print(stderr, "valid: {} moves, ends assembled\n", plan.moves.size());
        else
          fmt::print(stderr, "invalid: {} violations\n", report.violations.size());
        if (o->json) fmt::print("{}\n", nlohmann::json{{"valid", report.valid()}, {"violations", lines}}.dump());
        return report.valid() ? 0 : 1;
      };
    });
}  // namespace
