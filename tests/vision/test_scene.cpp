// The demo chain (datasets/demo: image -> background, calibration,
// objects -> jig-scene/1) and the command line's answers to bad input.
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include "jig/core/opencv_io.hpp"

#include "demo_case.hpp"
#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"
#include "jig/core/scene.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/vision/detect.hpp"
#include "jig/vision/image_io.hpp"
#include "jig/vision/metrics.hpp"
#include "jig/vision/scene_from_image.hpp"
#include "../common/test_support.hpp"

using namespace jig;
using namespace jig::vision;
using jig::test::error_of;
namespace fs = std::filesystem;

namespace {
const fs::path kDemo = fs::path(JIG_DATASETS) / "demo";
// One folder per test process: ctest runs the cases of this file in parallel.
const fs::path kTmp = fs::path(JIG_TEST_TMP) / ("scene_tests-" + std::to_string(::getpid()));
}  // namespace

TEST(Demo, ImageToSceneMatchesTruth) {
  const BackgroundModel model =
      BackgroundModel::learn({read_image(kDemo / "background1.jpg"), read_image(kDemo / "background2.jpg")}, {});
  const auto cal = calib::Calibration::fit(calib::read_point_pairs(kDemo / "points.json"));
  const Detection det = detect(read_image(kDemo / "image.jpg"), model, &cal);
  ASSERT_EQ(det.objects.size(), 3u);
  const GoalSpec goal = read_goal(kDemo / "goal.json");
  const Scene built = build_scene(det, cal, goal, "goal.json");
  fs::create_directories(kTmp);
  write_scene(kTmp / "demo_scene.json", built);
  std::vector<std::string> warnings;
  const Scene s = read_scene(kTmp / "demo_scene.json", &warnings);
  EXPECT_TRUE(warnings.empty());
  ASSERT_EQ(s.fixed.size(), 1u);
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.support.value_or(""), "support");
  EXPECT_EQ(s.goal.a, "a");
  EXPECT_EQ(s.goal.b, "b");
  ASSERT_TRUE(s.goal.point_pairs.has_value());
  // Against the rendered truth (JPEG-compressed image: a little below the PNG cases).
  const auto truth = nlohmann::json::parse(read_file(kDemo / "truth.json"))["polygons"];
  auto poly = [&](const char* name) {
    std::vector<Vec2d> v;
    for (const auto& p : truth[name]) v.push_back({p[0].get<double>(), p[1].get<double>()});
    return v;
  };
  const std::vector<std::pair<const Body*, const char*>> match{{&s.fixed[0], "bar"}, {&s.objects[0], "cap"}, {&s.objects[1], "pen"}};
  for (const auto& [body, name] : match) {
    const double iou = polygon_iou(body->polygon, poly(name));
    const double h = boundary_hausdorff(body->polygon, poly(name));
    std::printf("demo %s -> %s: IoU %.4f, Hausdorff %.3f mm, %zu vertices\n", name, body->id.c_str(), iou, h, body->polygon.size());
    EXPECT_GE(iou, 0.98) << name;
    EXPECT_LE(h, 1.0) << name;
  }
  // The point pairs became a consistent goal transform (distances agree within 5%).
  EXPECT_NO_THROW(goal_relative(s));
}

