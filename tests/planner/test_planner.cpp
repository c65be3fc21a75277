// The planner on hand-made scenes with known answers; every plan goes through
// the independent checker. Also the `jig plan` exit codes and plan files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <random>
#include <sys/wait.h>
#include <nlohmann/json.hpp>

#include "../common/test_support.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/geometry/check.hpp"
#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"
#include "jig/corpus/outlines.hpp"
#include "jig/corpus/random_polygon.hpp"
#include "jig/geometry/simplify.hpp"
#include "jig/grasp/planner.hpp"
#include "jig/grasp/ranker.hpp"

namespace jig::grasp {
namespace {

Scene load(const std::string& name) { return read_scene(std::string(JIG_PLANNER_DATA) + "/" + name); }

// Plans, asserts the plan passes the checker, returns it.
Plan plan_checked(const Scene& scene, PlannerOptions o = {}) {
  o.time_limit_s = 60;
  const Plan plan = plan_assembly(scene, o);
  if (plan.solved) {
    const CheckReport r = check_plan(scene, plan);
    std::string lines;
    for (const auto& v : r.violations) lines += to_string(v, plan) + "\n";
    EXPECT_TRUE(r.valid()) << lines;
  }
  return plan;
}

std::vector<std::pair<std::string, MoveRole>> moves_of(const Plan& p) {
  std::vector<std::pair<std::string, MoveRole>> out;
  for (const Move& m : p.moves) out.emplace_back(m.object, m.role);
  return out;
}

TEST(Planner, PenIntoCapAgainstAWall) {
  const Plan p = plan_checked(read_scene(std::string(JIG_GEOMETRY_DATA) + "/pen_cap_scene.json"));
  ASSERT_TRUE(p.solved) << p.reason.value_or("");
  ASSERT_EQ(p.moves.size(), 2u);
  EXPECT_EQ(p.moves[0].role, MoveRole::support);
  EXPECT_EQ(p.moves[1].role, MoveRole::insert);
  EXPECT_GT(p.stats.candidates, 0);
  ASSERT_TRUE(p.moves[1].score);
}

TEST(Planner, LShapesIntoACorner) {
  const Plan p = plan_checked(load("l_corner.json"));
  ASSERT_TRUE(p.solved) << p.reason.value_or("");
  EXPECT_EQ(p.moves.size(), 2u);
}

TEST(Planner, NeedsTheRoleSwap) {
  // The block sits 3 mm proud of the holder's slot once assembled: no finger
  // pair on it is free, so the fingers must hold the holder (role 1).
  const Plan p = plan_checked(load("role_swap.json"));
  ASSERT_TRUE(p.solved) << p.reason.value_or("");
  const auto m = moves_of(p);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0], std::make_pair(std::string("block"), MoveRole::support));
  EXPECT_EQ(m[1], std::make_pair(std::string("holder"), MoveRole::insert));
}

TEST(Planner, ClearsABlockingObject) {
  // The only reachable support face (the table's top: guards 2 mm off its sides
  // keep anything from resting on a side) is covered by a box: it is moved first.
  const Plan p = plan_checked(load("needs_clear.json"));
  ASSERT_TRUE(p.solved) << p.reason.value_or("");
  const auto m = moves_of(p);
  ASSERT_GE(m.size(), 3u);
  EXPECT_EQ(m[0], std::make_pair(std::string("box"), MoveRole::clear));
  // Without clear moves the same scene is infeasible.
  PlannerOptions o;
  o.allow_clear = false;
  const Plan q = plan_checked(load("needs_clear.json"), o);
  EXPECT_FALSE(q.solved);
}

TEST(Planner, ProvablyInfeasibleEnclosedSupport) {
  // The support post is enclosed by fixed bodies with 2 mm gaps: nothing of
  // either object can touch it.
  const Plan p = plan_checked(load("enclosed_support.json"));
  EXPECT_FALSE(p.solved);
  EXPECT_EQ(p.reason, "no support placement");
  EXPECT_TRUE(p.moves.empty());
}

