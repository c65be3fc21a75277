// `jig label SCENE... -o LABELS.csv` (../shared/spec/cli.md): labelled grasps
// (spec section 8) from the analytic grasp quality: good = exact 3-contact
// force closure and Ferrari-Canny epsilon >= --epsilon. Scenes come from the
// files given and/or from real outlines (--real N pairs outlines of
// ../shared/datasets, ESICUP and MPEG-7).
//
// --physics (issue 16): labels from physical outcomes instead. Per scene,
// --per-scene candidates (closed 3-contact grasps, both roles) are drawn; each
// is planned as the grasp of the insert move (grasp::plan_with_grasp) and its
// plan replayed in the physics world (jig::physics, the scene's "physics"
// object): good when the unperturbed replay ends assembled and at least
// --physics-rate of --physics-trials noisy replays do (what `jig plan --physics
// --physics-trials N --physics-rate R` accepts), bad otherwise. A grasp the
// planner finds no plan for is not labelled (counted as "no plan"). Cost per
// label: one plan and 1 + N replays (~150 ms each); --jobs runs grasps in parallel.
#include <fmt/core.h>

#include <cmath>
#include <numbers>
#include <filesystem>
#include <memory>
#include <random>
#include <set>
#include <atomic>
#include <mutex>
#include <thread>

#include "arg_checks.hpp"
#include "command.hpp"
#include <nlohmann/json.hpp>
#include "ui.hpp"
#include "jig/core/file_io.hpp"
#include "jig/calib/calibration.hpp"
#include "jig/core/error.hpp"
#include "jig/core/scene.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/corpus/outlines.hpp"
#include "jig/grasp/labelling.hpp"
#include "jig/physics/replay.hpp"
#include "jig/vision/background.hpp"
#include "jig/vision/detect.hpp"
#include "jig/vision/render.hpp"

namespace {
struct LabelArgs {
  std::vector<std::string> scenes;
  std::string out;
  int real = 0;
  std::string datasets = (std::filesystem::path(JIG_DATASETS).parent_path().parent_path() / "shared" / "datasets").string();
  std::string write_scenes;
  bool camera = false;
  std::size_t mpeg7_per_class = 2;
  bool json = false;
  jig::grasp::LabelOptions opt;
  // --physics
  bool physics = false;
  int physics_trials = 10;
  double physics_rate = 0.8;
  std::uint64_t physics_seed = 2001;  // apart from jig plan --physics's 1.. and the benches' 1001..
  int jobs = 1;
  double time_limit = 10;  // [s] per plan
};

constexpr int kPhysicsPerSceneDefault = 10;  // --physics: grasps drawn per scene unless --per-scene

struct PhysicsStats {
  std::size_t drawn = 0, planned = 0, assembled = 0, good = 0, bad = 0;
  long long replays = 0;
};

// --physics: labels of `grasps` (scene index, drawn grasp), in that order;
// the ones without a plan are left out. Run on `jobs` threads; the result does
// not depend on their number.
std::vector<jig::grasp::LabelledGrasp> physics_labels(
    const std::vector<std::pair<std::string, jig::Scene>>& scenes, const std::vector<jig::physics::Params>& params,
    const std::vector<std::pair<std::size_t, jig::grasp::DrawnGrasp>>& grasps, const LabelArgs& a,
    const jig::grasp::PlannerOptions& po, PhysicsStats& stats) {
  std::vector<int> label(grasps.size(), 0), assembled(grasps.size(), 0);  // label 0: no plan
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<long long> replays{0};
  std::mutex m;
  std::exception_ptr error;
  jig::app::Progress progress("grasps planned and replayed");
  const auto work = [&] {
    for (std::size_t i; (i = next++) < grasps.size();) {
      try {
        const auto& [si, g] = grasps[i];
        const jig::Scene& scene = scenes[si].second;
        const jig::Plan plan = jig::grasp::plan_with_grasp(scene, g, po);
        if (plan.solved) {
          const bool ok = jig::physics::replay(scene, plan, params[si]).success;
          assembled[i] = ok ? 1 : 0;
          const auto t = jig::physics::replay_trials(scene, plan, params[si], a.physics_trials, true, a.physics_seed);
          replays += 1 + a.physics_trials;
          label[i] = ok && t.success_rate >= a.physics_rate ? 1 : -1;
        }
      } catch (...) {
        std::lock_guard lock(m);
        if (!error) error = std::current_exception();
        next = grasps.size();
      }
      std::lock_guard lock(m);
      progress.update(++done, grasps.size());
    }
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < a.jobs; ++j) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  std::vector<jig::grasp::LabelledGrasp> out;
  stats.drawn += grasps.size();
  stats.replays += replays;
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    if (label[i] == 0) continue;
    ++stats.planned;
    stats.assembled += static_cast<std::size_t>(assembled[i]);
    (label[i] > 0 ? stats.good : stats.bad)++;
    out.push_back({grasps[i].second.grasp, label[i]});
  }
  return out;
}

