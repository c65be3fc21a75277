// jig_vision_datasets [--out DIR] [--scene FILE] [--seed N] [demo] [synthetic] [real] [table]: writes the
// project's own vision data under DIR (default: the source tree's datasets/); no part named: all.
//   demo/              the demo image rendered from datasets/demo/scene.json (bar, cap,
//                      pen on a green sheet), two background images, calibration
//                      points, GOAL.json and the true polygons (seeded: reproducible);
//   vision/synthetic/  overlays + metrics (IoU, Hausdorff) of the synthetic test cases;
//   vision/real/       overlays of the real images of issue 7 (read in place, not copied);
//   vision/table/      a real table (issue 17): desk around the sheet, shadows darkening
//                      20/40/60%, hard and soft; overlays naming the bodies and IoU per body.
#include <fmt/core.h>

#include <filesystem>
#include <optional>
#include <set>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "demo_case.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/core/file_io.hpp"
#include "jig/core/json_fields.hpp"
#include "jig/vision/detect.hpp"
#include "jig/vision/image_io.hpp"
#include "jig/vision/scene_from_image.hpp"
#include "real_cases.hpp"
#include "synthetic_cases.hpp"
#include "table_case.hpp"
#include "jig/vision/metrics.hpp"

namespace fs = std::filesystem;
using namespace jig;
using namespace jig::vision;

namespace {

void write_json(const fs::path& p, const nlohmann::json& j) { write_file_atomic(p, j.dump(2) + "\n"); }

nlohmann::json points(const std::vector<Vec2d>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : v) a.push_back({std::round(p.x * 1000) / 1000, std::round(p.y * 1000) / 1000});
  return a;
}

nlohmann::json px(Vec2d p) { return {std::round(p.x * 100) / 100, std::round(p.y * 100) / 100}; }

void write_jpeg(const fs::path& p, const cv::Mat& img) {
  std::vector<unsigned char> buf;
  cv::imencode(".jpg", img, buf, {cv::IMWRITE_JPEG_QUALITY, 92});
  write_file_atomic(p, std::string_view(reinterpret_cast<const char*>(buf.data()), buf.size()));
}

// The demo set, rendered from the bodies, poses and goal of `scene_path`.
void make_demo(const fs::path& scene_path, const fs::path& dir, std::optional<std::uint64_t> seed) {
  fs::create_directories(dir);
  const Scene scene = read_scene(scene_path);
  auto d = demo::demo_scene(scene);
  if (seed) d.params.seed = *seed;
  write_jpeg(dir / "image.jpg", render(d.objects, d.params));
  for (int k = 1; k <= 2; ++k) {
    RenderParams p = d.params;
    p.seed = d.params.seed + 100 + static_cast<std::uint64_t>(k);
    write_jpeg(dir / fmt::format("background{}.jpg", k), render({}, p));
  }
  // Nine marks on the sheet, as a user would measure and click them (0.01 px).
  nlohmann::json pairs = nlohmann::json::array();
  for (const auto& pp : calibration_pairs(d.params.camera, d.grid, d.x0, d.x1, d.y0, d.y1))
    pairs.push_back({px(pp.pixel), {pp.table.x, pp.table.y}});
  write_json(dir / "points.json", {{"pairs", pairs}});
  // GOAL.json: the clicks (0.01 px) and the scene's gripper, workspace, clearance, friction.
  const auto& cam = d.params.camera;
  auto click = [&](Vec2d mm) {
    const Vec2d q = cam.project(mm);
    return Vec2d{std::round(q.x * 100) / 100, std::round(q.y * 100) / 100};
  };
  GoalSpec g;
  g.support = click(d.support);
  g.a = click(d.a);
  g.b = click(d.b);
  for (std::size_t i = 0; i < 2; ++i) g.point_pairs[i] = {click(d.point_pairs[i][0]), click(d.point_pairs[i][1])};
  g.overlap = scene.goal.overlap;
  g.gripper = scene.gripper;
  g.workspace = scene.workspace;
  g.clearance = scene.clearance;
  g.support_friction = scene.support_friction;
  write_file_atomic(dir / "goal.json", goal_to_json(g));
  nlohmann::json truth = nlohmann::json::object();
  for (const auto& o : d.objects) truth[o.name] = points(o.polygon_mm);
  write_json(dir / "truth.json", {{"units", "mm"}, {"source", scene_path.filename().string()}, {"polygons", truth}});
  fmt::print(stderr, "demo {} -> {}\n", scene_path.string(), dir.string());
}

void make_synthetic(const fs::path& dir) {
  fs::create_directories(dir);
  for (const auto& c : testing::synthetic_cases(JIG_SHARED_DATASETS)) {
    fmt::print(stderr, "synthetic {}:\n", c.name);
    const auto r = testing::run_case(c, true);
    const auto w = testing::run_case(c, false, false);
    write_image(dir / (c.name + ".png"), draw_overlay(r.image, r.det, &r.calib, 0.5));
    nlohmann::json objs = nlohmann::json::array();
    for (std::size_t i = 0; i < c.objects.size(); ++i)
      objs.push_back({{"name", c.objects[i].name},
                      {"iou", r.iou[i]},
                      {"hausdorff_mm", r.hausdorff[i]},
                      {"iou_whole_pixel", w.iou[i]},
                      {"hausdorff_mm_whole_pixel", w.hausdorff[i]}});
    write_json(dir / (c.name + ".json"), {{"case", c.name}, {"image", {1280, 800}}, {"objects", objs}});
  }
}

