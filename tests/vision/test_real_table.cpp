// Issue 17: a real table. Renders of the demo bodies with the desk visible
// around the sheet and shadows darkening 20%, 40%, 60% (hard and soft), run
// through the `jig` command exactly as cli.md says (bg learn --mask, calib fit,
// scene --goal, no extra flags): every body's polygon against the rendered truth
// (IoU >= 0.99), each click picking its intended body. Also the model's kept
// mask, dropped components, the shadow segment against a brute-force minimum,
// robust learning and the learning warnings.
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include "jig/core/opencv_io.hpp"
#include <opencv2/imgproc.hpp>
#include <map>
#include <random>
#include <set>

#include "table_case.hpp"
#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/vision/background.hpp"
#include "jig/vision/detect.hpp"
#include "jig/vision/goal.hpp"
#include "jig/vision/image_io.hpp"
#include "jig/vision/metrics.hpp"
#include "jig/vision/render.hpp"
#include "jig/vision/scene_from_image.hpp"
#include "../common/subprocess.hpp"
#include "../common/test_support.hpp"

using namespace jig;
using namespace jig::vision;
using jig::test::error_of;
namespace fs = std::filesystem;

namespace {

const fs::path kDemo = fs::path(JIG_DATASETS) / "demo";
const fs::path kTmp = fs::path(JIG_TEST_TMP) / ("real_table-" + std::to_string(::getpid()));

struct CliRun {
  int rc = -1;
  std::string out, err;
};
using Args = std::vector<std::string>;
CliRun jig_cli(Args args) {
  args.insert(args.begin(), JIG_EXE);
  const jig::test::RunResult r = jig::test::run_process(args);
  return {r.exit_code, r.out, r.err};
}
std::string q(const fs::path& p) { return p.string(); }
// A user's first two steps in `dir`: the model from the empty shot and the sheet's mask,
// the calibration from the marks.
void learn_and_fit(const fs::path& dir) {
  const CliRun a = jig_cli({"bg", "learn", q(dir / "empty.png"), "--mask", q(dir / "mask.png"), "-o", q(dir / "bg.yml")});
  ASSERT_EQ(a.rc, 0) << a.err;
  const CliRun b = jig_cli({"calib", "fit", q(dir / "points.json"), "-o", q(dir / "calib.json")});
  ASSERT_EQ(b.rc, 0) << b.err;
}

using table::TableCase;
using Table = TableCase;
Table make_table(double strength, double blur_mm) { return table::make_table(read_scene(kDemo / "scene.json"), strength, blur_mm); }

// The files a user has: empty-table shot, image, the sheet's mask (painted 4 px
// inside its edge), the marks' POINTS.json and the clicks' GOAL.json.
void write_inputs(const Table& t, const fs::path& dir, std::uint64_t seed) {
  fs::create_directories(dir);
  RenderParams p = t.d.params;
  p.seed = seed;
  jig::cvio::imwrite((dir / "image.png").string(), render(t.d.objects, p));
  p.seed = seed + 1;
  jig::cvio::imwrite((dir / "empty.png").string(), render({}, p));
  jig::cvio::imwrite((dir / "mask.png").string(), table::sheet_mask(t));
  nlohmann::json pairs = nlohmann::json::array();
  for (const auto& pp : calibration_pairs(p.camera, t.d.grid, t.d.x0, t.d.x1, t.d.y0, t.d.y1))
    pairs.push_back({{pp.pixel.x, pp.pixel.y}, {pp.table.x, pp.table.y}});
  std::ofstream(dir / "points.json") << nlohmann::json{{"pairs", pairs}}.dump();
  std::ofstream(dir / "goal.json") << goal_to_json(table::clicks(t));
}

// IoU of the scene's `support`, `a`, `b` against the truth bodies they were clicked on.
std::map<std::string, double> body_iou(const Scene& got, const Scene& truth) {
  std::map<std::string, double> out;
  const std::map<std::string, std::string> want{
      {"support", *truth.support}, {"a", truth.goal.a}, {"b", truth.goal.b}};
  for (const auto& [id, truth_id] : want) {
    const Body* g = got.find(id);
    const Body* w = truth.find(truth_id);
    out[id] = g && w ? polygon_iou(g->polygon, w->polygon) : 0.0;
  }
  return out;
}

class RealTable : public ::testing::TestWithParam<std::pair<double, double>> {
 protected:
  void SetUp() override {
    if (!fs::exists(JIG_EXE)) GTEST_SKIP() << JIG_EXE << " not built";
  }
};

}  // namespace

