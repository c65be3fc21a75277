// `jig replay SCENE PLAN [--trials N] [--noise] [--seed S] [--json] [--png FILE] [--svg FILE]`:
// replays the plan in the 2D physics world (jig::physics, Box2D) with the
// scene's "physics" parameters. Exit 0 when the unperturbed replay ends
// assembled, 1 with the physical failure named, 2 bad input. --trials N
// replays N times (perturbed with --noise: start poses 0.5 mm / 1 degree,
// frictions and grip force +-30%) and reports the success rate.
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>

#include "arg_checks.hpp"
#include "command.hpp"
#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"
#include "jig/core/limits.hpp"
#include "jig/draw/png.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/physics/figure.hpp"
#include "jig/physics/replay.hpp"

namespace {
struct Options {
  std::string scene, plan, png, svg;
  int trials = 1;
  bool noise = false, json = false, strict = false, carried = false;
  std::uint64_t seed = 1;
  jig::physics::ReplayOptions replay;
  jig::physics::NoiseModel noise_model;
  double noise_deg = 1.0;
};

const bool registered = jig::app::add_command(
    "replay", "Replay a plan in a 2D physics engine with friction and forces; name the physical failure",
    [](CLI::App& sub) -> jig::app::Runner {
      auto o = std::make_shared<Options>();
      sub.add_option("SCENE", o->scene, "Scene file (jig-scene/1, optional \"physics\" object)")->required();
      sub.add_option("PLAN", o->plan, "Plan file (jig-plan/1)")->required();
      sub.add_option("--trials", o->trials, "Replays for the success rate [count]")
          ->capture_default_str()->check(CLI::Range(1, 100000));
      sub.add_flag("--noise", o->noise,
                   "Perturb each trial: start poses (0.5 mm, 1 degree), frictions and grip force (+-30%)");
      sub.add_option("--noise-mm", o->noise_model.pose_mm, "--noise: start offset per axis, uniform in +-this [mm]")
          ->capture_default_str()->check(jig::app::finite_in(0.0, 100.0));
      sub.add_option("--noise-deg", o->noise_deg, "--noise: start turn, uniform in +-this [degrees]")
          ->capture_default_str()->check(jig::app::finite_in(0.0, 180.0));
      sub.add_option("--noise-friction", o->noise_model.friction, "--noise: friction factors uniform in 1 +- this")
          ->capture_default_str()->check(jig::app::finite_in(0.0, 0.99));
      sub.add_option("--noise-grip", o->noise_model.grip, "--noise: grip force factor uniform in 1 +- this")
          ->capture_default_str()->check(jig::app::finite_in(0.0, 0.99));
      sub.add_option("--seed", o->seed, "Seed of the noise (trial i uses seed + i)")
          ->capture_default_str()->check(jig::app::decimal_digits());
      sub.add_flag("--json", o->json,
                   "Print {\"success\", \"reason\", \"trials\", \"success_rate\", ...} on stdout");
      sub.add_option("--slide-speed", o->replay.slide_speed, "Palm speed along the slide [mm/s]")
          ->capture_default_str()->check(jig::app::finite_in(0.1, 1000.0));
      sub.add_option("--close-speed", o->replay.close_speed, "Finger speed closing and opening [mm/s]")
          ->capture_default_str()->check(jig::app::finite_in(0.1, 1000.0));
      sub.add_option("--finger-gap", o->replay.finger_gap, "Each finger's gap to the object before closing [mm]")
          ->capture_default_str()->check(jig::app::finite_in(0.0, 10.0));
      // The final checks accept the goal itself or the plan carried from the
      // perturbed start (default); these keep one reference.
      auto* strict = sub.add_flag("--strict", o->strict,
                                  "Final checks against the unperturbed goal only: a start error the open-loop plan "
                                  "carries is a failure");
      sub.add_flag("--carried", o->carried,
                   "Final checks against where the plan carries each object from its start only: a start error "
                   "the physics takes out is a failure")
          ->excludes(strict);
      sub.add_flag("--move-checks", o->replay.move_checks,
                   "A slip or turn within a move beyond 1 mm / 1 degree fails at once, even when the end "
                   "state is within the tolerances (default: it names the failure when the end state fails)");
      sub.add_option("--png", o->png, "Write a strip of the replay's frames as PNG");
      sub.add_option("--svg", o->svg, "Write a strip of the replay's frames as SVG");
      return [o]() {
        if (jig::is_stdio(o->scene) && jig::is_stdio(o->plan))
          throw jig::InputError("SCENE and PLAN cannot both be - (stdin)");
        std::vector<std::string> warnings;
        const std::string scene_text = jig::read_file(o->scene);
        const jig::Scene scene = jig::parse_scene(scene_text, jig::display_name(o->scene), &warnings);
        const jig::physics::Params params =
            jig::physics::parse_params(scene_text, jig::display_name(o->scene), &warnings);
        const jig::Plan plan = jig::read_plan(o->plan, &warnings);
        for (const auto& w : warnings) fmt::print(stderr, "warning: {}\n", w);
        for (std::size_t i = 0; i < plan.moves.size(); ++i)
          if (std::none_of(scene.objects.begin(), scene.objects.end(),
                           [&](const jig::Body& b) { return b.id == plan.moves[i].object; }))
            throw jig::InputError(fmt::format("{}: moves[{}].object: \"{}\" is not an object of {}",
                                              jig::display_name(o->plan), i, plan.moves[i].object,
                                              jig::display_name(o->scene)));
        jig::physics::ReplayOptions options = o->replay;
        using Ref = jig::physics::ReplayOptions::FinalReference;
        options.final_reference = o->strict ? Ref::goal : o->carried ? Ref::carried : Ref::goal_or_carried;
        options.record_frames = !o->png.empty() || !o->svg.empty();
        const auto t0 = std::chrono::steady_clock::now();
        const jig::physics::ReplayResult r = jig::physics::replay(scene, plan, params, options);
        const double replay_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        jig::physics::TrialsResult t;
        if (o->trials > 1 || o->noise) {
          jig::physics::NoiseModel model = o->noise_model;
          model.pose_rad = o->noise_deg * 0.017453292519943295;
          t = jig::physics::replay_trials(scene, plan, params, o->trials, o->noise, o->seed, options, model);
        } else {
          t.trials = 1;
          t.successes = r.success ? 1 : 0;
          t.success_rate = t.successes;
          if (!r.success) t.failures[jig::physics::key(r.failure)] = 1;
        }
        fmt::print(stderr, "replay      {} ({} steps, {:.0f} ms)\n", r.reason, r.steps, replay_ms);
        if (r.success)
          for (const auto& e : r.events) fmt::print(stderr, "  event     {} (the end state is within the tolerances)\n", e);
        if (o->trials > 1 || o->noise) {
          std::string f;
          for (const auto& [k, n] : t.failures) f += fmt::format(" {}={}", k, n);
          fmt::print(stderr, "trials      {}{}: success rate {:.3f}{}\n", t.trials, o->noise ? " with noise" : "",
                     t.success_rate, f);
        }
        if (options.record_frames) {
          const jig::draw::Canvas canvas = jig::physics::replay_strip(scene, r);
          if (!o->svg.empty()) jig::draw::write_svg(o->svg, canvas);
          if (!o->png.empty()) jig::draw::write_png(o->png, canvas);
        }
        if (o->json) {
          nlohmann::json fails = nlohmann::json::object();
          for (const auto& [k, n] : t.failures) fails[k] = n;
          nlohmann::json j{{"success", r.success},     {"reason", r.reason},
                           {"trials", t.trials},       {"success_rate", t.success_rate},
                           {"failure", jig::physics::key(r.failure)}, {"move", r.move},
                           {"failures", fails},        {"steps", r.steps},
                           {"time_ms", replay_ms}};
          j["events"] = r.events;
          if (o->trials > 1 || o->noise) j["trial_reasons"] = t.reasons;
          fmt::print("{}\n", j.dump());
        }
        return r.success ? 0 : 1;
      };
    });
}  // namespace
