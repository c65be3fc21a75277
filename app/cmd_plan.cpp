// `jig plan SCENE -o PLAN [--svg FILE] [--png FILE] [--geojson FILE] [--ranker R] [--seed N]
// [--time-limit S] [--brute] [--json] [--max-grasps N] [--positions-per-edge N]
// [--insert-directions N] [--finger-pairs N] [--clear-attempts N]`: plans
// (spec section 5), writes a jig-plan/1 file; exit 1 when infeasible (the file
// then says why). The search flags set PlannerOptions / SearchParams
// (planner.hpp); a bad value is an InputError (exit 2). `--physics` replays
// every plan the checker accepts in the physics world (jig::physics, the
// scene's "physics" object) and rejects those that fail, so the search
// backtracks to the next grasp; with `--physics-trials N` a plan must also
// succeed in at least `--physics-rate` of N noisy replays. The rejections are
// counted ("physics_rejections" in --json, with "physics_replays" run); the
// noisy replays of a plan stop at the first that decides its verdict
// (physics::passes_trials). `--physics-fallback`: when no plan passes the
// noisy trials (time limit, or the search exhausted), the first plan that
// passed its unperturbed replay is kept (a ladder: robust when found in time). `--friction-margin M` plans on a
// copy of the scene whose gripper and support frictions are multiplied by M
// (<= 1): a grasp closed with less friction is closed with more (the friction
// cones only widen), so the plan is also checked, and must pass, against the
// real scene (check_plan); it is meant to keep grasps away from the cones'
// edges, where a real friction drop makes them slip. `--margin-fallback`: when
// the margin leaves no plan and the search ended before the time limit, the
// scene's own frictions are planned with in the time left (the margin costs
// the instances whose every grasp needs the scene's full friction).
#include <fmt/core.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <unistd.h>
#include <exception>
#include <functional>
#include <memory>
#include <atomic>
#include <mutex>
#include <optional>
#include <thread>
#include <nlohmann/json.hpp>

#include "arg_checks.hpp"
#include "arm_rule.hpp"
#include "command.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/geometry/check.hpp"
#include "jig/arm/config.hpp"
#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"
#include "jig/core/limits.hpp"
#include "jig/grasp/planner.hpp"
#include "jig/physics/replay.hpp"
#include "plan_output.hpp"
#include "ui.hpp"

namespace {
struct Options {
  std::string scene, out, svg, png, geojson, ranker = "quality";
  std::uint64_t seed = 1;
  double time_limit = 60;
  double spacing = 2.0;
  std::string arm;
  bool brute = false, json = false;
  bool physics = false;      // reject plans that fail their physics replay
  int physics_trials = 0;    // noisy replays a plan must also pass (0: the unperturbed one only)
  double physics_rate = 0.9; // their least success rate
  std::uint64_t physics_seed = 1;
  bool physics_fallback = false;  // keep the first plan that passed its unperturbed replay when none passes the trials
  double friction_margin = 1.0;  // plan with the gripper's and support's frictions times this
  bool margin_fallback = false;  // no plan with the margin (search ended in time): plan with the scene's frictions
  double insert_cone = 0;        // PlannerOptions::insert_cone_margin (0: off)
  // Search (defaults: PlannerOptions / SearchParams).
  int max_grasps = jig::grasp::PlannerOptions{}.max_grasps_per_role;
  int positions_per_edge = jig::grasp::SearchParams{}.positions_per_edge;
  int insert_directions = jig::grasp::SearchParams{}.insert_directions;
  int finger_pairs = jig::grasp::SearchParams{}.max_finger_pairs;
  int clear_attempts = jig::grasp::SearchParams{}.clear_attempts;
  std::size_t max_vertices = jig::kDefaultMaxVertices;
};

// Time to draw a plan's SVG/PNG per scene vertex, kept free of planning
// under --time-limit (measured: 400k vertices in 1.3 s on a loaded 2-core machine; twice that kept) [s].
constexpr double kDrawSecondsPerVertex = 1e-5;

// When this process started, on the steady clock: /proc/self/stat's start
// time (clock ticks since boot) against the boot-time clock; now if unknown.
std::chrono::steady_clock::time_point process_start() {
  const auto now = std::chrono::steady_clock::now();
  std::FILE* f = std::fopen("/proc/self/stat", "r");
  if (!f) return now;
  char buf[1024];
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  buf[n] = 0;
  // Fields after the command name "(...)": state is field 3, starttime field 22.
  const char* p = std::strrchr(buf, ')');
  if (!p) return now;
  unsigned long long start_ticks = 0;
  int field = 2;
  for (const char* q = p + 1; *q && field < 22; ++q)
    if (*q == ' ') {
      ++field;
      if (field == 22) start_ticks = std::strtoull(q + 1, nullptr, 10);
    }
  timespec boot{};
  const long hz = ::sysconf(_SC_CLK_TCK);
  if (start_ticks == 0 || hz <= 0 || ::clock_gettime(CLOCK_BOOTTIME, &boot) != 0) return now;
  const double since_start = static_cast<double>(boot.tv_sec) + boot.tv_nsec * 1e-9 - static_cast<double>(start_ticks) / hz;
  if (!(since_start >= 0 && since_start < 60)) return now;
  return now - std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(since_start));
}