TEST(Demo, GoalInMillimetresPicksTheSameBodies) {
  const BackgroundModel model = BackgroundModel::learn({read_image(kDemo / "background1.jpg")}, {});
  const auto cal = calib::Calibration::fit(calib::read_point_pairs(kDemo / "points.json"));
  const Detection det = detect(read_image(kDemo / "image.jpg"), model, &cal);
  const GoalSpec px = read_goal(kDemo / "goal.json");
  GoalSpec mm = px;
  mm.units_mm = true;
  mm.support = cal.to_table(*px.support);
  mm.a = cal.to_table(px.a);
  mm.b = cal.to_table(px.b);
  for (auto& pair : mm.point_pairs)
    for (auto& q : pair) q = cal.to_table(q);
  const Scene s1 = build_scene(det, cal, px, "px"), s2 = build_scene(det, cal, parse_goal(goal_to_json(mm), "mm"), "mm");
  ASSERT_EQ(s1.objects.size(), s2.objects.size());
  for (std::size_t i = 0; i < s1.objects.size(); ++i) EXPECT_EQ(s1.objects[i].polygon, s2.objects[i].polygon);
  EXPECT_EQ(s1.fixed[0].polygon, s2.fixed[0].polygon);
  const Pose2d r1 = goal_relative(s1), r2 = goal_relative(s2);
  EXPECT_NEAR(r1.tx, r2.tx, 1e-6);
  EXPECT_NEAR(r1.theta, r2.theta, 1e-9);
}

TEST(Demo, GoalErrorsNameTheField) {
  const BackgroundModel model = BackgroundModel::learn({read_image(kDemo / "background1.jpg")}, {});
  const auto cal = calib::Calibration::fit(calib::read_point_pairs(kDemo / "points.json"));
  const Detection det = detect(read_image(kDemo / "image.jpg"), model, &cal);
  GoalSpec g = read_goal(kDemo / "goal.json");
  GoalSpec miss = g;
  miss.a = {5, 5};
  auto m = error_of<InputError>([&] { build_scene(det, cal, miss, "goal.json"); });
  EXPECT_NE(m.find("goal.json: a: point (5, 5) px is not inside any object found"), std::string::npos) << m;
  GoalSpec same = g;
  same.b = same.a;
  m = error_of<InputError>([&] { build_scene(det, cal, same, "goal.json"); });
  EXPECT_NE(m.find("a and b pick the same object"), std::string::npos) << m;
  GoalSpec bad_pairs = g;
  bad_pairs.point_pairs[1][1] = bad_pairs.point_pairs[1][1] + Vec2d{60, 0};
  m = error_of<InputError>([&] { build_scene(det, cal, bad_pairs, "goal.json"); });
  EXPECT_NE(m.find("goal.json: point_pairs"), std::string::npos) << m;
  m = error_of<InputError>([&] { parse_goal(R"({"a": [1, 2], "b": [3, 4], "point_pairs": [[[1, 2], [3, 4]]]})", "g.json"); });
  EXPECT_NE(m.find("g.json: point_pairs"), std::string::npos) << m;
  m = error_of<InputError>([&] { parse_goal(R"({"a": [1, 2], "b": [3, 4], "units": "in", "point_pairs": []})", "g.json"); });
  EXPECT_NE(m.find("units"), std::string::npos) << m;
}

#ifdef JIG_EXE
namespace {
struct CliRun {
  int rc;
  std::string out, err;
};
CliRun run_jig(const std::string& args) {
  fs::create_directories(kTmp);
  const std::string o = (kTmp / "stdout.txt").string(), e = (kTmp / "stderr.txt").string();
  const int st = std::system(fmt::format("{} {} > {} 2> {}", JIG_EXE, args, o, e).c_str());
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, read_file(o), read_file(e)};
}
int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }
std::string p(const fs::path& x) { return x.string(); }
}  // namespace

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(JIG_EXE)) GTEST_SKIP() << JIG_EXE << " not built";
  }
  static void SetUpTestSuite() {
    if (!fs::exists(JIG_EXE)) return;
    fs::create_directories(kTmp);
    const CliRun a = run_jig(fmt::format("bg learn {} {} -o {}", p(kDemo / "background1.jpg"), p(kDemo / "background2.jpg"), p(kTmp / "bg.yml")));
    ASSERT_EQ(a.rc, 0) << a.err;
    const CliRun b = run_jig(fmt::format("calib fit {} -o {}", p(kDemo / "points.json"), p(kTmp / "calib.json")));
    ASSERT_EQ(b.rc, 0) << b.err;
  }
  std::string common() const { return fmt::format("--background {} --calib {}", p(kTmp / "bg.yml"), p(kTmp / "calib.json")); }
};