TEST(Planner, DeterministicForASeed) {
  PlannerOptions o;
  o.ranker = "random";
  o.seed = 7;
  const Scene s = load("l_corner.json");
  const Plan a = plan_checked(s, o), b = plan_checked(s, o);
  ASSERT_TRUE(a.solved);
  Plan a2 = a, b2 = b;
  a2.stats.time_ms = b2.stats.time_ms = 0;
  EXPECT_EQ(plan_to_json(a2), plan_to_json(b2));
}

TEST(Planner, ABuiltRankerIsUsedInsteadOfTheSpec) {
  const Scene s = load("l_corner.json");
  PlannerOptions by_spec;
  by_spec.ranker = "random";
  by_spec.seed = 7;
  PlannerOptions by_instance;
  by_instance.ranker = "svm:/no/such/model";  // not read when an instance is given
  by_instance.seed = 7;
  by_instance.ranker_instance = make_ranker("random", 7);
  Plan a = plan_checked(s, by_spec), b = plan_checked(s, by_instance);
  ASSERT_TRUE(a.solved);
  a.stats.time_ms = b.stats.time_ms = 0;
  EXPECT_EQ(plan_to_json(a), plan_to_json(b));
  // Without the instance the spec is read, and the missing model file is the error.
  by_instance.ranker_instance.reset();
  EXPECT_NE(test::error_of<InputError>([&] { (void)plan_assembly(s, by_instance); }).find("/no/such/model"),
            std::string::npos);
}

TEST(PlannerSearchParams, DefaultsAreTheTunedValues) {
  const SearchParams d;
  EXPECT_EQ(d.edge_positions, (std::vector<double>{0.5, 0.3, 0.7, 0.15, 0.85}));
  EXPECT_EQ(d.positions_per_edge, 5);
  EXPECT_EQ(d.short_edge_fingers, 4.0);
  EXPECT_EQ(d.insert_edge_directions, 2);
  EXPECT_EQ(d.insert_directions, 16);
  EXPECT_EQ(d.insert_start_margin, 1.0);
  EXPECT_EQ(d.max_finger_pairs, 400);
  EXPECT_EQ(d.clear_rings, 8);
  EXPECT_EQ(d.clear_ring_step, 0.5);
  EXPECT_EQ(d.clear_directions, 8);
  EXPECT_EQ(d.clear_attempts, 3);
  EXPECT_EQ(PlannerOptions{}.max_grasps_per_role, 400);
}

TEST(PlannerSearchParams, NoClearSpotsMakesTheBlockedSceneInfeasible) {
  // needs_clear.json is solved only by moving the box (ClearsABlockingObject):
  // with no ring of clear spots to move it to, it is infeasible, as with
  // allow_clear = false.
  PlannerOptions o;
  o.search.clear_rings = 0;
  const Plan p = plan_checked(load("needs_clear.json"), o);
  EXPECT_FALSE(p.solved);
  EXPECT_TRUE(p.moves.empty());
}

TEST(PlannerSearchParams, FewerPositionsPerEdgeTriesFewerPlacements) {
  // enclosed_support.json is infeasible whatever is tried: every grasp is
  // tried, and fewer placements per edge means fewer backtracks.
  const Scene s = load("enclosed_support.json");
  PlannerOptions all, one;
  one.search.positions_per_edge = 1;
  const Plan a = plan_checked(s, all), b = plan_checked(s, one);
  EXPECT_FALSE(a.solved);
  EXPECT_FALSE(b.solved);
  EXPECT_EQ(a.stats.tried, b.stats.tried);
  EXPECT_LE(b.stats.backtracks, a.stats.backtracks);
}

TEST(PlannerSearchParams, MaxGraspsBoundsTried) {
  PlannerOptions o;
  o.max_grasps_per_role = 1;
  const Plan p = plan_checked(load("enclosed_support.json"), o);
  EXPECT_FALSE(p.solved);
  EXPECT_LE(p.stats.tried, 2);  // one per role
}

TEST(PlannerSearchParams, AnInvalidValueIsRejectedByName) {
  const Scene s = load("l_corner.json");
  PlannerOptions o;
  o.search.positions_per_edge = 0;
  EXPECT_EQ(test::error_of<InputError>([&] { (void)plan_assembly(s, o); }),
            "planner search.positions_per_edge must be 1..5 (got 0)");
  o = {};
  o.search.insert_directions = -3;
  EXPECT_EQ(test::error_of<InputError>([&] { (void)plan_assembly(s, o); }),
            "planner search.insert_directions must be >= 0 (got -3)");
  o = {};
  o.search.clear_ring_step = 0;
  EXPECT_NE(test::error_of<InputError>([&] { (void)plan_assembly(s, o); }).find("clear_ring_step"), std::string::npos);
}

