// `jig grasps SCENE [--brute] [--json]` (../shared/spec/cli.md): enumerates the
// 3-contact candidates of the goal pair in its assembled state (both role
// choices) and counts the force-closed ones.
#include <fmt/core.h>

#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>

#include "arg_checks.hpp"
#include "command.hpp"
#include "jig/core/error.hpp"
#include "jig/core/scene.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/grasp/enumerate.hpp"

namespace {
struct GraspsArgs {
  std::string scene;
  bool brute = false;
  bool json = false;
  double spacing = 2.0;
  double smoothing = 0.0;
  int samples = 0;
};

const bool registered = jig::app::add_command(
    "grasps", "Enumerates the 3-contact grasp candidates of the goal pair in its assembled state",
    [](CLI::App& sub) -> jig::app::Runner {
      auto a = std::make_shared<GraspsArgs>();
      sub.add_option("SCENE", a->scene, "Scene file (jig-scene/1)")->required();
      sub.add_flag("--brute", a->brute, "Use the plain all-triples reference enumerator");
      sub.add_flag("--json", a->json, R"(Print {"candidates": N, "closed": N, "time_ms": T} on stdout)");
      sub.add_option("--spacing", a->spacing, "Boundary sample spacing [mm]")
          ->check(jig::app::finite_in(jig::grasp::kMinSampleSpacing, 1e6));
      sub.add_option("--smooth", a->smoothing, "Normal smoothing radius [mm] (0: edge normals)")
          ->check(jig::app::finite_in(0, jig::grasp::kMaxSmoothingRadius));
      sub.add_option("--samples", a->samples, "Samples per object (overrides --spacing)")
          ->check(CLI::Range(1, jig::grasp::kMaxSamplesPerObject));
      return [a]() {
        std::vector<std::string> warnings;
        const jig::Scene scene = jig::read_scene(a->scene, &warnings);
        for (const auto& w : warnings) fmt::print(stderr, "warning: {}\n", w);
        const auto t0 = std::chrono::steady_clock::now();
        jig::grasp::GraspOptions opt;
        opt.sampling.spacing = a->spacing;
        opt.sampling.smoothing_radius = a->smoothing;
        opt.samples_per_object = a->samples;
        jig::grasp::GraspProblem problem = [&] {
          try {
            return jig::grasp::GraspProblem::from_scene(scene, opt);
          } catch (const jig::InputError& e) {
            throw jig::InputError(fmt::format("{}: {}", a->scene, e.what()));
          }
        }();
        const auto t1 = std::chrono::steady_clock::now();
        const jig::grasp::GraspCounts c = jig::grasp::count_grasps(problem, a->brute);
        const double prep_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
        const double total_ms = prep_ms + c.enumerate_ms + c.closure_ms;
        if (a->json) {
          nlohmann::json j{{"candidates", c.candidates}, {"closed", c.closed}, {"time_ms", total_ms}};
          fmt::print("{}\n", j.dump());
        }
        fmt::print(stderr, "{} ({}): {} candidates, {} force closed\n", a->scene, a->brute ? "brute force" : "indexed",
                   c.candidates, c.closed);
        for (const jig::grasp::Role role : jig::grasp::kRoles) {
          const int h = jig::grasp::GraspProblem::held_object(role), s = jig::grasp::GraspProblem::supported_object(role);
          fmt::print(stderr, "  fingers on {} ({} samples), support on {} ({} samples): {} candidates, {} closed\n",
                     problem.object_id(h), problem.samples(h).size(), problem.object_id(s), problem.samples(s).size(),
                     c.per_role[jig::grasp::role_index(role)], c.closed_per_role[jig::grasp::role_index(role)]);
        }
        // prep_ms is all of GraspProblem::from_scene: the assembled pair, its
        // hull, the samples and each sample's finger-free, contact and hull tests.
        fmt::print(stderr, "  time: {:.1f} ms (pair and samples with their tests {:.1f}, enumeration {:.1f}, closure {:.1f})\n",
                   total_ms, prep_ms, c.enumerate_ms, c.closure_ms);
        return 0;
      };
    });
}  // namespace