TEST_F(Cli, DemoSceneAndOverlay) {
  const CliRun r = run_jig(fmt::format("scene {} {} --goal {} -o {} --overlay {} --json", p(kDemo / "image.jpg"), common(),
                                p(kDemo / "goal.json"), p(kTmp / "cli_scene.json"), p(kTmp / "cli_overlay.png")));
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["objects"].size(), 3u);
  EXPECT_NO_THROW(read_scene(kTmp / "cli_scene.json"));
  EXPECT_FALSE(jig::cvio::imread(p(kTmp / "cli_overlay.png")).empty());
  const CliRun m = run_jig(fmt::format("calib map {} 640 400", p(kTmp / "calib.json")));
  ASSERT_EQ(m.rc, 0) << m.err;
  double x = 0, y = 0;
  ASSERT_EQ(std::sscanf(m.out.c_str(), "%lf %lf", &x, &y), 2);
  // The optical centre (639.5, 399.5) sees the table point the demo camera looks at.
  const Vec2d look = demo::demo_scene(read_scene(kDemo / "scene.json")).params.camera.look_at_mm;
  EXPECT_NEAR(x, look.x, 0.5);
  EXPECT_NEAR(y, look.y, 0.5);
}

TEST_F(Cli, BadInputOneLineExit2) {
  std::ofstream(kTmp / "corrupt.png") << "not a png at all";
  jig::cvio::imwrite(p(kTmp / "small_mask.png"), cv::Mat(10, 10, CV_8U, cv::Scalar(255)));
  {
    std::ifstream in(kTmp / "bg.yml");
    std::string text((std::istreambuf_iterator<char>(in)), {});
    text.replace(text.find("format_version: 2"), 17, "format_version: 7");
    std::ofstream(kTmp / "bg_v7.yml") << text;
  }
  std::ofstream(kTmp / "collinear.json") << R"({"pairs": [[[100, 100], [0, 0]], [[200, 100], [50, 0]], [[300, 100], [100, 0]], [[150, 300], [20, 80]]]})";
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases{
      {fmt::format("scene {} {}", p(kTmp / "missing.png"), common()), "missing.png: image file not found"},
      {fmt::format("scene {} {}", p(kTmp / "corrupt.png"), common()), "corrupt.png: cannot decode image"},
      {fmt::format("bg learn {} --mask {} -o {}", p(kDemo / "background1.jpg"), p(kTmp / "small_mask.png"), p(kTmp / "x.yml")),
       "small_mask.png: mask is 10x10, the image is 1280x800"},
      {fmt::format("scene {} --background {} --calib {}", p(kDemo / "image.jpg"), p(kTmp / "bg_v7.yml"), p(kTmp / "calib.json")),
       "bg_v7.yml: background model format version 7, this jig reads versions 1 to 2"},
      {fmt::format("scene {} {} --mask {}", p(kDemo / "image.jpg"), common(), p(kTmp / "small_mask.png")),
       "small_mask.png: mask is 10x10, the image is 1280x800"},
      {fmt::format("calib fit {} -o {}", p(kTmp / "collinear.json"), p(kTmp / "c2.json")), "are collinear in the image"},
      {fmt::format("calib map {} 1 2", p(kTmp / "missing_calib.json")), "missing_calib.json: cannot read"},
  };
  for (const auto& c : cases) {
    const CliRun r = run_jig(c.args);
    EXPECT_EQ(r.rc, 2) << c.args << "\n" << r.err;
    EXPECT_EQ(lines(r.err), 1) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(kTmp / "x.yml"));
  EXPECT_FALSE(fs::exists(kTmp / "c2.json"));
}

TEST_F(Cli, NoForegroundGivesEmptyListAndWarning) {
  const CliRun r = run_jig(fmt::format("scene {} {} --json", p(kDemo / "background2.jpg"), common()));
  EXPECT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["objects"].empty());
  EXPECT_NE(r.err.find("warning: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no objects"), std::string::npos) << r.err;
}
#endif