TEST(PlannerInsertRules, BadValuesAreRejectedByName) {
  const Scene s = load("l_corner.json");
  PlannerOptions o;
  o.insert_cone_margin = 1.5;
  EXPECT_EQ(test::error_of<InputError>([&] { (void)plan_assembly(s, o); }),
            "planner insert_cone_margin must be in [0, 1] (got 1.5)");
  o.insert_cone_margin = -0.5;
  EXPECT_EQ(test::error_of<InputError>([&] { (void)plan_assembly(s, o); }),
            "planner insert_cone_margin must be in [0, 1] (got -0.5)");
}

// The insertion cone (physics, issue 16: the supported object pushed off along
// its support) on the regression scenes, checked in closed form from the plan
// and the scene alone: with insert_cone_margin M every insert slide lies
// within atan(M * support_friction) of the support's inward normal at the
// plan's support contact (the normal of the support edge the contact lies on,
// found here by brute force over the edges). Without the rule some plan's
// slide leaves the cone (so the check can fail).
TEST(PlannerInsertRules, SlidesInsideTheSupportsFrictionCone) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(std::string(JIG_REGRESSION_DATA)))
    if (e.path().extension() == ".json" && e.path().filename() != "manifest.json" &&
        e.path().filename() != "expected.json")
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  files.resize(std::min<std::size_t>(files.size(), 12));
  // The inward unit normal of the support at point c: the edge of the support
  // body nearest c (an interior point of it: a vertex contact is skipped).
  const auto inward = [](const Scene& sc, const PlanContact& pc) -> std::optional<Vec2d> {
    for (const Body& b : sc.fixed) {
      if (b.id != pc.body) continue;
      double best = 1e9;
      std::optional<Vec2d> n;
      const std::size_t k = b.polygon.size();
      double area2 = 0;  // twice the signed area: > 0 counter-clockwise
      for (std::size_t i = 0; i < k; ++i) {
        const Vec2d p0 = b.polygon[i], p1 = b.polygon[(i + 1) % k];
        area2 += p0.x * p1.y - p1.x * p0.y;
      }
      const double side = area2 > 0 ? 1.0 : -1.0;
      for (std::size_t i = 0; i < k; ++i) {
        const Vec2d a = b.polygon[i], e = b.polygon[(i + 1) % k] - a;
        const double t = (pc.point - a).dot(e) / e.dot(e);
        if (t < 1e-6 || t > 1 - 1e-6) continue;
        const double d = (pc.point - (a + e * t)).norm();
        // A counter-clockwise polygon's outward normal of e is (e.y, -e.x); inward the opposite.
        if (d < best) best = d, n = Vec2d{-e.y, e.x} * (side / e.norm());
      }
      if (best < 1e-6) return n;
    }
    return std::nullopt;
  };
  // The least cosine between an insert slide and the inward normal (1: none measured).
  const auto worst_cos = [&](const Scene& sc, const Plan& p) {
    double c = 1;
    int measured = 0;
    for (const Move& m : p.moves) {
      if (m.role != MoveRole::insert || !m.contact) continue;
      const auto n = inward(sc, *m.contact);
      EXPECT_TRUE(n.has_value()) << "the support contact lies on no support edge";
      if (n) c = std::min(c, m.direction.dot(*n)), ++measured;
    }
    EXPECT_LE(measured, 1);
    return c;
  };
  constexpr double kMargin = 0.7;
  int solved = 0, base_solved = 0, outside = 0;
  for (const fs::path& f : files) {
    const Scene sc = read_scene(f.string());
    const double cone = std::cos(std::atan(kMargin * sc.support_friction));
    const Plan base = plan_checked(sc);
    if (base.solved) ++base_solved, outside += worst_cos(sc, base) < cone ? 1 : 0;
    PlannerOptions o;
    o.insert_cone_margin = kMargin;
    const Plan pc = plan_checked(sc, o);
    if (!pc.solved) continue;
    ++solved;
    EXPECT_GE(worst_cos(sc, pc), cone - 1e-9) << f;
  }
  EXPECT_GE(solved, base_solved - 2);  // the rule costs few instances here
  EXPECT_GT(outside, 0);                // unfiltered, some slide leaves the cone
}