// --camera: each goal object alone on the green sheet, rendered by the
// synthetic camera (vision/render.hpp defaults: 1280x800 px, about 4.6 px/mm,
// optics blur, shading, sensor noise), then jig's own chain: background model
// from two empty renders, homography from exact marks, detect() (sub-pixel
// contour, polygon simplified to 0.1 mm). The outline it finds, mapped back
// to the labelling frame, is where the features are measured.
class CameraOutlines {
 public:
  CameraOutlines()
      : model_(jig::vision::BackgroundModel::learn({empty(11), empty(12)}, {})),
        calib_(jig::calib::Calibration::fit(jig::vision::calibration_pairs(params_.camera, 3, 0, 500, 0, 320))) {}

  // Outline [mm] of `ring` (labelling frame) as seen by the camera when placed
  // under it turned by a seeded angle; empty, with the reason in `why`, unless
  // exactly one object is seen (a part thinner than the clean-up, say).
  std::vector<jig::Vec2d> see(const std::vector<jig::Vec2d>& ring, const std::string& name, std::uint64_t seed,
                              std::string& why) const {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
    for (const auto& v : ring) x0 = std::min(x0, v.x), y0 = std::min(y0, v.y), x1 = std::max(x1, v.x), y1 = std::max(y1, v.y);
    const jig::Vec2d c{(x0 + x1) / 2, (y0 + y1) / 2};
    // X_TL: the labelling frame in the table frame (rotation about c, c to a point near the view centre).
    const double th = 2 * std::numbers::pi * u(rng), ct = std::cos(th), st = std::sin(th);
    const jig::Vec2d at{params_.camera.look_at_mm.x + 60 * (u(rng) - 0.5), params_.camera.look_at_mm.y + 40 * (u(rng) - 0.5)};
    std::vector<jig::Vec2d> table;
    for (const auto& v : ring) {
      const jig::Vec2d d = v - c;
      table.push_back({at.x + ct * d.x - st * d.y, at.y + st * d.x + ct * d.y});
    }
    jig::vision::RenderParams p = params_;
    p.seed = seed;
    const cv::Mat img = jig::vision::render({{name, table, {40, 40, 200}, 0.04}}, p);
    const jig::vision::Detection det = jig::vision::detect(img, model_, &calib_);
    if (det.objects.size() != 1) {
      why = fmt::format("\"{}\" seen as {} objects (expected 1)", name, det.objects.size());
      for (const auto& w : det.warnings) why += "; " + w;
      return {};
    }
    std::vector<jig::Vec2d> back;
    for (const auto& q : det.objects[0].polygon_mm) {
      const jig::Vec2d d = q - at;
      back.push_back({c.x + ct * d.x + st * d.y, c.y - st * d.x + ct * d.y});
    }
    return back;
  }

 private:
  cv::Mat empty(std::uint64_t seed) const {
    jig::vision::RenderParams p = params_;
    p.seed = seed;
    return jig::vision::render({}, p);
  }
  jig::vision::RenderParams params_;
  jig::vision::BackgroundModel model_;
  jig::calib::Calibration calib_;
};

