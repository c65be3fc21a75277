// `jig demo [--out DIR]`: the main job on the embedded default (datasets/demo):
// scene -> plan -> independent check -> pictures -> execution on an in-process
// simulated AX-12 bus (the default arm of datasets/arm). Prints a summary.
#include <fmt/core.h>

#include <filesystem>

#include "command.hpp"
#include "jig/arm/config.hpp"
#include "jig/arm/exec_log.hpp"
#include "jig/arm/executor.hpp"
#include "jig/arm/sim.hpp"
#include "jig/arm/trajectory.hpp"
#include "jig/geometry/check.hpp"
#include "jig/geometry/error.hpp"
#include "jig/geometry/scene.hpp"
#include "jig/grasp/planner.hpp"
#include "plan_output.hpp"

namespace {
const bool registered = jig::app::add_command(
    "demo", "The main job on the embedded default: scene -> plan -> check -> pictures -> execution on the simulated arm",
    [](CLI::App& sub) -> jig::app::Runner {
      auto out = std::make_shared<std::string>("out/demo");
      sub.add_option("--out", *out, "Folder for the demo's files")->capture_default_str();
      return [out]() {
        namespace fs = std::filesystem;
        const fs::path dir = *out;
        std::error_code ec;
        fs::create_directories(dir, ec);
        if (ec) throw jig::InputError(fmt::format("{}: cannot create folder ({})", dir.string(), ec.message()));
        const fs::path scene_path = fs::path(JIG_DATASETS) / "demo" / "scene.json";
        std::vector<std::string> warnings;
        const jig::Scene scene = jig::read_scene(scene_path, &warnings);
        const jig::arm::ArmConfig arm = jig::arm::read_arm_config(jig::arm::default_arm_config_path(), &warnings);
        for (const auto& w : warnings) fmt::print(stderr, "warning: {}\n", w);
        fmt::print(stderr, "scene   {}: {} fixed, {} objects; goal {} + {}\n", scene_path.string(), scene.fixed.size(),
                   scene.objects.size(), scene.goal.a, scene.goal.b);

        jig::grasp::PlannerOptions po;
        po.arm = jig::grasp::ArmReach{{arm.X_WB.tx, arm.X_WB.ty}, arm.motion.yaw_tolerance};
        const jig::Plan plan = jig::grasp::plan_assembly(scene, po);
        const fs::path plan_path = dir / "plan.json", svg = dir / "plan.svg", png = dir / "plan.png";
        jig::app::write_plan_outputs(scene, plan, plan_path, svg, png);
        if (!plan.solved) {
          fmt::print(stderr, "plan    infeasible: {} ({:.0f} ms) -> {}\n", *plan.reason, plan.stats.time_ms, plan_path.string());
          return 1;
        }
        fmt::print(stderr, "plan    solved: {} moves, {} candidates, {} backtracks, {:.0f} ms -> {}\n", plan.moves.size(),
                   plan.stats.candidates, plan.stats.backtracks, plan.stats.time_ms, plan_path.string());
        for (std::size_t i = 0; i < plan.moves.size(); ++i) {
          const jig::Move& m = plan.moves[i];
          fmt::print(stderr, "        {}. {} {}: slide {:.1f} mm{}\n", i + 1, jig::to_string(m.role), m.object, m.distance,
                     m.contact ? fmt::format(" to touch {}", m.contact->body) : "");
        }
        const jig::CheckReport report = jig::check_plan(scene, plan);
        for (const auto& v : report.violations) fmt::print(stderr, "        {}\n", jig::to_string(v, plan));
        fmt::print(stderr, "check   {}\n", report.valid() ? "valid (independent checker, spec section 5)" : "INVALID");
        fmt::print(stderr, "picture {} and {}\n", svg.string(), png.string());
        if (!report.valid()) return 1;

        const jig::arm::TrajectoryResult traj = jig::arm::plan_trajectory(plan, arm);
        if (!traj.trajectory) {
          fmt::print(stderr, "arm     not executable on {}: {}\n", arm.name, traj.error);
          return 1;
        }
        jig::arm::SimOptions so;
        so.ids = arm.servo_ids();
        so.time_scale = 20;  // simulated motion runs 20x faster than real time
        jig::arm::SimTransport transport(so);
        jig::arm::BusOptions bo;
        bo.timeout = std::chrono::microseconds(static_cast<long>(arm.bus.timeout_ms * 1000));
        bo.retries = arm.bus.retries;
        jig::arm::Bus bus(transport, bo);
        const fs::path log_path = dir / "exec.jsonl";
        jig::arm::ExecLog log(log_path);
        const jig::arm::ExecReport er = jig::arm::execute(*traj.trajectory, arm, bus, &log);
        log.finish();
        if (er.status != jig::arm::ExecStatus::done) {
          fmt::print(stderr, "arm     stopped at step {}/{}: {}\n", er.steps_done, er.steps_total, er.reason);
          return 3;
        }
        fmt::print(stderr, "arm     executed on the simulated AX-12 bus: {} moves, {} steps, {:.1f} s of motion, {} sync writes -> {}\n",
                   er.moves, er.steps_done, er.nominal_motion_s, er.sync_writes, log_path.string());
        return 0;
      };
    });
}  // namespace