TEST(Planner, TimeLimitGivesInfeasibleWithReason) {
  PlannerOptions o;
  o.time_limit_s = 1e-9;
  const Plan p = plan_assembly(load("enclosed_support.json"), o);
  EXPECT_FALSE(p.solved);
  EXPECT_EQ(p.reason, "time limit");
}

// The planner's own tests (finger disks, sweeps, their box and slab filters)
// against the independent checker: on every regression scene the first plan
// the planner offers passes check_plan (no checker_rejections), so no filter
// lets a colliding finger or sweep through. A filter that is too eager shows
// here (a finger box shrunk to 0.3 r gave 97 rejections over the set).
TEST(Planner, RegressionPlansPassTheCheckerFirstTime) {
  int scenes = 0;
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(std::string(JIG_DATASETS) + "/regression"))
    if (e.path().extension() == ".json" && e.path().filename().string() != "manifest.json" &&
        e.path().filename().string() != "expected.json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    const Scene s = read_scene(f);
    const Plan plan = plan_assembly(s, {});
    ASSERT_TRUE(plan.solved) << f;
    EXPECT_EQ(plan.stats.checker_rejections, 0) << f;
    EXPECT_TRUE(check_plan(s, plan).valid()) << f;
    ++scenes;
  }
  EXPECT_GE(scenes, 60);
}

TEST(Planner, BruteForceEnumerationGivesAValidPlanToo) {
  PlannerOptions o;
  o.brute = true;
  const Plan p = plan_checked(read_scene(std::string(JIG_GEOMETRY_DATA) + "/pen_cap_scene.json"), o);
  EXPECT_TRUE(p.solved);
}

// A scene with outlines a and b (mm, around their own centroids) apart next to
// a wall; once assembled, b sits against a's side, rotated, slightly inside
// (overlap allowed).
Scene random_scene(std::mt19937_64& rng, std::vector<Vec2d> pa, std::vector<Vec2d> pb) {
  std::uniform_real_distribution<double> u(0, 1);
  auto centre = [](std::vector<Vec2d>& pts, Vec2d at) {
    Vec2d c{0, 0};
    for (Vec2d p : pts) c = c + p;
    c = c * (1.0 / static_cast<double>(pts.size()));
    double r = 0;
    for (Vec2d& p : pts) {
      p = p - c + at;
      r = std::max(r, (p - at).norm());
    }
    return r;
  };
  const Vec2d ca{60 + 80 * u(rng), 80 + 40 * u(rng)}, cb{200 + 60 * u(rng), 90 + 40 * u(rng)};
  const double ra = centre(pa, ca), rb = centre(pb, cb);
  Scene s;
  s.fixed.push_back({"wall", {{0, 0}, {320, 0}, {320, 10}, {0, 10}}});
  s.objects.push_back({"a", pa});
  s.objects.push_back({"b", pb});
  s.goal.a = "a";
  s.goal.b = "b";
  const double theta = u(rng) * 6.28, dir = u(rng) * 6.28;
  const Vec2d target = ca + Vec2d{std::cos(dir), std::sin(dir)} * (0.5 * ra + 0.5 * rb);
  const Vec2d rcb = Pose2d{0, 0, theta}.apply(cb);
  s.goal.relative = Pose2d{target.x - rcb.x, target.y - rcb.y, theta};
  s.goal.overlap = true;
  s.support = "wall";
  s.gripper = {60, 0, 3, 0.5};
  return parse_scene(scene_to_json(s), "random");
}

// Plans every scene; every solved plan must pass the checker. Returns solved count.
int plan_all(const std::vector<Scene>& scenes) {
  int solved = 0;
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    PlannerOptions o;
    o.time_limit_s = 20;
    o.max_grasps_per_role = 60;
    const Plan p = plan_assembly(scenes[i], o);
    if (!p.solved) continue;
    ++solved;
    const CheckReport r = check_plan(scenes[i], p);
    EXPECT_TRUE(r.valid()) << "scene " << i << ": " << (r.violations.empty() ? "" : to_string(r.violations[0], p));
  }
  return solved;
}

