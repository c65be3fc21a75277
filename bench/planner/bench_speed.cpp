// The speed figures of the profile issue, each as a ratio measured in ONE run
// (thread CPU time, median of the iterations; the machine is shared):
//   demo_plan:  the demo's plan (bench/planner/data/demo_scene.json, what
//               `jig demo` builds from its image) with the default arm's rule
//               (datasets/arm/arm.json, app/arm_rule.hpp) / without an arm;
//   from_scene: GraspProblem::from_scene on a seeded pair of 1,024-vertex
//               outlines, the finger-free tests through the edge grid
//               (DiskIndex) / every edge (GraspOptions::unindexed_free_test,
//               the test as it was);
//   enumerate:  from_scene + candidates() of both roles (grid, kd-tree,
//               per-finger bit rows) / from_scene (every edge) +
//               candidates_brute() of both roles; 3 iterations, since the
//               first in a process also pays the first touch of fresh memory
//               for the ~260 MB output (the "ms" arrays keep each one);
//   rank_rbf:   the best-first order's first grasp of each role with the
//               rbf model bench/results/svm_own.model / from_scene +
//               candidates(), on the pen/cap and screwdriver/sheath scenes.
// Run:
//   build/release/bench/planner/bench_speed --jig_out=bench/results/speed.json
#include <benchmark/benchmark.h>
#include <fmt/core.h>
#include <time.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <random>

#include "../../app/arm_rule.hpp"
#include "../grasp/run_benchmarks.hpp"
#include "jig/arm/config.hpp"
#include "jig/core/file_io.hpp"
#include "jig/corpus/random_polygon.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/grasp/enumerate.hpp"
#include "jig/grasp/planner.hpp"
#include "jig/grasp/ranker.hpp"

