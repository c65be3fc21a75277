// `jig demo [--out DIR]`: the main job on the embedded default (datasets/demo).
// Today it runs what exists: it loads and validates the embedded scene.
#include <fmt/core.h>

#include <filesystem>

#include "command.hpp"
#include "jig/geometry/scene.hpp"

namespace {
const bool registered = jig::app::add_command(
    "demo", "The main job on the embedded default: image -> scene -> plan -> check -> pictures -> execution",
    [](CLI::App& sub) -> jig::app::Runner {
      auto out = std::make_shared<std::string>("out/demo");
      sub.add_option("--out", *out, "Folder for the demo's files");
      return [out]() {
        const std::filesystem::path scene_path = std::filesystem::path(JIG_DATASETS) / "demo" / "scene.json";
        std::vector<std::string> warnings;
        const jig::Scene scene = jig::read_scene(scene_path, &warnings);
        for (const auto& w : warnings) fmt::print(stderr, "warning: {}\n", w);
        std::filesystem::create_directories(*out);
        fmt::print("demo scene {}: {} fixed bodies, {} objects, goal {} + {}\n", scene_path.string(),
                   scene.fixed.size(), scene.objects.size(), scene.goal.a, scene.goal.b);
        fmt::print("planner not built yet: no plan is made (see the open issues)\n");
        return 0;
      };
    });
}  // namespace