#if defined(__SANITIZE_ADDRESS__)
constexpr int kRandomScenes = 8;
#else
constexpr int kRandomScenes = 200;
#endif

TEST(PlannerRandom, StarPolygonScenesAllCheck) {
  std::mt19937_64 rng(31337);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Scene> scenes;
  for (int i = 0; i < kRandomScenes; ++i) {
    StarPolygonOptions oa, ob;
    oa.radius = 12 + 8 * u(rng);
    oa.jitter = 0.25;
    oa.smooth = true;
    ob = oa;
    ob.radius = 10 + 6 * u(rng);
    const auto pa = random_star_polygon(rng, 8 + static_cast<int>(u(rng) * 24), oa);
    const auto pb = random_star_polygon(rng, 8 + static_cast<int>(u(rng) * 24), ob);
    scenes.push_back(random_scene(rng, pa, pb));
  }
  const int solved = plan_all(scenes);
  EXPECT_GE(solved, kRandomScenes * 3 / 4) << solved << " of " << kRandomScenes;
  RecordProperty("solved", solved);
}

TEST(PlannerRandom, RealOutlineScenesAllCheck) {
  const std::filesystem::path dir = shared_datasets_dir(JIG_SHARED_DATASETS);
  if (dir.empty()) GTEST_SKIP() << "../shared/datasets not found at " << JIG_SHARED_DATASETS;
  // Outlines: every MPEG-7 contour and every ESICUP part, in file order.
  std::vector<Outline> outlines;
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir / "mpeg7")) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) outlines.push_back(read_mpeg7(f));
  const std::size_t n_mpeg7 = outlines.size();
  files.clear();
  for (const auto& e : std::filesystem::directory_iterator(dir / "esicup")) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files)
    for (Outline& o : read_esicup(f)) outlines.push_back(std::move(o));
  std::mt19937_64 rng(2718);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Scene> scenes;
  int esicup = 0;
  while (static_cast<int>(scenes.size()) < kRandomScenes) {
    std::array<std::vector<Vec2d>, 2> parts;
    bool ok = true;
    for (auto& part : parts) {
      // Even scenes from ESICUP parts (after the MPEG-7 contours in the list), odd from MPEG-7.
      const std::size_t k = (scenes.size() % 2 == 0) ? n_mpeg7 + rng() % (outlines.size() - n_mpeg7) : rng() % n_mpeg7;
      const Outline& o = outlines[k];
      double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
      for (Vec2d p : o.points) {
        xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x), ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
      }
      const double scale = (25 + 15 * u(rng)) / std::max(xmax - xmin, ymax - ymin);  // to 25..40 mm
      std::vector<Vec2d> pts;
      for (Vec2d p : o.points) pts.push_back(p * scale);
      try {
        part = simplify_polygon(pts, 0.3);
      } catch (const InvalidPolygon&) {
        ok = false;
      }
    }
    if (!ok) continue;
    esicup += scenes.size() % 2 == 0;
    scenes.push_back(random_scene(rng, parts[0], parts[1]));
  }
  const int solved = plan_all(scenes);
  EXPECT_GE(solved, static_cast<int>(scenes.size()) / 2) << solved << " of " << scenes.size();
  RecordProperty("solved", solved);
  RecordProperty("scenes", static_cast<int>(scenes.size()));
  RecordProperty("esicup_scenes", esicup);
}

// --- the command ---