// Shadows 20/40/60%, hard and soft, desk around the sheet, the commands of cli.md.
TEST_P(RealTable, CliAsWrittenGivesTheTruth) {
  const auto [strength, blur] = GetParam();
  const Table t = make_table(strength, blur);
  const fs::path dir = kTmp / fmt::format("s{:.0f}_b{:.0f}", strength * 100, blur);
  write_inputs(t, dir, 11 + static_cast<std::uint64_t>(strength * 100 + blur));
  CliRun r = jig_cli({"bg", "learn", q(dir / "empty.png"), "--mask", q(dir / "mask.png"), "-o", q(dir / "bg.yml")});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;  // an empty sheet learns a clean model
  r = jig_cli({"calib", "fit", q(dir / "points.json"), "-o", q(dir / "calib.json")});
  ASSERT_EQ(r.rc, 0) << r.err;
  r = jig_cli({"scene", q(dir / "image.png"), "--background", q(dir / "bg.yml"), "--calib", q(dir / "calib.json"), "--goal",
               q(dir / "goal.json"), "-o", q(dir / "scene.json")});
  ASSERT_EQ(r.rc, 0) << r.err;
  const Scene got = read_scene(dir / "scene.json");
  for (const auto& [id, iou] : body_iou(got, t.truth)) {
    std::printf("shadow %.0f%% blur %.0f mm: %s IoU %.4f\n", strength * 100, blur, id.c_str(), iou);
    EXPECT_GE(iou, 0.99) << id << " (shadow " << strength << ", blur " << blur << " mm)\n" << r.err;
  }
  // No other component: the shadows stayed background and the desk was not looked at.
  EXPECT_EQ(got.fixed.size(), 1u) << r.err;
  // The listing names the bodies by their scene ids.
  for (const char* id : {"support = component", "a = component", "b = component"})
    EXPECT_NE(r.err.find(id), std::string::npos) << r.err;
}

// Under the sanitizers (kScale > 1) the two extremes only: the jig command is ~5x slower there.
std::vector<std::pair<double, double>> shadow_cases() {
  if (jig::test::kScale > 1) return {{0.6, 0.0}, {0.2, 3.0}};
  return {{0.2, 0.0}, {0.4, 0.0}, {0.6, 0.0}, {0.2, 3.0}, {0.4, 3.0}, {0.6, 3.0}};
}
INSTANTIATE_TEST_SUITE_P(Shadows, RealTable, ::testing::ValuesIn(shadow_cases()),
                         [](const auto& info) {
                           return fmt::format("dark{:.0f}_{}", info.param.first * 100, info.param.second > 0 ? "soft" : "hard");
                         });

