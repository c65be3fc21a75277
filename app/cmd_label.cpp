// `jig label SCENE... -o LABELS.csv` (../shared/spec/cli.md): labelled grasps
// (spec section 8) from the analytic grasp quality: good = exact 3-contact
// force closure and Ferrari-Canny epsilon >= --epsilon. Scenes come from the
// files given and/or from real outlines (--real N pairs outlines of
// ../shared/datasets, ESICUP and MPEG-7).
#include <fmt/core.h>

#include <filesystem>
#include <memory>
#include <set>

#include "command.hpp"
#include "jig/geometry/error.hpp"
#include "jig/geometry/scene.hpp"
#include "jig/grasp/labelling.hpp"

namespace {
struct LabelArgs {
  std::vector<std::string> scenes;
  std::string out;
  int real = 0;
  std::string datasets = (std::filesystem::path(JIG_DATASETS).parent_path().parent_path() / "shared" / "datasets").string();
  std::string write_scenes;
  jig::grasp::LabelOptions opt;
};

void progress(std::size_t done, std::size_t total, const std::string& what) {
  const int width = 30;
  const int fill = total ? static_cast<int>(width * done / total) : width;
  fmt::print(stderr, "\r[{}{}] {}/{} {}", std::string(fill, '#'), std::string(width - fill, '-'), done, total, what);
  if (done == total) fmt::print(stderr, "\n");
}

const bool registered = jig::app::add_command(
    "label", "Writes labelled grasps (spec section 8) from the analytic grasp quality",
    [](CLI::App& sub) -> jig::app::Runner {
      auto a = std::make_shared<LabelArgs>();
      sub.add_option("SCENE", a->scenes, "Scene files (jig-scene/1)");
      sub.add_option("-o,--output", a->out, "Labels CSV to write")->required();
      sub.add_option("--real", a->real, "Also label N scenes made by pairing real outlines")->check(CLI::NonNegativeNumber);
      sub.add_option("--datasets", a->datasets, "Folder of the real datasets (for --real)");
      sub.add_option("--write-scenes", a->write_scenes, "Folder to save the generated scenes in");
      sub.add_option("--per-scene", a->opt.per_scene, "Labels per scene (half good, half bad)")->check(CLI::PositiveNumber);
      sub.add_option("--epsilon", a->opt.epsilon_min, "Good: force closed and epsilon >= this")->check(CLI::NonNegativeNumber);
      sub.add_option("--spacing", a->opt.spacing, "Boundary sample spacing [mm]")->check(CLI::PositiveNumber);
      sub.add_option("--noise", a->opt.noise_sigma, "Features from a contour jittered by N(0, sigma) [mm]")
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--smooth", a->opt.smoothing_radius, "Normals smoothed over +-R of arc on the noisy contour [mm]")
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--simplify", a->opt.simplify_tolerance,
                     "Noisy contour simplified to this tolerance before measuring, as vision does [mm]")
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--seed", a->opt.seed, "Random seed");
      return [a]() {
        std::vector<std::pair<std::string, jig::Scene>> scenes;
        for (const auto& f : a->scenes) {
          std::vector<std::string> warnings;
          scenes.emplace_back(f, jig::read_scene(f, &warnings));
          for (const auto& w : warnings) fmt::print(stderr, "warning: {}\n", w);
        }
        if (a->real > 0) {
          std::vector<std::vector<jig::Vec2d>> outlines;
          std::vector<std::string> names;
          jig::grasp::real_outlines(a->datasets, outlines, names);
          if (outlines.size() < 2)
            throw jig::InputError(fmt::format("--real: no outlines found in \"{}\" (esicup/, mpeg7/)", a->datasets));
          auto made = jig::grasp::scenes_from_outlines(outlines, names, a->real, a->opt.seed);
          for (std::size_t i = 0; i < made.size(); ++i) {
            const std::string name = fmt::format("real{:04d}", i);
            if (!a->write_scenes.empty()) {
              std::filesystem::create_directories(a->write_scenes);
              jig::write_scene(std::filesystem::path(a->write_scenes) / (name + ".json"), made[i]);
            }
            scenes.emplace_back(name, std::move(made[i]));
          }
        }
        if (scenes.empty()) throw jig::InputError("no scenes: give SCENE files and/or --real N");
        std::vector<jig::grasp::LabelledGrasp> all;
        jig::grasp::LabelStats stats;
        for (std::size_t i = 0; i < scenes.size(); ++i) {
          jig::grasp::LabelOptions o = a->opt;
          o.seed = a->opt.seed * 1000003 + i;
          try {
            const auto rows = jig::grasp::label_scene(scenes[i].second, o, &stats);
            all.insert(all.end(), rows.begin(), rows.end());
          } catch (const jig::InputError& e) {
            throw jig::InputError(fmt::format("{}: {}", scenes[i].first, e.what()));
          }
          progress(i + 1, scenes.size(), "scenes labelled");
        }
        if (all.empty()) throw jig::InputError("no grasp could be labelled in the scenes given");
        std::set<std::string> objects;
        for (const auto& [name, sc] : scenes) objects.insert(sc.goal.a), objects.insert(sc.goal.b);
        fmt::print(stderr, "{} distinct objects in the goal pairs\n", objects.size());
        jig::grasp::write_labels(a->out, all);
        fmt::print(stderr, "{}: {} labels ({} good, {} bad) from {} scenes, {} triples tried\n", a->out, all.size(),
                   stats.good, stats.bad, scenes.size(), stats.tried);
        return 0;
      };
    });
}  // namespace
