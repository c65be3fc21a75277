// jig::pair end to end: cut pairs found among distractors (truth by
// construction), the insertion guess on the demo's pen and cap, the scene
// with the proposal as its goal, and the input errors with their messages.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"
#include "jig/corpus/cut.hpp"
#include "jig/corpus/random_polygon.hpp"
#include "jig/geometry/polygon.hpp"
#include "jig/geometry/predicates.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/pair/pair.hpp"

namespace jig::pair {
namespace {

double u01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

std::vector<Vec2d> apply(const Pose2d& X, const std::vector<Vec2d>& r) {
  std::vector<Vec2d> out;
  for (Vec2d p : r) out.push_back(X.apply(p));
  return out;
}

// Largest displacement [mm] of b's vertices between two relative poses.
double pose_distance(const Pose2d& x, const Pose2d& y, const std::vector<Vec2d>& b) {
  double d = 0;
  for (Vec2d v : b) d = std::max(d, (x.apply(v) - y.apply(v)).norm());
  return d;
}

template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// Cut parts of random star outlines, apart at random poses, among star distractors.
TEST(Pair, FindsCutPairsAmongDistractors) {
  std::mt19937_64 rng(21);
  int cases = 0, top1 = 0;
  for (int k = 0; cases < 40 && k < 1000; ++k) {
    StarPolygonOptions so;
    so.radius = 25;
    so.jitter = 0.3;
    so.smooth = true;
    const std::vector<Vec2d> outline = random_star_polygon(rng, 16 + static_cast<int>(rng() % 16), so);
    CutOptions co;
    co.kind = static_cast<CutKind>(k % 3);
    co.angle = u01(rng) * 3.14159;
    co.point = {(u01(rng) - 0.5) * 8, (u01(rng) - 0.5) * 8};
    co.step = 5 + 4 * u01(rng);
    co.peg_width = 5 + 3 * u01(rng);
    co.peg_length = 6 + 4 * u01(rng);
    co.min_area_fraction = 0.2;
    const auto parts = cut_outline(outline, co);
    if (!parts) continue;
    const Pose2d Xa{-70, 0, u01(rng) * 6.28}, Xb{70, 0, u01(rng) * 6.28};
    std::vector<Body> objects{{"p", apply(Xa, parts->first)}, {"q", apply(Xb, parts->second)}};
    for (int d = 0; d < 3; ++d) {
      StarPolygonOptions ds;
      ds.radius = 12 + 8 * u01(rng);
      ds.center = {-120.0 + 120.0 * d, 110};
      const char id[3] = {'d', static_cast<char>('0' + d), '\0'};  // (not "d" + to_string: GCC 12's false -Wrestrict)
      objects.push_back({id, random_star_polygon(rng, 8 + static_cast<int>(rng() % 20), ds)});
    }
    std::shuffle(objects.begin(), objects.end(), rng);
    const PairResult r = propose(objects);
    ++cases;
    if (r.proposals.empty()) continue;  // counted as wrong
    const Proposal& best = r.proposals.front();
    // Truth: b assembled on a when both carry the outline's placement.
    const bool pq = best.a == "p" && best.b == "q", qp = best.a == "q" && best.b == "p";
    if (!pq && !qp) continue;
    const Pose2d truth = pq ? Xa.compose(Xb.inverse()) : Xb.compose(Xa.inverse());
    const Body& b = *std::find_if(objects.begin(), objects.end(), [&](const Body& o) { return o.id == best.b; });
    const Body& a = *std::find_if(objects.begin(), objects.end(), [&](const Body& o) { return o.id == best.a; });
    if (pose_distance(best.relative, truth, b.polygon) > 0.5) continue;
    ++top1;
    EXPECT_EQ(best.kind, ProposalKind::mate);
    EXPECT_FALSE(best.overlap);
    // Interiors disjoint within the spec's area tolerance (CGAL's Boolean operations), and
    // touching along the cut.
    const Polygon pa = Polygon::from_points(a.polygon), pb = Polygon::from_points(apply(best.relative, b.polygon));
    EXPECT_LE(CGAL::to_double(intersection_area(pa, pb)), 1e-6) << "case " << k;
    EXPECT_LT(CGAL::to_double(boundary_squared_distance(pa, pb)), 1e-12) << "case " << k;
  }
  EXPECT_EQ(cases, 40);
  EXPECT_GE(top1, 38) << top1 << " of " << cases << " top-1 correct";  // >= 95%
}

// The demo's bodies (datasets/demo/scene.json) as found objects, none fixed.
std::vector<Body> demo_objects() {
  const Scene s = read_scene(std::filesystem::path(JIG_DATASETS) / "demo" / "scene.json");
  std::vector<Body> objects = s.objects;
  for (const Body& f : s.fixed) objects.push_back(f);
  return objects;
}

Scene truth_scene() { return read_scene(std::filesystem::path(JIG_DATASETS) / "demo" / "scene.json"); }

TEST(Pair, GuessesThePenIntoTheCapAndSaysItIsAGuess) {
  Scene s;
  s.objects = demo_objects();
  const Scene with_support = choose_support(s);  // the bar: the largest
  ASSERT_EQ(with_support.support.value_or(""), "bar");
  const PairResult r = propose(with_support.objects);
  ASSERT_FALSE(r.proposals.empty());
  const Proposal& best = r.proposals.front();
  EXPECT_EQ(best.a, "cap");
  EXPECT_EQ(best.b, "pen");
  EXPECT_EQ(best.kind, ProposalKind::insertion_guess);
  EXPECT_TRUE(best.overlap);
  EXPECT_EQ(best.note.rfind("guess:", 0), 0u) << best.note;
  EXPECT_GT(best.score, 0);
  EXPECT_LE(best.score, 1);
  // The pen's axis along the cap's, as in the true goal (up to which end of the cap).
  const Scene truth = read_scene(std::filesystem::path(JIG_DATASETS) / "demo" / "scene.json");
  const double dtheta = std::remainder(best.relative.theta - truth.goal.relative->theta, 3.14159265358979323846);
  EXPECT_LT(std::abs(dtheta), 0.02) << best.relative.theta;
  // Among all three, the cap laid end to end on the bar (equal widths) is a mate: a top
  // view cannot tell it from a cut bar, which is why the support is chosen first.
  const PairResult all = propose(s.objects);
  ASSERT_FALSE(all.proposals.empty());
  EXPECT_EQ(all.proposals.front().kind, ProposalKind::mate);
  EXPECT_GT(all.proposals.front().score, 1);
}

TEST(Pair, NoGuessesMeansOnlyMates) {
  PairOptions o;
  o.insertion_guesses = false;
  Scene s;
  s.objects = demo_objects();
  EXPECT_TRUE(propose(choose_support(s).objects, o).proposals.empty());
}

TEST(Pair, WithGoalKeepsTheChosenSupport) {
  Scene s;
  s.objects = demo_objects();
  const Scene sup = choose_support(s);
  const Proposal p = propose(sup.objects).proposals.front();
  const Scene g = with_goal(sup, p);
  EXPECT_EQ(g.goal.a, "cap");
  EXPECT_EQ(g.goal.b, "pen");
  EXPECT_EQ(g.support.value_or(""), "bar");
  ASSERT_EQ(g.fixed.size(), 1u);
  EXPECT_EQ(g.fixed[0].id, "bar");
  EXPECT_EQ(g.objects.size(), 2u);
  // The written scene reads back with the goal (the file as another reader sees it).
  const std::filesystem::path f = std::filesystem::path(JIG_TEST_TMP) / "pair_with_goal.json";
  write_scene(f, g);
  const Scene back = read_scene(f);
  EXPECT_EQ(back.goal.a, "cap");
  EXPECT_NEAR(back.goal.relative->theta, p.relative.theta, 1e-12);
  EXPECT_TRUE(back.goal.overlap);
  // A scene with a fixed body keeps it; --support names another body.
  EXPECT_EQ(choose_support(truth_scene()).support.value_or(""), "bar");
  EXPECT_EQ(choose_support(s, std::string("pen")).support.value_or(""), "pen");
}

TEST(Pair, SupportErrorsNameTheProblem) {
  Scene s;
  s.objects = demo_objects();
  EXPECT_EQ(message_of([&] { choose_support(s, std::string("wall")); }), "--support wall: no such body in the scene");
  s.objects.pop_back();
  EXPECT_EQ(message_of([&] { choose_support(s); }),
            "no support: the scene has no fixed body and 2 objects (a support and a pair need three)");
}

TEST(Pair, ReadsAScenewithoutGoalAndRefusesOneObject) {
  const std::filesystem::path dir = std::filesystem::path(JIG_TEST_TMP);
  // A scene file with these objects and no goal.
  auto scene_text = [](const char* objects) {
    std::string t = R"({"format": "jig-scene/1", "units": "mm", "fixed": [], "support_friction": 0.4, "clearance": 10,)";
    t.append(R"( "gripper": {"max_opening": 60, "min_opening": 0, "finger_radius": 4, "friction": 0.5}, "objects": )");
    t.append(objects);
    t.append("}");
    return t;
  };
  write_file_atomic(dir / "nogoal.json", scene_text(R"([{"id": "u", "polygon": [[0,0],[10,0],[10,10]]},
      {"id": "v", "polygon": [[20,0],[30,0],[30,10]]}])"));
  const Scene s = read_scene_for_pairing((dir / "nogoal.json").string());
  EXPECT_EQ(s.objects.size(), 2u);
  EXPECT_TRUE(s.goal.a.empty());
  write_file_atomic(dir / "one.json", scene_text(R"([{"id": "u", "polygon": [[0,0],[10,0],[10,10]]}])"));
  EXPECT_EQ(message_of([&] { read_scene_for_pairing((dir / "one.json").string()); }),
            (dir / "one.json").string() + ": objects: 1 object; pairing needs at least two");
}

TEST(Pair, BadOptionsAreRefusedWithTheValue) {
  PairOptions o;
  o.sample_spacing = -1;
  EXPECT_EQ(message_of([&] { propose({}, o); }), "pairing option sample_spacing must be > 0, got -1");
  o = {};
  o.top = 0;
  EXPECT_EQ(message_of([&] { propose({}, o); }), "pairing option top must be >= 1, got 0");
  EXPECT_TRUE(propose({}).proposals.empty());
}

}  // namespace
}  // namespace jig::pair
