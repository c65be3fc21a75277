// `jig demo`: the shipped demo set (datasets/demo) is the rendering of
// datasets/demo/scene.json, and the command runs the whole chain on it
// (image -> scene -> plan -> check -> pictures -> simulated execution).
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include "jig/core/opencv_io.hpp"

#include "demo_case.hpp"
#include "jig/calib/calibration.hpp"
#include "jig/geometry/check.hpp"
#include "jig/core/file_io.hpp"
#include "jig/core/plan.hpp"
#include "jig/geometry/predicates.hpp"
#include "jig/core/scene.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/vision/image_io.hpp"
#include "jig/vision/metrics.hpp"
#include "jig/vision/render.hpp"
#include "jig/vision/scene_from_image.hpp"

using namespace jig;
namespace fs = std::filesystem;

namespace {
// The sanitizer build plans several times slower: room beyond the default 60 s
// (within the 900 s ctest timeout).
#if defined(__SANITIZE_ADDRESS__)
const std::string kDemo = "demo --time-limit 600";
#else
const std::string kDemo = "demo";
#endif
const fs::path kData = fs::path(JIG_DATASETS) / "demo";
// One folder per test process: ctest runs the cases of this file in parallel.
const fs::path kTmp = fs::path(JIG_TEST_TMP) / ("demo_tests-" + std::to_string(::getpid()));

struct JigRun {
  int rc;
  std::string err;
};
JigRun run_jig(const std::string& args) {
  fs::create_directories(kTmp);
  const fs::path e = kTmp / "stderr.txt";
  const int st = std::system(fmt::format("{} {} > /dev/null 2> {}", JIG_BINARY, args, e.string()).c_str());
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, read_file(e)};
}

std::vector<Vec2d> truth_polygon(const std::string& name) {
  const auto j = nlohmann::json::parse(read_file(kData / "truth.json"));
  std::vector<Vec2d> v;
  for (const auto& p : j.at("polygons").at(name)) v.push_back({p[0].get<double>(), p[1].get<double>()});
  return v;
}

// The table point lies inside the body's polygon (exactly, geometry's locate).
bool inside(const std::vector<Vec2d>& poly, Vec2d p) {
  return locate(Polygon::from_points(poly), to_exact(p)) == Side::inside;
}

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < s.size()) {
    const std::size_t j = s.find('\n', i);
    out.push_back(s.substr(i, j == std::string::npos ? std::string::npos : j - i));
    if (j == std::string::npos) break;
    i = j + 1;
  }
  return out;
}

bool has_line_starting(const std::string& err, const std::string& prefix) {
  const auto ls = lines_of(err);
  return std::any_of(ls.begin(), ls.end(), [&](const std::string& l) { return l.rfind(prefix, 0) == 0; });
}
}  // namespace

// truth.json holds exactly the bodies of scene.json (the generator renders those).
TEST(DemoData, TruthIsTheSceneBodies) {
  const Scene scene = read_scene(kData / "scene.json");
  std::vector<const Body*> bodies;
  for (const auto& b : scene.fixed) bodies.push_back(&b);
  for (const auto& b : scene.objects) bodies.push_back(&b);
  ASSERT_EQ(bodies.size(), 3u);
  for (const Body* b : bodies) {
    const auto t = truth_polygon(b->id);
    ASSERT_EQ(t.size(), b->polygon.size()) << b->id;
    for (std::size_t i = 0; i < t.size(); ++i) {
      EXPECT_NEAR(t[i].x, b->polygon[i].x, 1e-3) << b->id << " vertex " << i;
      EXPECT_NEAR(t[i].y, b->polygon[i].y, 1e-3) << b->id << " vertex " << i;
    }
  }
}