void make_real(const fs::path& dir) {
  fs::create_directories(dir);
  std::map<std::string, BackgroundModel> cache;
  for (const auto& c : cases::real_cases(JIG_SHARED_DATASETS)) {
    if (!fs::exists(c.image)) {
      fmt::print(stderr, "real {}: {} not found, skipped\n", c.name, c.image.string());
      continue;
    }
    const cv::Mat img = read_image(c.image);
    const std::string key = cases::model_key(c);
    if (!cache.count(key)) cache.emplace(key, cases::learn_model(c, img));
    const DetectParams dp = cases::detect_params(c, img.size());
    const Detection det = detect(img, cache.at(key), nullptr, dp);
    const double scale = img.cols > 600 ? 0.5 : 1.0;
    write_image(dir / (c.name + ".png"), draw_overlay(img, det, nullptr, scale));
    fmt::print(stderr, "real {}: {} objects\n", c.name, det.objects.size());
  }
}

// The table renders through the chain `jig scene` runs (learn with the sheet's mask,
// calibration from the marks, detection with its defaults, the clicks of GOAL.json).
void make_table(const fs::path& scene_path, const fs::path& dir) {
  fs::create_directories(dir);
  const Scene truth = read_scene(scene_path);
  nlohmann::json rows = nlohmann::json::array();
  for (double blur : {0.0, 3.0})
    for (double strength : {0.2, 0.4, 0.6}) {
      const table::TableCase t = table::make_table(truth, strength, blur);
      const std::string name = fmt::format("dark{:.0f}_{}", strength * 100, blur > 0 ? "soft" : "hard");
      RenderParams p = t.d.params;
      p.seed = 11 + static_cast<std::uint64_t>(strength * 100 + blur);
      const cv::Mat img = render(t.d.objects, p);
      p.seed += 1;
      const BackgroundModel model = BackgroundModel::learn({render({}, p)}, {table::sheet_mask(t)});
      const auto cal = calib::Calibration::fit(calibration_pairs(p.camera, t.d.grid, t.d.x0, t.d.x1, t.d.y0, t.d.y1));
      const Detection det = detect(img, model, &cal);
      const ImageScene built = build_image_scene(det, cal, table::clicks(t), name);
      write_image(dir / (name + ".png"), draw_overlay(img, det, &cal, 0.5, &built.marks));
      nlohmann::json iou = nlohmann::json::object();
      const std::map<std::string, std::string> want{{"support", *truth.support}, {"a", truth.goal.a}, {"b", truth.goal.b}};
      for (const auto& [id, truth_id] : want)
        iou[id] = std::round(polygon_iou(built.scene.find(id)->polygon, truth.find(truth_id)->polygon) * 1e4) / 1e4;
      rows.push_back({{"case", name}, {"darkening", strength}, {"shadow_blur_mm", blur}, {"iou", iou},
                      {"other_components", det.objects.size() - 3}, {"dropped", det.dropped.size()}});
      fmt::print(stderr, "table {}: IoU {}\n", name, iou.dump());
    }
  write_json(dir / "table.json", {{"made_by", "jig_vision_datasets table"}, {"cases", rows}});
}

}  // namespace

int main(int argc, char** argv) {
  try {
    // [--out DIR] [--scene FILE] [--seed N] [demo] [synthetic] [real]: which sets (default all), under DIR
    // (default: the source tree's datasets/); the demo from FILE (default: datasets/demo/scene.json).
    fs::path out = JIG_DATASETS, scene = fs::path(JIG_DATASETS) / "demo" / "scene.json";
    std::set<std::string> parts;
    std::optional<std::uint64_t> seed;  // the demo's noise (default: demo_case.hpp's)
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--out" && i + 1 < argc) out = argv[++i];
      else if (a == "--scene" && i + 1 < argc) scene = argv[++i];
      else if (a == "--seed" && i + 1 < argc) seed = std::stoull(argv[++i]);
      else if (a == "demo" || a == "synthetic" || a == "real" || a == "table") parts.insert(a);
      else {
        fmt::print(stderr, "usage: jig_vision_datasets [--out DIR] [--scene FILE] [--seed N] [demo] [synthetic] [real] [table]\n");
        return 2;
      }
    }
    if (parts.empty()) parts = {"demo", "synthetic", "real", "table"};
    if (parts.count("demo")) make_demo(scene, out / "demo", seed);
    if (parts.count("synthetic")) make_synthetic(out / "vision" / "synthetic");
    if (parts.count("real")) make_real(out / "vision" / "real");
    if (parts.count("table")) make_table(fs::path(JIG_DATASETS) / "demo" / "scene.json", out / "vision" / "table");
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "jig_vision_datasets: {}\n", e.what());
    return 2;
  }
}
