// jig_vision_datasets [OUT_DIR]: writes the project's own vision data into
// OUT_DIR (default: the source tree's datasets/vision):
//   demo/       the demo image (pen, cap, bar on a green sheet), two background
//               images, calibration points, GOAL.json and the true polygons;
//   synthetic/  overlays + metrics (IoU, Hausdorff) of the synthetic test cases;
//   real/       overlays of the real images of issue 7 (read in place, not copied).
#include <fmt/core.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "demo_case.hpp"
#include "jig/geometry/file_io.hpp"
#include "jig/geometry/json_fields.hpp"
#include "jig/vision/detect.hpp"
#include "jig/vision/image_io.hpp"
#include "real_cases.hpp"
#include "synthetic_cases.hpp"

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

void make_demo(const fs::path& dir) {
  fs::create_directories(dir);
  const auto d = demo::demo_scene();
  write_jpeg(dir / "image.jpg", render(d.objects, d.params));
  for (int k = 1; k <= 2; ++k) {
    RenderParams p = d.params;
    p.seed = d.params.seed + 100 + static_cast<std::uint64_t>(k);
    write_jpeg(dir / fmt::format("background{}.jpg", k), render({}, p));
  }
  // Nine marks on the sheet, as a user would measure and click them (0.01 px).
  nlohmann::json pairs = nlohmann::json::array();
  for (const auto& pp : calibration_pairs(d.params.camera, 3, 50, 450, 30, 290))
    pairs.push_back({px(pp.pixel), {pp.table.x, pp.table.y}});
  write_json(dir / "points.json", {{"pairs", pairs}});
  const auto& cam = d.params.camera;
  write_json(dir / "goal.json",
             {{"units", "px"},
              {"support", px(cam.project(d.support))},
              {"a", px(cam.project(d.a))},
              {"b", px(cam.project(d.b))},
              {"point_pairs",
               {{px(cam.project(d.point_pairs[0][0])), px(cam.project(d.point_pairs[0][1]))},
                {px(cam.project(d.point_pairs[1][0])), px(cam.project(d.point_pairs[1][1]))}}},
              {"workspace", {{"center", {250, -80}}, {"min_radius", 60}, {"max_radius", 450}}}});
  nlohmann::json truth = nlohmann::json::object();
  for (const auto& o : d.objects) truth[o.name] = points(o.polygon_mm);
  write_json(dir / "truth.json", {{"units", "mm"}, {"polygons", truth}});
  fmt::print(stderr, "demo -> {}\n", dir.string());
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
    const std::string key = c.learn.empty() ? c.image.string() : c.learn.front().string();
    if (!cache.count(key)) {
      std::vector<cv::Mat> bgs;
      for (const auto& p : c.learn) bgs.push_back(read_image(p));
      if (bgs.empty()) bgs.push_back(img);
      cache.emplace(key, BackgroundModel::learn(bgs, {cases::poly_mask(img.size(), c.background)}));
    }
    DetectParams dp;
    dp.threshold_sigma = c.threshold_sigma;
    dp.min_area_px = c.min_area_px;
    dp.open_radius = c.open_radius;
    dp.close_radius = c.close_radius;
    dp.fill_holes = c.fill_holes;
    if (!c.region.empty()) dp.region = cases::poly_mask(img.size(), c.region, 4);
    const Detection det = detect(img, cache.at(key), nullptr, dp);
    const double scale = img.cols > 600 ? 0.5 : 1.0;
    write_image(dir / (c.name + ".png"), draw_overlay(img, det, nullptr, scale));
    fmt::print(stderr, "real {}: {} objects\n", c.name, det.objects.size());
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const fs::path out = argc > 1 ? fs::path(argv[1]) : fs::path(JIG_DATASETS) / "vision";
    make_demo(out / "demo");
    make_synthetic(out / "synthetic");
    make_real(out / "real");
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "jig_vision_datasets: {}\n", e.what());
    return 2;
  }
}