// The clicks of goal.json, mapped through the calibration fitted to points.json,
// pick the scene's support, a and b and give the scene's goal transform.
TEST(DemoData, GoalClicksGiveTheSceneGoal) {
  const Scene scene = read_scene(kData / "scene.json");
  const auto cal = calib::Calibration::fit(calib::read_point_pairs(kData / "points.json"));
  const vision::GoalSpec g = vision::read_goal(kData / "goal.json");
  ASSERT_FALSE(g.units_mm);
  ASSERT_TRUE(g.support.has_value());
  EXPECT_TRUE(inside(scene.find(*scene.support)->polygon, cal.to_table(*g.support)));
  EXPECT_TRUE(inside(scene.find(scene.goal.a)->polygon, cal.to_table(g.a)));
  EXPECT_TRUE(inside(scene.find(scene.goal.b)->polygon, cal.to_table(g.b)));
  std::array<PointPair, 2> mm{};
  for (std::size_t i = 0; i < 2; ++i)
    for (std::size_t j = 0; j < 2; ++j) mm[i][j] = cal.to_table(g.point_pairs[i][j]);
  const Pose2d got = relative_from_point_pairs(mm), want = goal_relative(scene);
  EXPECT_NEAR(got.tx, want.tx, 0.01);
  EXPECT_NEAR(got.ty, want.ty, 0.01);
  EXPECT_NEAR(got.theta, want.theta, 1e-4);
  EXPECT_EQ(g.overlap, scene.goal.overlap);
  ASSERT_TRUE(g.gripper && g.workspace && g.clearance && g.support_friction);
  EXPECT_EQ(g.gripper->max_opening, scene.gripper.max_opening);
  EXPECT_EQ(g.gripper->finger_radius, scene.gripper.finger_radius);
  EXPECT_EQ(g.workspace->center, scene.workspace->center);
  EXPECT_EQ(g.workspace->max_radius, scene.workspace->max_radius);
  EXPECT_EQ(*g.clearance, scene.clearance);
  EXPECT_EQ(*g.support_friction, scene.support_friction);
}

// The shipped images are the seeded rendering of scene.json, JPEG-encoded as
// jig_vision_datasets does (quality 92): regenerating gives the same pictures.
namespace {
cv::Mat as_shipped(const cv::Mat& rendered) {
  std::vector<unsigned char> buf;
  jig::cvio::imencode(".jpg", rendered, buf, {cv::IMWRITE_JPEG_QUALITY, 92});
  return jig::cvio::imdecode(buf, cv::IMREAD_COLOR);
}
double mean_abs_diff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  const cv::Scalar m = cv::mean(d);
  return (m[0] + m[1] + m[2]) / 3;
}
}  // namespace

TEST(DemoData, ImagesAreTheSeededRendering) {
  const auto d = vision::demo::demo_scene(read_scene(kData / "scene.json"));
  const cv::Mat shipped = vision::read_image(kData / "image.jpg");
  ASSERT_EQ(shipped.cols, 1280);
  ASSERT_EQ(shipped.rows, 800);
  // 0 with the same libjpeg; a little above with another build of it.
  EXPECT_LT(mean_abs_diff(shipped, as_shipped(vision::render(d.objects, d.params))), 0.5);
  for (int k = 1; k <= 2; ++k) {
    vision::RenderParams p = d.params;
    p.seed = d.params.seed + 100 + static_cast<std::uint64_t>(k);
    const cv::Mat bg = vision::read_image(kData / fmt::format("background{}.jpg", k));
    EXPECT_LT(mean_abs_diff(bg, as_shipped(vision::render({}, p))), 0.5) << "background" << k;
  }
  // Another seed is another picture: the comparison can fail.
  vision::RenderParams other = d.params;
  other.seed += 1;
  EXPECT_GT(mean_abs_diff(shipped, as_shipped(vision::render(d.objects, other))), 1.0);
}