// What the worker thread (read the scene, then plan) has got so far.
struct Work {
  std::mutex m;
  std::condition_variable cv;
  std::shared_ptr<const jig::Scene> scene;  // once read
  std::optional<jig::Plan> plan;            // once planned
  std::exception_ptr error;
  bool done = false;
};

// Reads the scene and plans on a worker thread, and waits until `until`.
// The planner polls its deadline inside its long steps, but reading a huge
// file, one CGAL call on a huge polygon (a convex hull, an exact evaluation)
// or freeing its exact numbers cannot poll: past `until` the command answers
// "time limit" without waiting (the runner then ends the process), so
// --time-limit holds on every input. Returns with `done` false then. An
// exception of the worker (a bad scene) is rethrown here.
std::shared_ptr<Work> read_and_plan(const std::function<jig::Scene()>& read,
                                    const std::function<jig::Plan(const jig::Scene&)>& plan,
                                    std::chrono::steady_clock::time_point until, const std::string& label,
                                    double limit_s) {
  auto w = std::make_shared<Work>();
  std::thread worker([w, read, plan] {
    try {
      auto scene = std::make_shared<const jig::Scene>(read());
      {
        std::lock_guard lock(w->m);
        w->scene = scene;
      }
      jig::Plan p = plan(*scene);
      std::lock_guard lock(w->m);
      w->plan = std::move(p);
    } catch (...) {
      std::lock_guard lock(w->m);
      w->error = std::current_exception();
    }
    std::lock_guard lock(w->m);
    w->done = true;
    w->cv.notify_all();
  });
  // On a terminal, a status line redrawn while waiting (what, elapsed, limit).
  jig::app::Status status;
  const auto start = std::chrono::steady_clock::now();
  std::unique_lock lock(w->m);
  for (;;) {
    const auto tick = std::min(until, std::chrono::steady_clock::now() + std::chrono::milliseconds(250));
    if (w->cv.wait_until(lock, tick, [&] { return w->done; })) break;
    if (std::chrono::steady_clock::now() >= until) {
      lock.unlock();
      status.clear();
      worker.detach();  // still inside a long step; the process ends without it
      return w;
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    status.show(fmt::format("{} {}: {:.1f} s of {:g} s", w->scene ? "planning" : "reading", label, s, limit_s));
  }
  lock.unlock();
  status.clear();
  worker.join();
  if (w->error) std::rethrow_exception(w->error);
  return w;
}

// A search flag's value in [lo, hi], else an InputError naming the flag.
int checked(const char* flag, int value, int lo, int hi) {
  if (value < lo || value > hi)
    throw jig::InputError(fmt::format("{} must be in {}..{} (got {})", flag, lo, hi, value));
  return value;
}

const bool registered = jig::app::add_command(
    "plan", "Plan the assembly of the scene's goal pair; writes a jig-plan/1 file (exit 1 when infeasible)",
    [](CLI::App& sub) -> jig::app::Runner {
      auto o = std::make_shared<Options>();
      sub.add_option("SCENE", o->scene, "Scene file (jig-scene/1)")->required();
      sub.add_option("-o,--out", o->out, "Plan file to write (jig-plan/1)")->required();
      sub.add_option("--svg", o->svg, "Also draw the plan as SVG");
      sub.add_option("--png", o->png, "Also draw the plan as PNG");
      sub.add_option("--geojson", o->geojson, "Also write every body where the plan leaves it (GeoJSON FeatureCollection)");
      sub.add_option("--ranker", o->ranker, "quality | svm:MODEL | random")->capture_default_str();
      sub.add_option("--seed", o->seed, "Seed (random ranker, tie-breaking)")->capture_default_str()
          ->check(jig::app::decimal_digits());
      sub.add_option("--time-limit", o->time_limit, "Time limit [s]")->capture_default_str()
          ->check(jig::app::finite_above(0, 1e7));
      sub.add_option("--spacing", o->spacing, "Contact sample spacing [mm]")->capture_default_str()
          ->check(jig::app::finite_in(jig::grasp::kMinSampleSpacing, jig::kMaxCoordinate));
      sub.add_option("--max-vertices", o->max_vertices, "Refuse scenes with more vertices per body [count]")
          ->capture_default_str()->check(CLI::Range(std::size_t{3}, jig::kMaxLimitFlag));
      sub.add_option("--arm", o->arm, "Only moves this arm (jig-arm/1) can execute: its yaw, reach, joint and gripper limits at every waypoint (as jig exec checks)");
      sub.add_flag("--brute", o->brute, "Enumerate grasps with the brute-force reference");
      sub.add_flag("--json", o->json, "Print a one-line JSON summary on stdout");
      sub.add_option("--max-grasps", o->max_grasps, "Ranked grasps tried per role [count]")->capture_default_str();
      sub.add_option("--positions-per-edge", o->positions_per_edge, "Placements tried along each support edge [count, 1..5]")
          ->capture_default_str();
      sub.add_option("--insert-directions", o->insert_directions, "Evenly spaced insertion directions tried [count]")
          ->capture_default_str();
      sub.add_option("--finger-pairs", o->finger_pairs, "Two-finger pairs tried per moved body [count]")
          ->capture_default_str();
      sub.add_option("--clear-attempts", o->clear_attempts, "Support-move attempts, each after clearing a blocker [count]")
          ->capture_default_str();
      sub.add_flag("--physics", o->physics,
                   "Replay each plan in the physics world (as jig replay) and reject those that fail: the search backtracks");
      sub.add_option("--physics-trials", o->physics_trials,
                     "--physics: noisy replays each plan must also pass (jig replay --noise) [count]")
          ->capture_default_str()->check(CLI::Range(0, 1000));
      sub.add_option("--physics-rate", o->physics_rate, "--physics: least success rate over the noisy replays")
          ->capture_default_str()->check(jig::app::finite_in(0.0, 1.0));
      sub.add_option("--physics-seed", o->physics_seed, "--physics: seed of the noise (trial i uses seed + i)")
          ->capture_default_str()->check(jig::app::decimal_digits());
      sub.add_flag("--physics-fallback", o->physics_fallback,
                   "--physics-trials: when no plan passes the noisy replays (time limit, or the search exhausted), keep "
                   "the first plan that passed its unperturbed replay (\"physics_fallback\" in --json)");
      sub.add_option("--friction-margin", o->friction_margin,
                     "Plan as if the gripper's and support's frictions were this fraction of the scene's (the plan is "
                     "checked against the real scene): grasps away from the friction cones' edges")
          ->capture_default_str()->check(jig::app::finite_in(0.05, 1.0));
      sub.add_flag("--margin-fallback", o->margin_fallback,
                   "--friction-margin: when no plan is found with the margin and the search ended before the time "
                   "limit, plan again with the scene's own frictions in the time left (\"margin_fallback\" in --json)");
      sub.add_option("--insert-cone", o->insert_cone,
                     "Insert only along directions within atan(M * support_friction) of the support's inward normal at "
                     "the support contact, that normal first (0: off): the push presses the supported object into its support")
          ->capture_default_str()->check(jig::app::finite_in(0.0, 1.0));
      return [o]() {
        // --time-limit bounds the whole command, from the start of the process
        // (loading its shared libraries counts) through reading the scene.
        const auto t0 = process_start();
        jig::grasp::PlannerOptions po;
        constexpr int kMax = 1000000;  // a sanity bound on counts
        po.max_grasps_per_role = checked("--max-grasps", o->max_grasps, 1, kMax);
        po.search.positions_per_edge = checked("--positions-per-edge", o->positions_per_edge, 1,
                                               static_cast<int>(po.search.edge_positions.size()));
        po.search.insert_directions = checked("--insert-directions", o->insert_directions, 0, kMax);
        po.search.max_finger_pairs = checked("--finger-pairs", o->finger_pairs, 1, kMax);
        po.search.clear_attempts = checked("--clear-attempts", o->clear_attempts, 1, kMax);
        if (o->physics_fallback && (!o->physics || o->physics_trials < 1))
          throw jig::InputError("--physics-fallback needs --physics with --physics-trials N >= 1");
        if (o->margin_fallback && !(o->friction_margin < 1.0))
          throw jig::InputError(fmt::format("--margin-fallback needs --friction-margin M < 1 (got {})", o->friction_margin));
        if (o->json && jig::is_stdio(o->out)) throw jig::InputError("-o - and --json both write stdout: give -o a file");
        jig::app::check_plan_outputs(o->out, o->svg, o->png, o->geojson);  // a typo costs nothing
        std::optional<jig::arm::ArmConfig> arm;
        if (!o->arm.empty()) arm = jig::arm::read_arm_config(o->arm);
        po.ranker = o->ranker;
        po.seed = o->seed;
        po.brute = o->brute;
        po.insert_cone_margin = o->insert_cone;
        po.grasp.sampling.spacing = o->spacing;
        if (arm) po.arm = jig::app::arm_rule(*arm);
        // --time-limit bounds the whole command, reading included. The planner
        // stops `reserve` before the end (time to free its work and write the
        // files); the command stops waiting for it halfway through the reserve.
        const double reserve = std::min(1.0, 0.05 * o->time_limit);
        const auto end = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                  std::chrono::duration<double>(o->time_limit));
        // --physics: the replay's parameters come from the same scene text; the
        // rejections are counted on the planner's thread, read after it is done.
        auto physics_params = std::make_shared<jig::physics::Params>();
        auto physics_rejections = std::make_shared<std::atomic<long long>>(0);
        auto physics_replays = std::make_shared<std::atomic<long long>>(0);  // replays run, noisy ones included
        const auto read = [o, physics_params] {
          std::vector<std::string> warnings;
          jig::InputLimits limits;
          limits.max_vertices = o->max_vertices;
          const std::string text = jig::read_file(o->scene);
          jig::Scene scene = jig::parse_scene(text, jig::display_name(o->scene), &warnings, limits);
          if (o->physics) *physics_params = jig::physics::parse_params(text, jig::display_name(o->scene), &warnings);
          for (const auto& w : warnings) fmt::print(stderr, "warning: {}\n", w);
          return scene;
        };
        // --physics-fallback: the first plan that passed its unperturbed replay (planner thread only).
        auto fallback = std::make_shared<std::optional<jig::Plan>>();
        auto fell_back = std::make_shared<bool>(false);  // the plan returned is the fallback
        auto margin_fell_back = std::make_shared<bool>(false);  // planned with the scene's frictions (--margin-fallback)
        const auto plan_it = [po, t0, o, reserve, physics_params, physics_rejections, physics_replays, fallback,
                              fell_back, margin_fell_back](const jig::Scene& scene) {
          jig::grasp::PlannerOptions p = po;
          // --friction-margin: the planner sees lower frictions; every plan it
          // finishes is checked against the real scene as well.
          jig::Scene planning = scene;
          planning.gripper.friction *= o->friction_margin;
          planning.support_friction *= o->friction_margin;
          if (o->friction_margin < 1.0)
            p.accept = [&scene](const jig::Plan& plan) { return jig::check_plan(scene, plan).valid(); };
          if (o->physics)
            p.accept = [&scene, o, physics_params, physics_rejections, physics_replays, fallback,
                        real = p.accept](const jig::Plan& plan) {
              if (real && !real(plan)) return false;
              const jig::physics::Params& params = *physics_params;
              bool ok = jig::physics::replay(scene, plan, params).success;
              ++*physics_replays;
              // The noisy trials stop as soon as the verdict is known (most
              // rejected plans fail early): the same verdict as all N.
              if (ok && o->physics_trials > 0) {
                if (o->physics_fallback && !*fallback) *fallback = plan;
                int run = 0;
                ok = jig::physics::passes_trials(scene, plan, params, o->physics_trials, o->physics_rate,
                                                 o->physics_seed, &run);
                *physics_replays += run;
              }
              if (!ok) ++*physics_rejections;
              return ok;
            };
          const double read_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          // Drawing the pictures takes time in proportion to the vertices.
          std::size_t vertices = 0;
          for (const auto* list : {&scene.fixed, &scene.objects})
            for (const jig::Body& b : *list) vertices += b.polygon.size();
          const double draw_s = o->svg.empty() && o->png.empty() ? 0.0 : kDrawSecondsPerVertex * static_cast<double>(vertices);
          p.time_limit_s = std::max(1e-3, o->time_limit - read_s - reserve - draw_s);
          jig::Plan result = jig::grasp::plan_assembly(planning, p);
          // --margin-fallback: the margin left no plan and the search ended in
          // time: the scene's own frictions, in the time left (the stats add up).
          if (!result.solved && o->margin_fallback && result.reason != "time limit") {
            const double used_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            jig::grasp::PlannerOptions q = p;
            q.time_limit_s = o->time_limit - used_s - reserve - draw_s;
            if (q.time_limit_s > 1e-3) {
              jig::Plan second = jig::grasp::plan_assembly(scene, q);
              second.stats.candidates += result.stats.candidates;
              second.stats.ranked += result.stats.ranked;
              second.stats.backtracks += result.stats.backtracks;
              second.stats.checker_rejections += result.stats.checker_rejections;
              second.stats.tried += result.stats.tried;
              second.stats.arm_rejections += result.stats.arm_rejections;
              second.stats.time_ms += result.stats.time_ms;
              *margin_fell_back = second.solved;
              result = std::move(second);
            }
          }
          if (!result.solved && *fallback) {
            // No plan passed the noisy trials (time limit or search exhausted):
            // the first that passed its unperturbed replay, with the search's stats.
            jig::Plan kept = **fallback;
            kept.stats = result.stats;
            kept.solved = true;
            kept.reason.reset();
            kept.detail.reset();
            *fell_back = true;
            return kept;
          }
          return result;
        };
        const auto until = end - std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                     std::chrono::duration<double>(reserve / 2));
        const std::shared_ptr<Work> work = read_and_plan(read, plan_it, until, o->scene, o->time_limit);
        std::shared_ptr<const jig::Scene> scene;
        std::optional<jig::Plan> result;
        {
          std::lock_guard lock(work->m);
          scene = work->scene;
          result = work->plan;
        }
        const bool abandoned = !result;
        // The planner thread is done (or abandoned: then it never read the fallback).
        const bool used_fallback = !abandoned && *fell_back;
        const bool used_margin_fallback = !abandoned && *margin_fell_back && !used_fallback;
        if (abandoned) {
          jig::Plan timed_out;
          timed_out.solved = false;
          timed_out.reason = "time limit";
          timed_out.stats.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
          result = std::move(timed_out);
        }
        if (o->physics && !result->solved && *physics_rejections > 0 && !result->detail)
          result->detail = fmt::format("{} plans failed their physics replay", physics_rejections->load());
        const jig::Plan& plan = *result;
        if (scene) {
          jig::app::write_plan_outputs(*scene, plan, o->out, o->svg, o->png, o->geojson);
        } else {
          // Still reading the scene at the limit: the plan file says so; no pictures.
          jig::write_file_atomic(o->out, jig::plan_to_json(plan));
          if (!o->svg.empty() || !o->png.empty() || !o->geojson.empty())
            fmt::print(stderr, "warning: no pictures: the scene was still being read at the time limit\n");
        }
        if (plan.solved)
          jig::app::info("{}: {} moves, {} candidates, {} backtracks, {:.1f} ms -> {}\n", jig::app::paint("solved", jig::app::Colour::green),
                         plan.moves.size(), plan.stats.candidates, plan.stats.backtracks, plan.stats.time_ms,
                         jig::display_name(o->out, true));
        else
          jig::app::info("{}: {}{} ({} candidates, {} backtracks, {:.1f} ms) -> {}\n",
                         jig::app::paint("infeasible", jig::app::Colour::yellow), *plan.reason,
                         plan.detail ? " (" + *plan.detail + ")" : std::string(), plan.stats.candidates,
                         plan.stats.backtracks, plan.stats.time_ms, jig::display_name(o->out, true));
        if (o->physics)
          jig::app::info("physics: {} plans rejected (failed their replay{})\n", physics_rejections->load(),
                         o->physics_trials > 0 ? fmt::format(" or under {:.0f}% of {} noisy replays", 100 * o->physics_rate,
                                                             o->physics_trials)
                                               : std::string());
        jig::app::detail("stats: {} candidates, {} ranked, {} tried, {} backtracks, {} checker rejections, {} arm rejections\n",
                         plan.stats.candidates, plan.stats.ranked, plan.stats.tried, plan.stats.backtracks,
                         plan.stats.checker_rejections, plan.stats.arm_rejections);
        if (o->json) {
          nlohmann::json j{{"status", plan.solved ? "solved" : "infeasible"},
                           {"moves", plan.moves.size()},
                           {"time_ms", plan.stats.time_ms},
                           {"candidates", plan.stats.candidates},
                           {"backtracks", plan.stats.backtracks},
                           {"checker_rejections", plan.stats.checker_rejections},
                           {"arm_rejections", plan.stats.arm_rejections}};
          if (o->margin_fallback) j["margin_fallback"] = used_margin_fallback;
          if (o->physics) {
            if (o->physics_fallback) j["physics_fallback"] = used_fallback;
            j["physics_rejections"] = physics_rejections->load();
            j["physics_replays"] = physics_replays->load();
          }
          if (plan.reason) j["reason"] = *plan.reason;
          if (plan.detail) j["detail"] = *plan.detail;
          fmt::print("{}\n", j.dump());
        }
        if (abandoned) {
          // The planner thread is still inside a long step: end the process
          // now (no destructors to wait for), stdout checked as in main.
          const bool out_ok = std::fflush(stdout) == 0 && !std::ferror(stdout);
          if (!out_ok) fmt::print(stderr, "jig: stdout: write failed ({})\n", std::strerror(errno));
          std::fflush(stderr);
          std::_Exit(out_ok ? 1 : 2);
        }
        return plan.solved ? 0 : 1;
      };
    });
}  // namespace
