// `jig exec PLAN --port DEV [--baud 1000000] [--arm ARM.json] [--dry-run [--json]] [--speed S]`:
// checks every waypoint of the plan against the arm's limits before the first
// command, then executes it on the AX-12 bus behind DEV. Exit 0 done, 1 plan
// not executable, 2 bad input, 3 device or bus failure (the arm is stopped),
// 130 interrupted by SIGINT/SIGTERM (the arm stopped as arm.bus.on_stop says;
// a second signal turns the torque off; the log ends with status "interrupted").
#include <fmt/core.h>

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include "arg_checks.hpp"
#include "command.hpp"
#include "ui.hpp"
#include "jig/draw/png.hpp"
#include "jig/geometry/scene_io.hpp"
#include "interrupt.hpp"
#include "jig/arm/bus.hpp"
#include "jig/arm/config.hpp"
#include "jig/arm/exec_log.hpp"
#include "jig/arm/executor.hpp"
#include "jig/arm/picture.hpp"
#include "jig/arm/trajectory.hpp"
#include "jig/arm/transport.hpp"
#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"
#include "jig/core/plan.hpp"

namespace {
// [mm, rad] how far a move's `to` may be from pre + distance * direction (files carry rounded doubles).
constexpr double kSlideEndTolerance = 1e-3;

struct ExecArgs {
  std::string plan, port, arm, log = "jig-exec.jsonl", svg, png, scene;
  unsigned baud = 0;
  double speed = 1;
  bool dry_run = false, json = false;
};

const bool registered = jig::app::add_command(
    "exec", "Executes a plan on the AX-12 arm behind DEV (checks every target against the limits first)",
    [](CLI::App& sub) -> jig::app::Runner {
      auto a = std::make_shared<ExecArgs>();
      sub.add_option("PLAN", a->plan, "Plan file (jig-plan/1)")->required();
      sub.add_option("--port", a->port, "Serial device (USB adapter or the pty of jig sim)");
      sub.add_option("--baud", a->baud, "Baud rate (default: the arm file's, 1000000)")->check(CLI::Range(1200u, 4500000u));
      sub.add_option("--arm", a->arm, "Arm description (default datasets/arm/arm.json)");
      sub.add_flag("--dry-run", a->dry_run, "Print the packet sequence (with --json: as one JSON object); no port");
      sub.add_option("--speed", a->speed, "Scale every joint's and the gripper's max speed by S, 0 < S <= 1")
          ->check(jig::app::finite_above(0.0, 1.0))->capture_default_str();
      sub.add_option("--log", a->log, "Execution log, JSONL: every command and reply")->capture_default_str();
      sub.add_option("--svg", a->svg, "Top-down picture of the trajectory (written before any motion)");
      sub.add_option("--png", a->png, "The same picture as PNG");
      sub.add_option("--scene", a->scene, "With --svg: draw the scene's bodies under the trajectory (at the start and where the plan leaves them)");
      sub.add_flag("--json", a->json, "Print the summary as one JSON object on stdout");
      return [a]() {
        // Counted from here on: a signal while reading files still ends in 130 before any motion.
        const std::atomic<int>* interrupt = a->dry_run ? nullptr : &jig::app::install_interrupt_handlers();
        std::vector<std::string> warnings;
        const jig::Plan plan = jig::read_plan(a->plan, &warnings);
        // The arm follows pre and the slide (direction, distance); `to` must be
        // where that slide ends (spec: pre = to - distance * direction), else
        // the file does not say one motion.
        for (std::size_t i = 0; i < plan.moves.size(); ++i) {
          const jig::Move& m = plan.moves[i];
          const jig::Vec2d end{m.pre.tx + m.direction.x * m.distance, m.pre.ty + m.direction.y * m.distance};
          const double off = std::hypot(end.x - m.to.tx, end.y - m.to.ty);
          if (!(off <= kSlideEndTolerance) || !(std::abs(m.to.theta - m.pre.theta) <= kSlideEndTolerance))
            throw jig::InputError(fmt::format(
                "{}: move {} ({}): to ({}, {}, {}) is not pre slid by distance along direction (ends at ({}, {}), {} mm off)",
                a->plan, i + 1, m.object, m.to.tx, m.to.ty, m.to.theta, end.x, end.y, off));
        }
        const auto arm_path = a->arm.empty() ? jig::arm::default_arm_config_path() : std::filesystem::path(a->arm);
        // --speed: slower joints before the trajectory is timed (speeds, step durations and timeouts follow).
        const jig::arm::ArmConfig arm = jig::arm::read_arm_config(arm_path, &warnings).slowed(a->speed);
        for (const auto& w : warnings) fmt::print(stderr, "warning: {}\n", w);
        const auto tr = jig::arm::plan_trajectory(plan, arm);
        if (!tr.trajectory) {
          fmt::print(stderr, "jig: plan not executable: {}\n", tr.error);
          if (a->json) fmt::print("{}\n", nlohmann::json{{"status", "rejected"}, {"reason", tr.error}}.dump());
          return 1;
        }
        const auto& traj = *tr.trajectory;
        if (!a->svg.empty() || !a->png.empty()) {
          std::vector<jig::arm::PictureBody> bodies;
          if (!a->scene.empty()) {
            const jig::Scene scene = jig::read_scene(a->scene);
            for (const jig::Move& m : plan.moves)
              if (!scene.find(m.object))
                throw jig::InputError(fmt::format("--scene {}: no body \"{}\" (moved by {}): not the plan's scene",
                                                  jig::display_name(a->scene), m.object, jig::display_name(a->plan)));
            for (const jig::Body& b : scene.fixed) bodies.push_back({b.id, b.polygon, false});
            for (const jig::Body& b : scene.objects) {
              bodies.push_back({b.id, b.polygon, true});
              const auto it = plan.final_poses.find(b.id);
              if (it == plan.final_poses.end()) continue;
              std::vector<jig::Vec2d> moved;
              for (const jig::Vec2d& v : b.polygon) moved.push_back(it->second.apply(v));
              bodies.push_back({b.id, std::move(moved), false});
            }
          } else {
            jig::app::detail("exec: a picture without --scene: the picture shows no bodies\n");
          }
          const jig::draw::Canvas picture = jig::arm::trajectory_canvas(traj, arm, bodies);
          std::vector<std::pair<std::filesystem::path, std::string>> files;
          if (!a->svg.empty()) files.emplace_back(a->svg, picture.to_svg());
          if (!a->png.empty()) {
            const auto bytes = jig::draw::to_png(picture);
            files.emplace_back(a->png, std::string(bytes.begin(), bytes.end()));
          }
          jig::write_files_atomic(files);
        }
        if (a->dry_run && a->json) {
          const auto d = jig::arm::dry_run(traj, arm);
          nlohmann::json packets = nlohmann::json::array();
          for (const auto& p : d.packets)
            packets.push_back({{"section", p.section}, {"hex", jig::arm::hex(p.bytes)}, {"what", p.what}});
          fmt::print("{}\n", nlohmann::json{{"status", "ok"},
                                            {"moves", d.moves},
                                            {"steps", d.steps},
                                            {"nominal_motion_s", d.nominal_motion_s},
                                            {"speed", a->speed},
                                            {"packets", packets}}
                                 .dump());
          return 0;
        }
        if (a->dry_run) {
          // (--dry-run --json is handled above: one JSON object)
          for (const auto& line : jig::arm::dry_run_lines(traj, arm)) fmt::print("{}\n", line);
          return 0;
        }
        if (a->port.empty()) throw jig::InputError("jig exec: --port DEV is required (or --dry-run)");
        const unsigned baud = a->baud ? a->baud : arm.bus.baud;
        if (interrupt->load() > 0) {
          fmt::print(stderr, "jig: interrupted before the port was opened (no motion)\n");
          return jig::app::kExitInterrupted;
        }
        auto transport = jig::arm::open_serial(a->port, baud);
        jig::arm::Bus bus(*transport, jig::arm::bus_options(arm));
        jig::arm::ExecLog log(a->log);
        fmt::print(stderr, "jig exec: {} moves, {} steps on {} ({} baud)\n", traj.moves, traj.steps.size(), a->port, baud);
        jig::arm::ExecOptions eo;
        eo.interrupt = interrupt;
        const auto rep = jig::arm::execute(traj, arm, bus, &log, eo);
        log.finish();
        const bool done = rep.status == jig::arm::ExecStatus::done;
        const bool interrupted = rep.status == jig::arm::ExecStatus::interrupted;
        const double rtt = rep.bus.replies ? rep.bus.round_trip_us_sum / static_cast<double>(rep.bus.replies) : 0.0;
        fmt::print(stderr,
                   "jig exec: {}: {}/{} steps, {} moves, {:.2f} s of motion (nominal), {:.2f} s wall; {} commands, "
                   "{} retries, {} timeouts, {} goal resends; round trip {:.0f} us mean, {:.0f} us max; log {}\n",
                   jig::arm::to_string(rep.status), rep.steps_done, rep.steps_total, rep.moves, rep.nominal_motion_s,
                   rep.wall_s, rep.bus.commands, rep.bus.retries, rep.bus.timeouts, rep.goal_resends, rtt,
                   rep.bus.round_trip_us_max, log.path().string());
        if (interrupted)
          fmt::print(stderr, "jig: interrupted: the arm is stopped ({})\n",
                     arm.bus.on_stop == jig::arm::StopMode::torque_off || interrupt->load() > 1 ? "torque off"
                                                                                                 : "holding position");
        else if (!done)
          fmt::print(stderr, "jig: stopped: {}\n", rep.reason);
        if (a->json)
          fmt::print("{}\n", nlohmann::json{{"status", jig::arm::to_string(rep.status)},
                                            {"reason", rep.reason},
                                            {"servo", rep.servo ? nlohmann::json(*rep.servo) : nlohmann::json()},
                                            {"moves", rep.moves},
                                            {"steps", rep.steps_total},
                                            {"steps_done", rep.steps_done},
                                            {"nominal_motion_s", rep.nominal_motion_s},
                                            {"wall_s", rep.wall_s},
                                            {"commands", rep.bus.commands},
                                            {"retries", rep.bus.retries},
                                            {"timeouts", rep.bus.timeouts},
                                            {"goal_resends", rep.goal_resends},
                                            {"rtt_us", {{"mean", rtt}, {"max", rep.bus.round_trip_us_max}}},
                                            {"log", log.path().string()}}
                                 .dump());
        return done ? 0 : interrupted ? jig::app::kExitInterrupted : 3;
      };
    });
}  // namespace