int run(const std::string& cmd) {
  const int status = std::system((cmd + " 2>/dev/null >/dev/null").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(PlanCommand, ExitCodesAndFiles) {
  const std::filesystem::path dir = std::filesystem::path(JIG_TEST_TMP) / "plan_cmd";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string jig = JIG_BINARY;
  const std::string ok = std::string(JIG_GEOMETRY_DATA) + "/pen_cap_scene.json";
  EXPECT_EQ(run(jig + " plan " + ok + " -o " + (dir / "p.json").string() + " --svg " + (dir / "p.svg").string() +
                " --png " + (dir / "p.png").string()),
            0);
  EXPECT_EQ(run(jig + " check " + ok + " " + (dir / "p.json").string()), 0);
  EXPECT_TRUE(std::filesystem::file_size(dir / "p.png") > 1000);
  EXPECT_NE(read_file(dir / "p.svg").find("<svg"), std::string::npos);
  // Infeasible: exit 1 and a plan file saying why.
  EXPECT_EQ(run(jig + " plan " + std::string(JIG_PLANNER_DATA) + "/enclosed_support.json -o " + (dir / "i.json").string()), 1);
  const Plan inf = read_plan(dir / "i.json");
  EXPECT_FALSE(inf.solved);
  EXPECT_EQ(inf.reason, "no support placement");
  // Bad input: exit 2, one line, and no output file.
  write_file_atomic(dir / "bad.json", "{\"format\": \"jig-scene/1\"}");
  const std::string cmd = jig + " plan " + (dir / "bad.json").string() + " -o " + (dir / "b.json").string() + " 2>&1";
  FILE* f = popen(cmd.c_str(), "r");
  std::string out;
  char buf[256];
  while (fgets(buf, sizeof buf, f)) out += buf;
  const int st = pclose(f);
  EXPECT_EQ(WEXITSTATUS(st), 2);
  EXPECT_EQ(out, "jig: " + (dir / "bad.json").string() + ": missing required field 'fixed'\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "b.json"));
}

// Runs `cmd` with stderr captured; returns the exit code and sets `out`.
int run_capture(const std::string& cmd, std::string& out) {
  FILE* f = popen((cmd + " 2>&1").c_str(), "r");
  out.clear();
  char buf[256];
  while (fgets(buf, sizeof buf, f)) out += buf;
  const int st = pclose(f);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// `jig plan --json`: status, moves, time_ms and (an addition) checker_rejections,
// the plans the planner's final check_plan refused (not part of backtracks).
TEST(PlanCommand, JsonReportsCheckerRejections) {
  const std::filesystem::path dir = std::filesystem::path(JIG_TEST_TMP) / "plan_cmd_json";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string scene = std::string(JIG_GEOMETRY_DATA) + "/pen_cap_scene.json";
  const std::string cmd = std::string(JIG_BINARY) + " plan " + scene + " -o " + (dir / "p.json").string() + " --json 2>/dev/null";
  FILE* f = popen(cmd.c_str(), "r");
  std::string out;
  char buf[256];
  while (fgets(buf, sizeof buf, f)) out += buf;
  const int st = pclose(f);
  ASSERT_EQ(WEXITSTATUS(st), 0) << out;
  const auto j = nlohmann::json::parse(out);
  const Plan lib = plan_checked(read_scene(scene));
  EXPECT_EQ(j["status"], "solved");
  EXPECT_EQ(j["moves"], lib.moves.size());
  EXPECT_TRUE(j["time_ms"].is_number());
  ASSERT_TRUE(j["checker_rejections"].is_number_integer()) << out;
  EXPECT_EQ(j["checker_rejections"].get<long long>(), lib.stats.checker_rejections);
}

TEST(PlanCommand, SearchFlags) {
  const std::filesystem::path dir = std::filesystem::path(JIG_TEST_TMP) / "plan_cmd_search";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string plan = std::string(JIG_BINARY) + " plan " + std::string(JIG_GEOMETRY_DATA) +
                           "/pen_cap_scene.json -o " + (dir / "p.json").string();
  std::string out;
  EXPECT_EQ(run_capture(plan + " --max-grasps 50 --positions-per-edge 3 --insert-directions 8 --finger-pairs 100"
                               " --clear-attempts 2",
                        out),
            0)
      << out;
  EXPECT_EQ(run_capture(plan + " --positions-per-edge 9", out), 2);
  EXPECT_EQ(out, "jig: --positions-per-edge must be in 1..5 (got 9)\n");
  EXPECT_EQ(run_capture(plan + " --max-grasps 0", out), 2);
  EXPECT_EQ(out, "jig: --max-grasps must be in 1..1000000 (got 0)\n");
  EXPECT_EQ(run_capture(plan + " --insert-directions -1", out), 2);
  EXPECT_NE(out.find("--insert-directions"), std::string::npos) << out;
}

}  // namespace
}  // namespace jig::grasp