const bool registered = jig::app::add_command(
    "label", "Writes labelled grasps (spec section 8) from the analytic grasp quality or, with --physics, from replays",
    [](CLI::App& sub) -> jig::app::Runner {
      auto a = std::make_shared<LabelArgs>();
      sub.add_option("SCENE", a->scenes, "Scene files (jig-scene/1)");
      sub.add_option("-o,--output", a->out, "Labels CSV to write")->required();
      sub.add_option("--real", a->real, "Also label N scenes made by pairing real outlines")
          ->check(CLI::Range(0, jig::grasp::kMaxRealScenes));
      sub.add_option("--datasets", a->datasets, "Folder of the real datasets (for --real)");
      sub.add_option("--mpeg7-per-class", a->mpeg7_per_class,
                     "For --real: MPEG-7 instances per class in the pool (0: ESICUP outlines only)");
      sub.add_option("--write-scenes", a->write_scenes, "Folder to save the generated scenes in");
      sub.add_option("--per-scene", a->opt.per_scene,
                     fmt::format("Labels per scene (half good, half bad; --physics: grasps drawn, default {})",
                                 kPhysicsPerSceneDefault))
          ->check(CLI::Range(1, jig::grasp::kMaxLabelsPerScene));
      sub.add_option("--epsilon", a->opt.epsilon_min, "Good: force closed and epsilon >= this")
          ->check(jig::app::finite_in(0, 1e6));
      sub.add_option("--spacing", a->opt.spacing, "Boundary sample spacing [mm]")
          ->check(jig::app::finite_in(jig::grasp::kMinSampleSpacing, 1e6));
      sub.add_option("--noise", a->opt.noise_sigma, "Features from a contour jittered by N(0, sigma) [mm]")
          ->check(jig::app::finite_in(0, jig::grasp::kMaxLabelNoiseMm));
      sub.add_option("--smooth", a->opt.smoothing_radius, "Normals smoothed over +-R of arc on the noisy contour [mm]")
          ->check(jig::app::finite_in(0, jig::grasp::kMaxSmoothingRadius));
      sub.add_option("--simplify", a->opt.simplify_tolerance,
                     "Noisy contour simplified to this tolerance before measuring, as vision does [mm]")
          ->check(jig::app::finite_in(0, jig::grasp::kMaxLabelNoiseMm));
      sub.add_flag("--camera", a->camera,
                   "Features measured on the outlines jig's vision pipeline extracts from a rendered camera image");
      sub.add_option("--seed", a->opt.seed, "Random seed")->check(jig::app::decimal_digits());
      sub.add_flag("--json", a->json, "Print the counts as one JSON object on stdout");
      sub.add_flag("--physics", a->physics,
                   "Labels from physics: good when the grasp's plan replays assembled and in at least --physics-rate "
                   "of --physics-trials noisy replays");
      sub.add_option("--physics-trials", a->physics_trials, "--physics: noisy replays per plan (jig replay --noise) [count]")
          ->capture_default_str()->check(CLI::Range(1, 1000));
      sub.add_option("--physics-rate", a->physics_rate, "--physics: least noisy success rate of a good grasp")
          ->capture_default_str()->check(jig::app::finite_in(0.0, 1.0));
      sub.add_option("--physics-seed", a->physics_seed, "--physics: seed of the noise (trial i uses seed + i)")
          ->capture_default_str()->check(jig::app::decimal_digits());
      sub.add_option("--time-limit", a->time_limit, "--physics: time limit of each plan [s]")
          ->capture_default_str()->check(jig::app::finite_above(0, 1e7));
      sub.add_option("--jobs", a->jobs, "--physics: grasps planned and replayed in parallel")
          ->capture_default_str()->check(CLI::Range(1, 256));
      return [a, &sub]() {
        if (!a->physics)
          for (const char* f : {"--physics-trials", "--physics-rate", "--physics-seed", "--time-limit", "--jobs"})
            if (sub.count(f) > 0) throw jig::InputError(fmt::format("{} applies to --physics labels only", f));
        if (a->physics) {
          for (const char* f : {"--epsilon", "--noise", "--smooth", "--simplify", "--camera"})
            if (sub.count(f) > 0) throw jig::InputError(fmt::format("--physics and {} are exclusive", f));
          if (sub.count("--per-scene") == 0) a->opt.per_scene = kPhysicsPerSceneDefault;
        }
        if (a->json && jig::is_stdio(a->out)) throw jig::InputError("-o - and --json both write stdout: give -o a file");
        jig::check_writable(a->out);  // before the labelling (a typo costs nothing)
        std::vector<std::pair<std::string, jig::Scene>> scenes;
        std::vector<jig::physics::Params> params;  // each scene's "physics" object (defaults for --real)
        for (const auto& f : a->scenes) {
          std::vector<std::string> warnings;
          const std::string text = jig::read_file(f);
          scenes.emplace_back(f, jig::parse_scene(text, jig::display_name(f), &warnings));
          params.push_back(jig::physics::parse_params(text, jig::display_name(f), &warnings));
          for (const auto& w : warnings) fmt::print(stderr, "warning: {}\n", w);
        }
        if (a->real > 0) {
          std::vector<std::vector<jig::Vec2d>> outlines;
          std::vector<std::string> names;
          jig::real_outlines(a->datasets, outlines, names, a->mpeg7_per_class);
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
            params.emplace_back();
          }
        }
        if (scenes.empty()) throw jig::InputError("no scenes: give SCENE files and/or --real N");
        if (a->camera && a->opt.noise_sigma > 0) throw jig::InputError("--camera and --noise are exclusive");
        if (a->physics) {
          jig::grasp::PlannerOptions po;
          po.grasp.sampling.spacing = a->opt.spacing;
          po.time_limit_s = a->time_limit;
          std::vector<std::pair<std::size_t, jig::grasp::DrawnGrasp>> grasps;
          std::set<std::string> objects;
          for (std::size_t i = 0; i < scenes.size(); ++i) {
            try {
              for (auto& g : jig::grasp::draw_candidates(scenes[i].second, po.grasp, a->opt.per_scene,
                                                         a->opt.seed * 1000003 + i))
                grasps.emplace_back(i, g);
            } catch (const jig::InputError& e) {
              throw jig::InputError(fmt::format("{}: {}", scenes[i].first, e.what()));
            }
            objects.insert(scenes[i].second.goal.a), objects.insert(scenes[i].second.goal.b);
          }
          PhysicsStats st;
          const auto all = physics_labels(scenes, params, grasps, *a, po, st);
          if (all.empty())
            throw jig::InputError(fmt::format("no grasp could be labelled: {} drawn, none with a plan", st.drawn));
          jig::grasp::write_labels(a->out, all);
          jig::app::info("{}: {} labels ({} good, {} bad) from {} scenes: {} grasps drawn, {} without a plan, "
                         "{} plans assembled unperturbed, {} replays\n",
                         jig::display_name(a->out, true), all.size(), st.good, st.bad, scenes.size(), st.drawn,
                         st.drawn - st.planned, st.assembled, st.replays);
          if (a->json)
            fmt::print("{}\n", nlohmann::json{{"labels", all.size()},
                                              {"good", st.good},
                                              {"bad", st.bad},
                                              {"scenes", scenes.size()},
                                              {"objects", objects.size()},
                                              {"tried", st.drawn},
                                              {"no_plan", st.drawn - st.planned},
                                              {"assembled", st.assembled},
                                              {"replays", st.replays},
                                              {"out", jig::display_name(a->out, true)}}
                                   .dump());
          return 0;
        }
        std::unique_ptr<CameraOutlines> camera;
        if (a->camera) camera = std::make_unique<CameraOutlines>();
        std::vector<jig::grasp::LabelledGrasp> all;
        jig::grasp::LabelStats stats;
        std::size_t labelled = 0;  // scenes labelled (--camera skips those whose objects it does not see as one each)
        std::set<std::string> objects;
        jig::app::Progress progress("scenes labelled");  // redrawn on a terminal, plain lines elsewhere
        for (std::size_t i = 0; i < scenes.size(); ++i) {
          const auto& [name, scene] = scenes[i];
          jig::grasp::LabelOptions o = a->opt;
          o.seed = a->opt.seed * 1000003 + i;
          try {
            std::string why;
            if (camera) {
              const auto rings = jig::grasp::assembled_outlines(scene);
              const std::string ids[2] = {scene.goal.a, scene.goal.b};
              for (int ob = 0; ob < 2 && why.empty(); ++ob) o.measured[ob] = camera->see(rings[ob], ids[ob], o.seed * 2 + ob, why);
            }
            if (why.empty()) {
              const auto rows = jig::grasp::label_scene(scene, o, &stats);
              all.insert(all.end(), rows.begin(), rows.end());
              objects.insert(scene.goal.a), objects.insert(scene.goal.b);
              ++labelled;
            } else {
              progress.finish();
              fmt::print(stderr, "warning: {}: --camera: {}: scene skipped\n", name, why);
            }
          } catch (const jig::InputError& e) {
            throw jig::InputError(fmt::format("{}: {}", name, e.what()));
          }
          progress.update(i + 1, scenes.size());
        }
        if (all.empty()) throw jig::InputError("no grasp could be labelled in the scenes given");
        jig::app::info("{} distinct objects in the goal pairs\n", objects.size());
        jig::grasp::write_labels(a->out, all);
        jig::app::info("{}: {} labels ({} good, {} bad) from {} scenes, {} triples tried\n", jig::display_name(a->out, true),
                       all.size(), stats.good, stats.bad, labelled, stats.tried);
        if (a->json)
          fmt::print("{}\n", nlohmann::json{{"labels", all.size()},
                                            {"good", stats.good},
                                            {"bad", stats.bad},
                                            {"scenes", labelled},
                                            {"objects", objects.size()},
                                            {"tried", stats.tried},
                                            {"out", jig::display_name(a->out, true)}}
                                 .dump());
        return 0;
      };
    });
}  // namespace