namespace {
using namespace jig;

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

struct Result {
  std::vector<double> ms;
  nlohmann::json info;
  double median() const {
    std::vector<double> v = ms;
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : v[v.size() / 2];
  }
};
std::map<std::string, Result> g_results;

const Scene& demo_scene() {
  static const Scene s = read_scene(std::filesystem::path(JIG_BENCH_DATA) / "demo_scene.json");
  return s;
}

// Two smooth star outlines of 1,024 vertices each (seeded), assembled at a
// seeded relative pose, next to a wall (as bench_planner's scenes).
const Scene& pair_1024() {
  static const Scene s = [] {
    std::mt19937_64 rng(1024);
    StarPolygonOptions oa;
    oa.radius = 14;
    oa.jitter = 0.25;
    oa.smooth = true;
    oa.center = {100, 100};
    StarPolygonOptions ob = oa;
    ob.radius = 11;
    ob.center = {220, 110};
    Scene sc;
    sc.fixed.push_back({"wall", {{0, 0}, {320, 0}, {320, 10}, {0, 10}}});
    sc.objects.push_back({"a", random_star_polygon(rng, 1024, oa)});
    sc.objects.push_back({"b", random_star_polygon(rng, 1024, ob)});
    const double theta = 1.3, dir = 2.1;
    const Vec2d target = Vec2d{100, 100} + Vec2d{std::cos(dir), std::sin(dir)} * 13.0;
    const Vec2d rcb = Pose2d{0, 0, theta}.apply({220, 110});
    sc.goal = {"a", "b", Pose2d{target.x - rcb.x, target.y - rcb.y, theta}, std::nullopt, true};
    sc.support = "wall";
    sc.gripper = {60, 0, 3, 0.5};
    return parse_scene(scene_to_json(sc), "bench pair_1024");
  }();
  return s;
}

void BM_DemoPlan(benchmark::State& state) {
  const bool with_arm = state.range(0) != 0;
  grasp::PlannerOptions po;
  po.grasp.sampling.spacing = 2;
  if (with_arm) po.arm = app::arm_rule(arm::read_arm_config(std::filesystem::path(JIG_DATASETS) / "arm" / "arm.json"));
  Result& r = g_results[with_arm ? "demo_plan_arm" : "demo_plan_no_arm"];
  for (auto _ : state) {
    const double t0 = thread_cpu_ms();
    const Plan plan = grasp::plan_assembly(demo_scene(), po);
    r.ms.push_back(thread_cpu_ms() - t0);
    r.info = {{"solved", plan.solved},           {"moves", plan.moves.size()},
              {"candidates", plan.stats.candidates}, {"backtracks", plan.stats.backtracks},
              {"tried", plan.stats.tried}};
  }
}
BENCHMARK(BM_DemoPlan)->Arg(0)->Arg(1)->Iterations(7)->Unit(benchmark::kMillisecond);

void BM_FromScene(benchmark::State& state) {
  const bool unindexed = state.range(0) != 0;
  grasp::GraspOptions go;
  go.sampling.spacing = 2;
  go.unindexed_free_test = unindexed;
  Result& r = g_results[unindexed ? "from_scene_unindexed" : "from_scene_grid"];
  for (auto _ : state) {
    const double t0 = thread_cpu_ms();
    const grasp::GraspProblem g = grasp::GraspProblem::from_scene(pair_1024(), go);
    r.ms.push_back(thread_cpu_ms() - t0);
    std::size_t free = 0;
    for (int o = 0; o < 2; ++o)
      for (std::size_t i = 0; i < g.samples(o).size(); ++i) free += g.finger_free(o, i);
    r.info = {{"samples", g.samples(0).size() + g.samples(1).size()}, {"finger_free", free}};
  }
}
BENCHMARK(BM_FromScene)->Arg(0)->Arg(1)->Iterations(7)->Unit(benchmark::kMillisecond);

void BM_Enumerate(benchmark::State& state) {
  const bool brute = state.range(0) != 0;
  grasp::GraspOptions go;
  go.sampling.spacing = 2;
  go.unindexed_free_test = brute;
  Result& r = g_results[brute ? "enumerate_brute" : "enumerate_indexed"];
  for (auto _ : state) {
    const double t0 = thread_cpu_ms();
    const grasp::GraspProblem g = grasp::GraspProblem::from_scene(pair_1024(), go);
    std::size_t n = 0;
    for (const grasp::Role role : grasp::kRoles) n += (brute ? g.candidates_brute(role) : g.candidates(role)).size();
    r.ms.push_back(thread_cpu_ms() - t0);
    r.info = {{"candidates", n}};
  }
}
BENCHMARK(BM_Enumerate)->Arg(0)->Arg(1)->Iterations(3)->Unit(benchmark::kMillisecond);

// Ranking with the best RBF model the repository holds (bench/results/svm_own.model:
// rbf, paper9 features, 163 support vectors) against enumerating, on the
// pen/cap and screwdriver/sheath scenes: enumerate = from_scene + candidates()
// of both roles; rank = RankedOrder of both roles (it scores every candidate:
// the rankers have no bound that would skip any) and the first grasp of each
// (the grasps tried per plan are ~1, bench_rankers.txt).
void BM_RankRbf(benchmark::State& state) {
  static const auto ranker =
      grasp::make_ranker("svm:" + (std::filesystem::path(JIG_SOURCE_DIR) / "bench/results/svm_own.model").string());
  const char* file = state.range(0) == 0 ? "pen_cap.json" : "screwdriver_sheath.json";
  const Scene scene = read_scene(std::filesystem::path(JIG_DATASETS) / "grasp" / file);
  Result& e = g_results[std::string("enumerate_") + file];
  Result& r = g_results[std::string("rank_rbf_first_") + file];
  for (auto _ : state) {
    const double t0 = thread_cpu_ms();
    const grasp::GraspProblem g = grasp::GraspProblem::from_scene(scene);
    std::array<std::vector<grasp::Triple>, 2> c;
    for (const grasp::Role role : grasp::kRoles) c[grasp::role_index(role)] = g.candidates(role);
    const double t1 = thread_cpu_ms();
    std::size_t scored = 0;
    for (const grasp::Role role : grasp::kRoles) {
      grasp::RankedOrder o(*ranker, g, role, c[grasp::role_index(role)]);
      benchmark::DoNotOptimize(o.next());
      scored += o.scored();
    }
    const double t2 = thread_cpu_ms();
    e.ms.push_back(t1 - t0);
    r.ms.push_back(t2 - t1);
    e.info = {{"candidates", c[0].size() + c[1].size()}};
    r.info = {{"scored", scored}, {"taken", 2}};
  }
}
BENCHMARK(BM_RankRbf)->Arg(0)->Arg(1)->Iterations(3)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  const auto out = jig::bench::run_benchmarks(argc, argv);
  if (!out) return 1;
  nlohmann::json j;
  j["command"] = "build/release/bench/planner/bench_speed --jig_out=bench/results/speed.json";
  j["time"] = "thread CPU time [ms], median of the iterations, all in this one run";
  for (const auto& [name, r] : g_results) j["runs"][name] = {{"median_ms", r.median()}, {"ms", r.ms}, {"result", r.info}};
  auto ratio = [&](const std::string& a, const std::string& b) {
    const double x = g_results[a].median(), y = g_results[b].median();
    return y > 0 ? x / y : 0.0;
  };
  j["ratios"] = {{"demo_plan_arm_over_no_arm", ratio("demo_plan_arm", "demo_plan_no_arm")},
                 {"from_scene_unindexed_over_grid", ratio("from_scene_unindexed", "from_scene_grid")},
                 {"enumerate_brute_over_indexed", ratio("enumerate_brute", "enumerate_indexed")},
                 {"rank_rbf_first_over_enumerate_pen_cap", ratio("rank_rbf_first_pen_cap.json", "enumerate_pen_cap.json")},
                 {"rank_rbf_first_over_enumerate_screwdriver_sheath",
                  ratio("rank_rbf_first_screwdriver_sheath.json", "enumerate_screwdriver_sheath.json")}};
  fmt::print("{}\n", j["ratios"].dump(2));
  if (!out->empty()) write_file_atomic(*out, j.dump(2) + "\n");
  return 0;
}