// The controls: the same inputs fail without what this issue added, so the test above can fail.
TEST(RealTableControls, WithoutTheShadowTestHardShadowsJoinTheBodies) {
  if (!fs::exists(JIG_EXE)) GTEST_SKIP() << JIG_EXE << " not built";
  const Table t = make_table(0.6, 0.0);
  const fs::path dir = kTmp / "control_shadow";
  write_inputs(t, dir, 5);
  ASSERT_NO_FATAL_FAILURE(learn_and_fit(dir));
  // Each body's pixel count in the rendered truth (coverage summed).
  std::vector<double> truth_px;
  for (const auto& o : t.d.objects) truth_px.push_back(cv::sum(coverage(o.polygon_mm, t.d.params.camera, 4))[0]);
  // The components' pixel areas against the nearest truth area: with the shadow test they
  // are the bodies; without it, a 60% hard shadow beside each body joins its component.
  auto worst_ratio = [&](Args extra) {
    Args a{"scene", q(dir / "image.png"), "--background", q(dir / "bg.yml"), "--calib", q(dir / "calib.json"), "--json"};
    a.insert(a.end(), extra.begin(), extra.end());
    const CliRun r = jig_cli(a);
    EXPECT_EQ(r.rc, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["objects"].size(), 3u) << r.out;
    double worst = 0;
    for (const auto& o : j["objects"]) {
      const double a = o["area_px"].get<double>();
      double best = 1e300;
      for (double w : truth_px) best = std::abs(a / w - 1) < std::abs(best - 1) ? a / w : best;
      worst = std::max(worst, std::abs(best - 1));
    }
    return worst;
  };
  const double with = worst_ratio({}), without = worst_ratio({"--shadow", "1"});
  std::printf("component pixel area off the truth by at worst %.3f with the shadow test, %.3f without\n", with, without);
  EXPECT_LT(with, 0.1);  // the blurred rim: a pixel around a 60 px wide pen
  EXPECT_GT(without, 0.25);
}

