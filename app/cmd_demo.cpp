// `jig demo [--out DIR] [--data DIR] [--time-limit S]`: the main job on the embedded default
// (datasets/demo), in-process: background model from the background images,
// calibration from the marks, objects in the camera image -> scene (GOAL.json
// picks support, a, b), plan (arm reach of datasets/arm), independent check,
// pictures, and execution on an in-process simulated AX-12 bus. One summary
// line per stage on stderr, with the files written into --out.
#include <fmt/core.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "arg_checks.hpp"
#include "arm_rule.hpp"
#include "auto_pair.hpp"
#include "command.hpp"
#include "jig/arm/config.hpp"
#include "jig/arm/exec_log.hpp"
#include "jig/arm/executor.hpp"
#include "jig/arm/sim.hpp"
#include "jig/arm/trajectory.hpp"
#include "jig/calib/calibration.hpp"
#include "jig/geometry/check.hpp"
#include "jig/core/data_dir.hpp"
#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"
#include "jig/core/json_fields.hpp"
#include "jig/core/scene.hpp"
#include "jig/arm/kinematics.hpp"
#include "jig/grasp/planner.hpp"
#include "jig/pair/pair.hpp"
#include "jig/vision/background.hpp"
#include "jig/vision/detect.hpp"
#include "jig/vision/image_io.hpp"
#include "jig/vision/metrics.hpp"
#include "jig/vision/scene_from_image.hpp"
#include "plan_output.hpp"