TEST(Demo, RunsTheWholeChain) {
  const fs::path out = kTmp / "out";
  fs::remove_all(out);
  const JigRun r = run_jig(fmt::format("{} --out {}", kDemo, out.string()));
  ASSERT_EQ(r.rc, 0) << r.err;
  for (const char* stage : {"background  ", "calib  ", "scene  ", "plan  ", "check  ", "picture  ", "arm  ", "files  "})
    EXPECT_TRUE(has_line_starting(r.err, stage)) << stage << "\n" << r.err;
  EXPECT_NE(r.err.find("3 objects found"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("check       valid"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  for (const char* f : {"background.yml", "calib.json", "scene.json", "overlay.png", "plan.json", "plan.svg", "plan.png",
                        "exec.jsonl"})
    EXPECT_TRUE(fs::exists(out / f) && fs::file_size(out / f) > 0) << f;

  // The scene from the image: readable, and the bodies of datasets/demo/scene.json.
  std::vector<std::string> warnings;
  const Scene s = read_scene(out / "scene.json", &warnings);
  EXPECT_TRUE(warnings.empty());
  const Scene want = read_scene(kData / "scene.json");
  ASSERT_EQ(s.fixed.size(), 1u);
  ASSERT_EQ(s.objects.size(), 2u);
  const std::vector<std::pair<std::string, std::string>> roles{
      {"support", *want.support}, {"a", want.goal.a}, {"b", want.goal.b}};
  for (const auto& [id, name] : roles) {
    const Body* got = s.find(id);
    ASSERT_NE(got, nullptr) << id;
    const double iou = vision::polygon_iou(got->polygon, want.find(name)->polygon);
    const double h = vision::boundary_hausdorff(got->polygon, want.find(name)->polygon);
    std::printf("demo %s -> %s: IoU %.4f, Hausdorff %.3f mm, %zu vertices\n", name.c_str(), id.c_str(), iou, h,
                got->polygon.size());
    EXPECT_GE(iou, 0.98) << id;
    EXPECT_LE(h, 1.0) << id;
  }
  const Pose2d rel = goal_relative(s), rel_want = goal_relative(want);
  EXPECT_NEAR(rel.tx, rel_want.tx, 0.05);
  EXPECT_NEAR(rel.ty, rel_want.ty, 0.05);
  EXPECT_NEAR(rel.theta, rel_want.theta, 1e-3);
  ASSERT_TRUE(s.workspace.has_value());
  EXPECT_EQ(s.workspace->center, want.workspace->center);
  EXPECT_EQ(s.gripper.max_opening, want.gripper.max_opening);

  // The plan: solved, and valid by the independent checker.
  const Plan plan = read_plan(out / "plan.json");
  ASSERT_TRUE(plan.solved) << plan.reason.value_or("");
  EXPECT_GE(plan.moves.size(), 2u);
  const CheckReport rep = check_plan(s, plan);
  EXPECT_TRUE(rep.valid()) << (rep.violations.empty() ? "" : to_string(rep.violations[0], plan));

  const cv::Mat overlay = jig::cvio::imread((out / "overlay.png").string());
  EXPECT_EQ(overlay.cols, 1280);
  EXPECT_EQ(overlay.rows, 800);
  EXPECT_FALSE(jig::cvio::imread((out / "plan.png").string()).empty());
  EXPECT_NE(read_file(out / "plan.svg").find("<svg"), std::string::npos);
  EXPECT_NO_THROW(calib::load(out / "calib.json"));
}

TEST(Demo, MissingDataIsAUserError) {
  const fs::path empty = kTmp / "empty";
  fs::create_directories(empty);
  const JigRun r = run_jig(fmt::format("demo --data {} --out {}", empty.string(), (kTmp / "out_missing").string()));
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_EQ(lines_of(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find((empty / "background1.jpg").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not found"), std::string::npos) << r.err;
}

TEST(Demo, NoGraspExitsOneWithTheReason) {
  // The demo set with a gripper that opens 5 mm: nothing in the scene fits between the fingers.
  const fs::path data = kTmp / "narrow";
  fs::create_directories(data);
  for (const char* f : {"image.jpg", "background1.jpg", "background2.jpg", "points.json"})
    fs::copy_file(kData / f, data / f, fs::copy_options::overwrite_existing);
  auto goal = nlohmann::json::parse(read_file(kData / "goal.json"));
  goal["gripper"]["max_opening"] = 5;
  write_file_atomic(data / "goal.json", goal.dump(2));
  const fs::path out = kTmp / "out_narrow";
  const JigRun r = run_jig(fmt::format("{} --data {} --out {}", kDemo, data.string(), out.string()));
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_TRUE(has_line_starting(r.err, "plan        infeasible: ")) << r.err;
  EXPECT_FALSE(has_line_starting(r.err, "arm  ")) << r.err;
  const Plan plan = read_plan(out / "plan.json");
  EXPECT_FALSE(plan.solved);
  EXPECT_TRUE(plan.reason.has_value());
  EXPECT_TRUE(fs::exists(out / "scene.json"));
}