TEST(RealTableControls, TheModelsMaskIsUsedAndTheDeskIsDroppedWithout) {
  if (!fs::exists(JIG_EXE)) GTEST_SKIP() << JIG_EXE << " not built";
  const Table t = make_table(0.3, 3.0);
  const fs::path dir = kTmp / "control_mask";
  write_inputs(t, dir, 6);
  ASSERT_NO_FATAL_FAILURE(learn_and_fit(dir));
  // `jig scene IMAGE --background BG --calib CALIB --json` and more.
  auto scene = [&](const fs::path& image, Args extra) {
    Args a{"scene", q(image), "--background", q(dir / "bg.yml"), "--calib", q(dir / "calib.json"), "--json"};
    a.insert(a.end(), extra.begin(), extra.end());
    return jig_cli(a);
  };
  // Default: inside the mask the model keeps, exactly the 3 bodies.
  CliRun r = scene(dir / "image.png", {});
  ASSERT_EQ(r.rc, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["objects"].size(), 3u) << r.out;
  EXPECT_NE(r.err.find("looking inside the mask"), std::string::npos) << r.err;
  // The listing's pixel inside each object is inside its component: as a click it picks that object.
  const Detection det = detect(read_image(dir / "image.png"), BackgroundModel::load(dir / "bg.yml"), nullptr);
  ASSERT_EQ(det.objects.size(), 3u);
  for (std::size_t i = 0; i < det.objects.size(); ++i) {
    const Vec2d in = det.objects[i].inside_px;
    EXPECT_EQ(det.labels.at<int>(static_cast<int>(in.y), static_cast<int>(in.x)), det.objects[i].label);
    const calib::Calibration cal = calib::load(dir / "calib.json");
    EXPECT_EQ(object_at(det, cal, in, false), static_cast<int>(i));
  }
  // The whole image: the desk is one big component touching the border, dropped with why,
  // and the 3 bodies are still the objects.
  r = scene(dir / "image.png", {"--whole-image"});
  ASSERT_EQ(r.rc, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["objects"].size(), 3u) << r.out;
  double desk_px = 0;  // the desk left and right of the sheet
  for (const auto& d : j["dropped"])
    if (d["reason"].get<std::string>().find("image border") != std::string::npos) desk_px += d["area_px"].get<double>();
  EXPECT_GT(desk_px, 40000) << r.out;
  // The goal's clicks pick the same bodies either way.
  r = scene(dir / "image.png", {"--whole-image", "--goal", q(dir / "goal.json"), "-o", q(dir / "scene_whole.json")});
  ASSERT_EQ(r.rc, 0) << r.err;
  for (const auto& [id, iou] : body_iou(read_scene(dir / "scene_whole.json"), t.truth)) EXPECT_GE(iou, 0.99) << id;
  // With --keep-edge the desk is an object and a click anywhere inside its outline can
  // no longer fall to it over the body actually clicked (the smallest enclosing wins).
  r = scene(dir / "image.png", {"--whole-image", "--keep-edge", "--max-area", "1e9", "--goal", q(dir / "goal.json"), "-o",
                               q(dir / "scene_keep.json")});
  ASSERT_EQ(r.rc, 0) << r.err;
  for (const auto& [id, iou] : body_iou(read_scene(dir / "scene_keep.json"), t.truth)) EXPECT_GE(iou, 0.99) << id;
  // An image of another size than the kept mask: one line naming both sizes.
  cv::Mat small;
  cv::resize(read_image(dir / "image.png"), small, {640, 400});
  jig::cvio::imwrite(q(dir / "small.png"), small);
  r = scene(dir / "small.png", {});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("the image is 640x400, the background model"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1280x800 mask"), std::string::npos) << r.err;
}

// The overlay names each body by its scene id (drawn text: compared against the overlay without names).
TEST(RealTableControls, OverlayMarksBodiesClicksAndPairs) {
  if (!fs::exists(JIG_EXE)) GTEST_SKIP() << JIG_EXE << " not built";
  const Table t = make_table(0.3, 3.0);
  const fs::path dir = kTmp / "overlay";
  write_inputs(t, dir, 9);
  ASSERT_NO_FATAL_FAILURE(learn_and_fit(dir));
  const CliRun r = jig_cli({"scene", q(dir / "image.png"), "--background", q(dir / "bg.yml"), "--calib",
                            q(dir / "calib.json"), "--goal", q(dir / "goal.json"), "-o", q(dir / "scene.json"), "--overlay",
                            q(dir / "overlay.png"), "--json"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  std::set<std::string> ids;
  for (const auto& o : j["objects"]) ids.insert(o["scene_id"].get<std::string>());
  EXPECT_EQ(ids, (std::set<std::string>{"support", "a", "b"}));
  // Drawn in-process with and without the marks: the clicks' and pairs' marks differ there.
  const cv::Mat img = read_image(dir / "image.png");
  const BackgroundModel model = BackgroundModel::load(dir / "bg.yml");
  const calib::Calibration cal = calib::load(dir / "calib.json");
  const Detection det = detect(img, model, &cal);
  const ImageScene built = build_image_scene(det, cal, read_goal(dir / "goal.json"));
  const cv::Mat plain = draw_overlay(img, det, &cal, 1.0, nullptr), marked = draw_overlay(img, det, &cal, 1.0, &built.marks);
  const cv::Mat file = jig::cvio::imread(q(dir / "overlay.png"));
  ASSERT_EQ(file.size(), marked.size());
  EXPECT_EQ(cv::norm(file, marked, cv::NORM_INF), 0.0);  // the file is the marked overlay
  cv::Mat diff;
  cv::absdiff(plain, marked, diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  for (const auto& [role, click] : built.marks.clicks) {
    const cv::Rect near(static_cast<int>(click.x) - 8, static_cast<int>(click.y) - 8, 17, 17);
    EXPECT_GT(cv::countNonZero(diff(near & cv::Rect({}, diff.size()))), 10) << role;
  }
  ASSERT_EQ(built.marks.point_pairs_px.size(), 2u);
  EXPECT_EQ(built.body_ids.size(), det.objects.size());
}

// The shadow segment: the per-pixel distance against a brute-force minimum over the
// brightness factor, and the bin lookup against the exact distance away from the threshold.
TEST(ShadowSegment, DistanceMatchesBruteForceMinimum) {
  std::mt19937 rng(17);
  std::normal_distribution<double> N(0, 1);
  cv::Mat bg(1, 40000, CV_8UC3);
  for (int i = 0; i < bg.cols; ++i)
    bg.at<cv::Vec3b>(0, i) = cv::Vec3b(cv::saturate_cast<uchar>(70 + 4 * N(rng)), cv::saturate_cast<uchar>(150 + 6 * N(rng)),
                                       cv::saturate_cast<uchar>(55 + 3 * N(rng)));
  const BackgroundModel m = BackgroundModel::learn({bg}, {});
  std::uniform_int_distribution<int> U(0, 255);
  cv::Mat img(60, 60, CV_8UC3);
  for (int i = 0; i < img.rows * img.cols; ++i) {
    const bool shadowish = i % 3 == 0;  // a third darkened sheet colours, near the segment
    const double a = std::uniform_real_distribution<double>(0.2, 1.0)(rng);
    img.at<cv::Vec3b>(i / img.cols, i % img.cols) =
        shadowish ? cv::Vec3b(cv::saturate_cast<uchar>(a * 70 + 2 * N(rng)), cv::saturate_cast<uchar>(a * 150 + 2 * N(rng)),
                              cv::saturate_cast<uchar>(a * 55 + 2 * N(rng)))
                  : cv::Vec3b(static_cast<uchar>(U(rng)), static_cast<uchar>(U(rng)), static_cast<uchar>(U(rng)));
  }
  const cv::Matx33d icov = m.covariance().inv();
  for (double floor : {1.0, 0.6, 0.35}) {
    const cv::Mat d = m.distance(img, cv::Rect(0, 0, img.cols, img.rows), floor);
    const cv::Mat fg = m.foreground(img, 4.0, floor);
    int checked = 0, fg_agree = 0, fg_checked = 0;
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
        const cv::Vec3d v(p[0], p[1], p[2]);
        double best = 1e300;  // brute force: 20001 brightness factors in [floor, 1]
        for (int k = 0; k <= 20000; ++k) {
          const double a = floor + (1.0 - floor) * k / 20000.0;
          const cv::Vec3d e = v - a * m.mean();
          best = std::min(best, (e.t() * icov * e)(0));
        }
        best = std::sqrt(best);
        EXPECT_NEAR(d.at<float>(y, x), best, 1e-3 * std::max(1.0, best)) << floor;
        EXPECT_NEAR(m.colour_distance(v, floor), best, 1e-3 * std::max(1.0, best)) << floor;
        ++checked;
        // The bin lookup decides by the bin centre: pixels far from the threshold agree.
        if (std::abs(best - 4.0) > 3.0) {
          ++fg_checked;
          fg_agree += (fg.at<uchar>(y, x) != 0) == (best > 4.0);
        }
      }
    EXPECT_EQ(checked, 3600);
    EXPECT_GT(fg_checked, 1000);
    EXPECT_EQ(fg_agree, fg_checked) << floor;
  }
  // Closed forms: a darkened mean is at distance 0 inside the segment; below the floor, at
  // the distance to floor * mean; the mean itself is 0 whatever the floor.
  EXPECT_NEAR(m.colour_distance(m.mean() * 0.5, 0.35), 0.0, 1e-9);
  const cv::Vec3d below = m.mean() * 0.2, e = below - 0.35 * m.mean();
  EXPECT_NEAR(m.colour_distance(below, 0.35), std::sqrt((e.t() * icov * e)(0)), 1e-9);
  EXPECT_NEAR(m.colour_distance(m.mean(), 0.35), 0.0, 1e-9);
  const std::string msg = error_of<InputError>([&] { (void)m.foreground(img, 4.0, 1.5); });
  EXPECT_NE(msg.find("shadow floor 1.5 not in (0, 1]"), std::string::npos) << msg;
}

// The mask survives the file (run-length rows): the exact pixels, and version 1 files still load.
TEST(ModelMask, RoundTripsExactlyAndVersionOneLoads) {
  fs::create_directories(kTmp);
  std::mt19937 rng(23);
  const cv::Mat img(90, 120, CV_8UC3);
  cv::Mat noisy = img.clone();
  cv::theRNG().state = 23;
  cv::randn(noisy, cv::Scalar(60, 150, 60), cv::Scalar(3, 3, 3));
  for (int trial = 0; trial < 50; ++trial) {
    cv::Mat mask = cv::Mat::zeros(img.size(), CV_8U);
    std::uniform_int_distribution<int> X(0, 119), Y(0, 89), R(3, 30);
    for (int k = 0; k < 6; ++k) cv::circle(mask, {X(rng), Y(rng)}, R(rng), cv::Scalar(255), cv::FILLED);
    mask.at<uchar>(Y(rng), 119) = 255;  // a run ending at the last column
    if (cv::countNonZero(mask) < 100) continue;
    const BackgroundModel m = BackgroundModel::learn({noisy}, {mask});
    const fs::path f = kTmp / "masked.yml";
    m.save(f);
    const BackgroundModel r = BackgroundModel::load(f);
    ASSERT_EQ(r.mask().size(), mask.size());
    EXPECT_EQ(cv::countNonZero(r.mask() != (mask != 0)), 0) << trial;
  }
  // Masks per image: the model keeps their union.
  cv::Mat m1 = cv::Mat::zeros(img.size(), CV_8U), m2 = m1.clone();
  m1(cv::Rect(0, 0, 60, 90)).setTo(255);
  m2(cv::Rect(50, 0, 70, 90)).setTo(128);
  const BackgroundModel u = BackgroundModel::learn({noisy, noisy}, {m1, m2});
  EXPECT_EQ(cv::countNonZero(u.mask()), 120 * 90);
  // A version 1 file (no mask, no warnings) still loads, without a mask.
  BackgroundModel::learn({noisy}, {}).save(kTmp / "v2.yml");
  std::string text = read_file(kTmp / "v2.yml");
  const auto at = text.find("format_version: 2");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 17, "format_version: 1");
  text = text.substr(0, text.find("   outlier_fraction:"));  // what version 1 wrote ends at the table
  ASSERT_NE(text.find("table:"), std::string::npos);
  std::ofstream(kTmp / "v1.yml") << text;
  const BackgroundModel v1 = BackgroundModel::load(kTmp / "v1.yml");
  EXPECT_TRUE(v1.mask().empty());
  EXPECT_TRUE(v1.warnings().empty());
}

// Learning from images that contain objects: warned; robust learning finds the sheet's colour.
TEST(Learning, ObjectsInTheImagesAreWarnedAndRobustLearningIgnoresThem) {
  const Table t = make_table(0.3, 3.0);
  RenderParams p = t.d.params;
  p.sheet_mm.clear();  // the sheet fills the view
  const cv::Mat with_objects = render(t.d.objects, p);
  const cv::Mat empty = render({}, p);
  const BackgroundModel clean = BackgroundModel::learn({empty}, {});
  EXPECT_TRUE(clean.warnings().empty()) << clean.warnings().front();
  const BackgroundModel dirty = BackgroundModel::learn({with_objects}, {});
  ASSERT_FALSE(dirty.warnings().empty());
  EXPECT_NE(dirty.warnings().front().find("objects in the learning images?"), std::string::npos) << dirty.warnings().front();
  LearnOptions robust;
  robust.robust = true;
  const BackgroundModel fixed = BackgroundModel::learn({with_objects}, {}, robust);
  EXPECT_TRUE(fixed.warnings().empty()) << fixed.warnings().front();
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(fixed.mean()[c], clean.mean()[c], 1.5) << c;
    EXPECT_NEAR(std::sqrt(fixed.covariance()(c, c)), std::sqrt(clean.covariance()(c, c)), 0.25 * std::sqrt(clean.covariance()(c, c)) + 0.5) << c;
  }
  // Robust learning is good enough to find the bodies with the default threshold.
  const Detection det = detect(with_objects, fixed, nullptr);
  EXPECT_EQ(det.objects.size(), 3u);
  // The robust fit of pure Gaussian pixels is the plain fit (the truncation correction is right).
  std::mt19937 rng(31);
  std::normal_distribution<double> N(0, 1);
  cv::Mat g(1, 200000, CV_8UC3);
  for (int i = 0; i < g.cols; ++i)
    g.at<cv::Vec3b>(0, i) = cv::Vec3b(cv::saturate_cast<uchar>(100 + 8 * N(rng)), cv::saturate_cast<uchar>(120 + 5 * N(rng)),
                                      cv::saturate_cast<uchar>(90 + 6 * N(rng)));
  const BackgroundModel plain = BackgroundModel::learn({g}, {}), rob = BackgroundModel::learn({g}, {}, robust);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(rob.mean()[c], plain.mean()[c], 0.1) << c;
    EXPECT_NEAR(rob.covariance()(c, c), plain.covariance()(c, c), 0.03 * plain.covariance()(c, c)) << c;
  }
  EXPECT_LT(plain.bimodality(), 0.4);  // a Gaussian: 1/3
  EXPECT_LT(plain.outlier_fraction(), 0.005);
  // Few pixels and a wide spread are warned too.
  cv::Mat wide(1, 3000, CV_8UC3);
  for (int i = 0; i < wide.cols; ++i) wide.at<cv::Vec3b>(0, i) = cv::Vec3b(static_cast<uchar>(i % 256), 128, static_cast<uchar>((i * 7) % 256));
  const BackgroundModel w = BackgroundModel::learn({wide}, {});
  std::string all;
  for (const auto& s : w.warnings()) all += s + "\n";
  EXPECT_NE(all.find("wide model: sd (B, G, R)"), std::string::npos) << all;
  EXPECT_NE(all.find("only 3000 learning pixels"), std::string::npos) << all;
}