namespace {
namespace fs = std::filesystem;

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// truth.json {"polygons": {"name": [[x, y], ...], ...}} [mm]: the rendered bodies.
std::vector<jig::Body> read_truth(const fs::path& path) {
  const jig::json::Json doc = jig::json::parse(jig::read_file(path), path.string());
  const jig::json::Field root(doc, path.string());
  const jig::json::Field polys = root["polygons"];
  polys.require_object();
  std::vector<jig::Body> out;
  for (const auto& item : polys.value().items()) out.push_back({item.key(), polys[item.key()].points()});
  return out;
}

// "a = cap (IoU 0.995)": each scene body against the truth body it overlaps most.
std::string iou_summary(const jig::Scene& scene, const std::vector<jig::Body>& truth, double* worst) {
  std::string s;
  *worst = 1.0;
  std::vector<const jig::Body*> bodies;
  for (const auto& b : scene.fixed) bodies.push_back(&b);
  for (const auto& b : scene.objects) bodies.push_back(&b);
  for (const jig::Body* b : bodies) {
    double best = 0.0;
    std::string name = "?";
    for (const auto& t : truth) {
      const double iou = jig::vision::polygon_iou(b->polygon, t.polygon);
      if (iou > best) best = iou, name = t.id;
    }
    *worst = std::min(*worst, best);
    s += fmt::format("{}{} = {} {:.4f}", s.empty() ? "" : ", ", b->id, name, best);
  }
  return s;
}

int run_demo_in(const fs::path& data, const fs::path& dir, double time_limit_s, bool auto_pair);

// A failed demo leaves no folder it created (cli.md: no output after a failed write).
int run_demo(const fs::path& data, const fs::path& dir, double time_limit_s, bool auto_pair) {
  const bool existed = fs::exists(dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw jig::InputError(fmt::format("{}: cannot create folder ({})", dir.string(), ec.message()));
  try {
    return run_demo_in(data, dir, time_limit_s, auto_pair);
  } catch (...) {
    if (!existed) fs::remove_all(dir, ec);
    throw;
  }
}

int run_demo_in(const fs::path& data, const fs::path& dir, double time_limit_s, bool auto_pair) {
  using namespace jig::vision;
  std::vector<std::string> warnings;
  auto flush_warnings = [&warnings]() {
    for (const auto& w : warnings) fmt::print(stderr, "warning: {}\n", w);
    warnings.clear();
  };

  // 1. Background model from the object-free images.
  auto t0 = std::chrono::steady_clock::now();
  const std::vector<fs::path> bg_files{data / "background1.jpg", data / "background2.jpg"};
  std::vector<cv::Mat> bgs;
  for (const auto& f : bg_files) bgs.push_back(read_image(f));
  const BackgroundModel model = BackgroundModel::learn(bgs, {});
  const fs::path bg_path = dir / "background.yml";
  model.save(bg_path);
  fmt::print(stderr, "background  {} images, {} pixels, mean BGR ({:.0f}, {:.0f}, {:.0f}) ({:.0f} ms) -> {}\n",
             bgs.size(), model.pixel_count(), model.mean()[0], model.mean()[1], model.mean()[2], ms_since(t0),
             bg_path.string());

  // 2. Calibration from the marks.
  t0 = std::chrono::steady_clock::now();
  const fs::path points_path = data / "points.json";
  const auto pairs = jig::calib::read_point_pairs(points_path);
  jig::calib::Calibration cal;
  try {
    cal = jig::calib::Calibration::fit(pairs);
  } catch (const jig::InputError& e) {
    throw jig::InputError(fmt::format("{}: {}", points_path.string(), e.what()));
  }
  const jig::calib::FitReport fit = jig::calib::evaluate(cal, pairs);
  const fs::path calib_path = dir / "calib.json";
  jig::calib::save(calib_path, cal);
  fmt::print(stderr, "calib       homography from {} marks: rms {:.4f} mm, max {:.4f} mm ({:.1f} px/mm) -> {}\n",
             pairs.size(), fit.rms_mm, fit.max_mm, 1.0 / cal.mm_per_px(cal.to_pixel(cal.to_table({640, 400}))),
             calib_path.string());

  // 3. Objects in the image -> scene, with the goal's choices.
  t0 = std::chrono::steady_clock::now();
  const fs::path image_path = data / "image.jpg";
  const cv::Mat image = read_image(image_path);
  Detection det;
  try {
    det = detect(image, model, &cal, DetectParams{});
  } catch (const jig::InputError& e) {
    throw jig::InputError(fmt::format("{}: {}", image_path.string(), e.what()));
  }
  for (const auto& w : det.warnings) fmt::print(stderr, "warning: {}: {}\n", image_path.string(), w);
  const fs::path scene_path = dir / "scene.json", overlay_path = dir / "overlay.png";
  const jig::arm::ArmConfig arm = jig::arm::read_arm_config(jig::arm::default_arm_config_path(), &warnings);
  flush_warnings();
  jig::Scene scene;
  std::vector<jig::pair::Proposal> proposals;  // --auto-pair: the goals to try, best first
  if (!auto_pair) {
    const fs::path goal_path = data / "goal.json";
    const GoalSpec goal = read_goal(goal_path, &warnings);
    flush_warnings();
    scene = build_scene(det, cal, goal, goal_path.string());
    jig::write_scene(scene_path, scene);
    write_image(overlay_path, draw_overlay(image, det, &cal, 1.0));
    std::size_t vertices = 0;
    for (const auto& b : scene.fixed) vertices += b.polygon.size();
    for (const auto& b : scene.objects) vertices += b.polygon.size();
    fmt::print(stderr, "scene       {}: {} objects found, {} vertices in all; support, a, b picked by {} ({:.0f} ms) -> {}, {}\n",
               image_path.string(), det.objects.size(), vertices, goal_path.filename().string(), ms_since(t0),
               scene_path.string(), overlay_path.string());
  } else {
    // No goal.json: every component an object, the largest the support, the pair proposed
    // from the outlines (jig pair); the arm's reach annulus as the workspace.
    const jig::arm::ReachAnnulus reach = jig::arm::reach_annulus(arm);
    jig::app::AutoPair ap =
        jig::app::auto_pair_scene(det, jig::Workspace{{arm.X_WB.tx, arm.X_WB.ty}, reach.min_radius, reach.max_radius},
                                  image_path.string());
    scene = std::move(ap.scene);
    proposals = std::move(ap.proposals);
    jig::write_scene(scene_path, scene);
    write_image(overlay_path, draw_overlay(image, det, &cal, 1.0));
    fmt::print(stderr, "scene       {}: {} objects found; support {} (the largest) ({:.0f} ms) -> {}, {}\n", image_path.string(),
               det.objects.size(), *scene.support, ms_since(t0), scene_path.string(), overlay_path.string());
    jig::app::print_proposals(proposals, "pair        ");
  }
  const fs::path truth_path = data / "truth.json";
  if (fs::exists(truth_path)) {
    double worst = 0;
    const std::string s = iou_summary(scene, read_truth(truth_path), &worst);
    fmt::print(stderr, "            IoU against the rendered truth: {} (worst {:.4f})\n", s, worst);
  }

  // 4. Plan within the default arm's reach.
  jig::grasp::PlannerOptions po;
  po.time_limit_s = time_limit_s;
  po.arm = jig::app::arm_rule(arm);
  jig::Plan plan = jig::grasp::plan_assembly(scene, po);
  // --auto-pair: the next proposal when the best cannot be planned.
  for (std::size_t k = 1; !plan.solved && k < proposals.size(); ++k) {
    fmt::print(stderr, "plan        proposal {} infeasible ({}); trying proposal {}\n", k, plan.reason.value_or("?"), k + 1);
    scene = jig::pair::with_goal(scene, proposals[k]);
    jig::write_scene(scene_path, scene);
    plan = jig::grasp::plan_assembly(scene, po);
  }
  const fs::path plan_path = dir / "plan.json", svg = dir / "plan.svg", png = dir / "plan.png";
  jig::app::write_plan_outputs(scene, plan, plan_path.string(), svg.string(), png.string());
  if (!plan.solved) {
    fmt::print(stderr, "plan        infeasible: {} ({:.0f} ms) -> {}\n", *plan.reason, plan.stats.time_ms, plan_path.string());
    return 1;
  }
  fmt::print(stderr, "plan        solved: {} moves, {} candidates, {} backtracks, {:.0f} ms -> {}\n", plan.moves.size(),
             plan.stats.candidates, plan.stats.backtracks, plan.stats.time_ms, plan_path.string());
  for (std::size_t i = 0; i < plan.moves.size(); ++i) {
    const jig::Move& m = plan.moves[i];
    fmt::print(stderr, "            {}. {} {}: slide {:.1f} mm{}\n", i + 1, jig::to_string(m.role), m.object, m.distance,
               m.contact ? fmt::format(" to touch {}", m.contact->body) : "");
  }

  // 5. Independent check, pictures.
  const jig::CheckReport report = jig::check_plan(scene, plan);
  for (const auto& v : report.violations) fmt::print(stderr, "            {}\n", jig::to_string(v, plan));
  fmt::print(stderr, "check       {}\n", report.valid() ? "valid (independent checker, spec section 5)" : "INVALID");
  fmt::print(stderr, "picture     {} and {}\n", svg.string(), png.string());
  if (!report.valid()) return 1;

  // 6. Trajectory and execution on the simulated bus.
  const jig::arm::TrajectoryResult traj = jig::arm::plan_trajectory(plan, arm);
  if (!traj.trajectory) {
    fmt::print(stderr, "arm         not executable on {}: {}\n", arm.name, traj.error);
    return 1;
  }
  jig::arm::SimOptions so;
  so.ids = arm.servo_ids();
  so.time_scale = 20;  // simulated motion runs 20x faster than real time
  jig::arm::SimTransport transport(so);
  jig::arm::Bus bus(transport, jig::arm::bus_options(arm));
  const fs::path log_path = dir / "exec.jsonl";
  jig::arm::ExecLog log(log_path);
  const jig::arm::ExecReport er = jig::arm::execute(*traj.trajectory, arm, bus, &log);
  log.finish();
  if (er.status != jig::arm::ExecStatus::done) {
    fmt::print(stderr, "arm         stopped at step {}/{}: {}\n", er.steps_done, er.steps_total, er.reason);
    return 3;
  }
  fmt::print(stderr, "arm         executed on the simulated AX-12 bus: {} moves, {} steps, {:.1f} s of motion, {} sync writes -> {}\n",
             er.moves, er.steps_done, er.nominal_motion_s, er.sync_writes, log_path.string());
  fmt::print(stderr, "files       {}\n", dir.string());
  return 0;
}

const bool registered = jig::app::add_command(
    "demo",
    "The main job on the embedded default: image -> scene -> plan -> check -> pictures -> execution on the simulated arm",
    [](CLI::App& sub) -> jig::app::Runner {
      auto out = std::make_shared<std::string>("out/demo");
      auto data = std::make_shared<std::string>((jig::data_dir() / "demo").string());
      auto time_limit = std::make_shared<double>(jig::grasp::PlannerOptions{}.time_limit_s);
      auto auto_pair = std::make_shared<bool>(false);
      sub.add_option("--out", *out, "Folder for the demo's files")->capture_default_str();
      sub.add_option("--data", *data,
                     "Folder with image.jpg, background1.jpg, background2.jpg, points.json, goal.json (truth.json optional)")
          ->capture_default_str();
      sub.add_option("--time-limit", *time_limit, "Planning time limit [s]")->capture_default_str()->check(jig::app::finite_above(0, 1e7));
      sub.add_flag("--auto-pair", *auto_pair,
                   "Without goal.json: the largest object is the support and `jig pair` proposes the pair and its goal");
      return [out, data, time_limit, auto_pair]() { return run_demo(*data, *out, *time_limit, *auto_pair); };
    });
}  // namespace
