// The pieces of `jig label --physics` that live in jig::grasp: drawing
// candidates (draw_candidates) and the plan of one grasp (plan_with_grasp).
// Oracles: the brute-force enumeration for the draws; for the plans, the
// insert move's finger contacts mapped back into the assembled frame by the
// plan's own pick placement (independent of the planner's internals) and the
// independent checker.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include <fmt/core.h>

#include "jig/geometry/check.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/grasp/labelling.hpp"

namespace {
using namespace jig;
using namespace jig::grasp;

std::vector<std::filesystem::path> scenes() {
  const std::filesystem::path d(JIG_DATASETS);
  std::vector<std::filesystem::path> v{d / "grasp" / "pen_cap.json", d / "grasp" / "screwdriver_sheath.json"};
  std::vector<std::filesystem::path> reg;
  for (const auto& e : std::filesystem::directory_iterator(d / "regression"))
    if (e.path().extension() == ".json" && e.path().filename().string()[0] == '0') reg.push_back(e.path());
  std::sort(reg.begin(), reg.end());
  for (std::size_t i = 0; i < reg.size(); i += 6) v.push_back(reg[i]);  // 10 of the 60
  return v;
}

TEST(PlanLabels, DrawsAreDistinctCandidatesOfTheBruteForceEnumeration) {
  GraspOptions go;
  for (const auto& f : scenes()) {
    SCOPED_TRACE(f.string());
    const Scene s = read_scene(f);
    const GraspProblem g = GraspProblem::from_scene(s, go);
    std::set<std::pair<int, Triple>> all;
    for (const Role r : kRoles)
      for (const Triple& t : g.candidates_brute(r)) all.insert({static_cast<int>(r), t});
    for (const int count : {1, 7, 40, 1000000}) {
      const auto d = draw_candidates(s, go, count, 5);
      EXPECT_EQ(d.size(), std::min<std::size_t>(count, all.size()));
      std::set<std::pair<int, Triple>> seen;
      for (const DrawnGrasp& x : d) {
        EXPECT_TRUE(all.count({static_cast<int>(x.role), x.triple})) << "not a candidate";
        EXPECT_TRUE(seen.insert({static_cast<int>(x.role), x.triple}).second) << "drawn twice";
        const Grasp3 e = g.grasp(x.role, x.triple);
        for (int c = 0; c < 3; ++c) {
          EXPECT_EQ(x.grasp.p[c], e.p[c]);
          EXPECT_EQ(x.grasp.n[c], e.n[c]);
        }
      }
      // Deterministic in the seed; another seed draws others.
      const auto again = draw_candidates(s, go, count, 5);
      ASSERT_EQ(again.size(), d.size());
      for (std::size_t i = 0; i < d.size(); ++i) EXPECT_EQ(again[i].triple, d[i].triple);
    }
    if (all.size() > 20) {
      const auto a = draw_candidates(s, go, 10, 5), b = draw_candidates(s, go, 10, 6);
      bool differ = false;
      for (std::size_t i = 0; i < a.size(); ++i) differ |= a[i].triple != b[i].triple || a[i].role != b[i].role;
      EXPECT_TRUE(differ);
    }
  }
}

// Both roles are drawn (each with about half the draws when both have many candidates).
TEST(PlanLabels, DrawsCoverBothRoles) {
  const Scene s = read_scene(std::filesystem::path(JIG_DATASETS) / "grasp" / "pen_cap.json");
  GraspOptions go;
  const GraspProblem g = GraspProblem::from_scene(s, go);
  ASSERT_GT(g.candidates(Role::fingers_on_a).size(), 200u);
  ASSERT_GT(g.candidates(Role::fingers_on_b).size(), 200u);
  const auto d = draw_candidates(s, go, 400, 3);
  const auto on_a = std::count_if(d.begin(), d.end(), [](const DrawnGrasp& x) { return x.role == Role::fingers_on_a; });
  EXPECT_GT(on_a, 150);
  EXPECT_LT(on_a, 250);
}

TEST(PlanLabels, ThePlanOfAGraspInsertsWithThatGrasp) {
  PlannerOptions po;
  po.time_limit_s = 30;
  int solved = 0, infeasible = 0, roles_solved[2] = {0, 0};
  for (const auto& f : scenes()) {
    const Scene s = read_scene(f);
    const GraspProblem g = GraspProblem::from_scene(s, po.grasp);
    for (const DrawnGrasp& x : draw_candidates(s, po.grasp, 6, 11)) {
      SCOPED_TRACE(fmt::format("{} role {} ({}, {}, {})", f.string(), static_cast<int>(x.role), x.triple.f1,
                               x.triple.f2, x.triple.s));
      const Plan p = plan_with_grasp(s, x, po);
      if (!p.solved) {
        ++infeasible;
        continue;
      }
      ++solved, ++roles_solved[role_index(x.role)];
      EXPECT_TRUE(check_plan(s, p).valid());
      ASSERT_FALSE(p.moves.empty());
      const Move& m = p.moves.back();
      ASSERT_EQ(m.role, MoveRole::insert);
      const int h = GraspProblem::held_object(x.role);
      EXPECT_EQ(m.object, g.object_id(h));
      // The fingers at pick, mapped to the held object's own frame by the
      // pick placement and into the assembled frame by its goal pose there,
      // are the grasp's finger contacts (in either order).
      const Pose2d to_asm = g.pose(h).compose(m.from.inverse());
      const Vec2d q0 = to_asm.apply(m.fingers[0]), q1 = to_asm.apply(m.fingers[1]);
      const auto near = [](Vec2d u, Vec2d v) { return (u - v).norm() < 1e-6; };
      EXPECT_TRUE((near(q0, x.grasp.p[0]) && near(q1, x.grasp.p[1])) || (near(q0, x.grasp.p[1]) && near(q1, x.grasp.p[0])))
          << q0.x << "," << q0.y << " " << q1.x << "," << q1.y << " vs " << x.grasp.p[0].x << "," << x.grasp.p[0].y
          << " " << x.grasp.p[1].x << "," << x.grasp.p[1].y;
    }
  }
  // Not vacuous: most drawn grasps have a plan, in both roles.
  EXPECT_GT(solved, 30);
  EXPECT_GT(roles_solved[0], 5);
  EXPECT_GT(roles_solved[1], 5);
  RecordProperty("solved", solved);
  RecordProperty("infeasible", infeasible);
}

// The caller's own accept test still applies (and only to the pinned grasp's plans).
TEST(PlanLabels, TheCallersAcceptTestApplies) {
  const Scene s = read_scene(std::filesystem::path(JIG_DATASETS) / "grasp" / "pen_cap.json");
  PlannerOptions po;
  const auto d = draw_candidates(s, po.grasp, 5, 2);
  int calls = 0;
  po.accept = [&calls](const Plan& p) {
    ++calls;
    EXPECT_EQ(*p.moves.back().score, 1.0);
    return false;
  };
  for (const DrawnGrasp& x : d) EXPECT_FALSE(plan_with_grasp(s, x, po).solved);
  EXPECT_GT(calls, 0);
}

}  // namespace