// A click inside an object that lies in another's hole picks the inner one; a click in
// a ring's hole (no object there) picks the ring.
TEST(Picking, SmallestEnclosingOutlineWins) {
  cv::Mat noisy(200, 200, CV_8UC3);
  cv::theRNG().state = 29;
  cv::randn(noisy, cv::Scalar(60, 150, 60), cv::Scalar(2, 2, 2));
  const BackgroundModel m = BackgroundModel::learn({noisy}, {});
  cv::Mat img = noisy.clone();
  cv::circle(img, {100, 100}, 70, cv::Scalar(30, 30, 200), 14);   // a ring, hole radius ~63
  cv::circle(img, {100, 100}, 15, cv::Scalar(200, 60, 30), cv::FILLED);  // a disc in the hole
  DetectParams dp;
  dp.fill_holes = false;
  const Detection det = detect(img, m, nullptr, dp);
  ASSERT_EQ(det.objects.size(), 2u);
  const int ring = det.objects[0].area_px > det.objects[1].area_px ? 0 : 1, disc = 1 - ring;
  const calib::Calibration cal = calib::Calibration::fit({{{0, 0}, {0, 0}}, {{200, 0}, {200, 0}}, {{200, 200}, {200, 200}}, {{0, 200}, {0, 200}}});
  EXPECT_EQ(object_at(det, cal, {100, 100}, false), disc);  // on the disc
  EXPECT_EQ(object_at(det, cal, {100, 140}, false), ring);  // in the hole, off the disc: inside the ring's outline
  EXPECT_EQ(object_at(det, cal, {100, 30}, false), ring);   // on the ring
  EXPECT_EQ(object_at(det, cal, {5, 5}, false), -1);        // outside both
}
