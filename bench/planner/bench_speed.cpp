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
//               rbf model bench/results/svm_own.model (surrogate pre-filter,
//               RBF on the first block; and the exact order, every candidate
//               RBF-scored) / from_scene + candidates(), on the pen/cap and
//               screwdriver/sheath scenes.
// Run:
//   build/release/bench/planner/bench_speed --jig_out=bench/results/speed.json
// The rbf ranker's first grasp against the exact order's on scene sets:
//   build/release/bench/planner/bench_speed --jig_rank_agreement=DIR[,DIR...] [--jig_out=FILE]
#include <benchmark/benchmark.h>
#include <fmt/core.h>
#include <time.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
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

// The held pair's samples as the issue measured them: every edge midpoint
// (SamplingOptions::corner_angle = 0, 2,312 samples); the default corner rule
// samples the same pair with 1,397 (BM_Enumerate's second argument).
void BM_FromScene(benchmark::State& state) {
  const bool unindexed = state.range(0) != 0;
  grasp::GraspOptions go;
  go.sampling.spacing = 2;
  go.sampling.corner_angle = 0;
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
  const bool corner_rule = state.range(1) != 0;  // the default sampling (else every midpoint, as held)
  grasp::GraspOptions go;
  go.sampling.spacing = 2;
  if (!corner_rule) go.sampling.corner_angle = 0;
  go.unindexed_free_test = brute;
  Result& r = g_results[std::string(brute ? "enumerate_brute" : "enumerate_indexed") +
                        (corner_rule ? "_default_sampling" : "")];
  for (auto _ : state) {
    const double t0 = thread_cpu_ms();
    const grasp::GraspProblem g = grasp::GraspProblem::from_scene(pair_1024(), go);
    std::size_t n = 0;
    for (const grasp::Role role : grasp::kRoles) n += (brute ? g.candidates_brute(role) : g.candidates(role)).size();
    r.ms.push_back(thread_cpu_ms() - t0);
    r.info = {{"candidates", n}};
  }
}
BENCHMARK(BM_Enumerate)->Args({0, 0})->Args({1, 0})->Args({0, 1})->Args({1, 1})->Iterations(3)->Unit(benchmark::kMillisecond);

// Ranking with the best RBF model the repository holds (bench/results/svm_own.model:
// rbf, paper9 features, 163 support vectors) against enumerating, on the
// pen/cap and screwdriver/sheath scenes: enumerate = from_scene + candidates()
// of both roles; rank_rbf_first = RankedOrder of both roles with its default
// options (the surrogate of every candidate, then the RBF score of its first
// block of RankOptions{}.block) and the first grasp of each (the grasps tried
// per plan are ~1, bench_rankers.txt); rank_rbf_exact = the same with
// RankOptions::exact() (the RBF score of every candidate, the reference order).
const grasp::Ranker& rbf_ranker() {
  static const auto ranker =
      grasp::make_ranker("svm:" + (std::filesystem::path(JIG_SOURCE_DIR) / "bench/results/svm_own.model").string());
  return *ranker;
}

void BM_RankRbf(benchmark::State& state) {
  const grasp::Ranker& ranker = rbf_ranker();
  const char* file = state.range(0) == 0 ? "pen_cap.json" : "screwdriver_sheath.json";
  const Scene scene = read_scene(std::filesystem::path(JIG_DATASETS) / "grasp" / file);
  Result& e = g_results[std::string("enumerate_") + file];
  Result& r = g_results[std::string("rank_rbf_first_") + file];
  Result& x = g_results[std::string("rank_rbf_exact_") + file];
  for (auto _ : state) {
    const double t0 = thread_cpu_ms();
    const grasp::GraspProblem g = grasp::GraspProblem::from_scene(scene);
    std::array<std::vector<grasp::Triple>, 2> c;
    for (const grasp::Role role : grasp::kRoles) c[grasp::role_index(role)] = g.candidates(role);
    const double t1 = thread_cpu_ms();
    std::size_t scored = 0, scored_exact = 0, same_first = 0;
    std::array<std::size_t, 2> first{};
    for (const grasp::Role role : grasp::kRoles) {
      grasp::RankedOrder o(ranker, g, role, c[grasp::role_index(role)]);
      const auto it = o.next();
      benchmark::DoNotOptimize(it);
      first[grasp::role_index(role)] = it->index;
      scored += o.scored();
    }
    const double t2 = thread_cpu_ms();
    for (const grasp::Role role : grasp::kRoles) {
      grasp::RankedOrder o(ranker, g, role, c[grasp::role_index(role)], grasp::RankOptions::exact());
      const auto it = o.next();
      benchmark::DoNotOptimize(it);
      same_first += it->index == first[grasp::role_index(role)];
      scored_exact += o.scored();
    }
    const double t3 = thread_cpu_ms();
    e.ms.push_back(t1 - t0);
    r.ms.push_back(t2 - t1);
    x.ms.push_back(t3 - t2);
    e.info = {{"candidates", c[0].size() + c[1].size()}};
    r.info = {{"scored", scored}, {"taken", 2}, {"block", grasp::RankOptions{}.block}, {"first_equals_exact", same_first}};
    x.info = {{"scored", scored_exact}, {"taken", 2}};
  }
}
BENCHMARK(BM_RankRbf)->Arg(0)->Arg(1)->Iterations(3)->Unit(benchmark::kMillisecond);

// --jig_rank_agreement=DIR[,DIR...] (instead of the benchmarks): on every scene
// file of the directories (a `jig bench` set; index files are skipped), the
// candidates of both roles as the planner makes them (default PlannerOptions),
// and for the rbf model: whether RankedOrder's first (default options) is the
// exact order's first (RankOptions::exact()), per role with candidates and per
// instance (the first role with candidates: the first grasp the planner tries),
// and the exact rank of the lazy first when they differ. Also for blocks 16..1024.
int rank_agreement(const std::string& dirs, const std::string& out) {
  const grasp::Ranker& ranker = rbf_ranker();
  const std::vector<std::size_t> blocks = {16, 32, 64, 128, 256, 1024};
  struct Count {
    std::size_t roles = 0, roles_same = 0, inst = 0, inst_same = 0, scored = 0;
    std::vector<std::size_t> ranks;  // the lazy first's rank in the exact order, where they differ
  };
  nlohmann::json j;
  j["command"] = fmt::format("build/release/bench/planner/bench_speed --jig_rank_agreement={}", dirs);
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t comma = std::min(dirs.find(',', start), dirs.size());
    const std::filesystem::path dir = dirs.substr(start, comma - start);
    start = comma + 1;
    std::vector<std::filesystem::path> files;
    for (const auto& f : std::filesystem::directory_iterator(dir))
      if (f.path().extension() == ".json") files.push_back(f.path());
    std::sort(files.begin(), files.end());
    std::map<std::size_t, Count> counts;
    std::size_t skipped = 0, candidates = 0;
    for (const auto& f : files) {
      std::optional<Scene> scene;
      try {
        scene = read_scene(f);
      } catch (const std::exception&) {
        ++skipped;  // not a scene (an index or manifest)
        continue;
      }
      const grasp::PlannerOptions po;
      const grasp::GraspProblem g = grasp::GraspProblem::from_scene(*scene, po.grasp);
      bool first_role = true;
      for (const grasp::Role role : grasp::kRoles) {
        const auto c = g.candidates(role);
        if (c.empty()) continue;
        candidates += c.size();
        const std::vector<std::size_t> ref = grasp::rank_order_brute(ranker.score(g, role, c));
        for (std::size_t b : blocks) {
          Count& k = counts[b];
          grasp::RankedOrder o(ranker, g, role, c, grasp::RankOptions{b});
          const std::size_t got = o.next()->index;
          k.scored += o.scored();
          const bool same = got == ref[0];
          ++k.roles, k.roles_same += same;
          if (first_role) ++k.inst, k.inst_same += same;
          if (!same) k.ranks.push_back(static_cast<std::size_t>(std::find(ref.begin(), ref.end(), got) - ref.begin()));
        }
        first_role = false;
      }
    }
    fmt::print("{}: {} scenes ({} other files skipped), {} candidates\n", dir.string(), files.size() - skipped, skipped,
               candidates);
    fmt::print("  {:>6} {:>18} {:>22} {:>14} {:>16}\n", "block", "first = exact", "instances: first =", "scored/role",
               "median rank else");
    for (auto& [b, k] : counts) {
      std::sort(k.ranks.begin(), k.ranks.end());
      const std::size_t med = k.ranks.empty() ? 0 : k.ranks[k.ranks.size() / 2];
      fmt::print("  {:>6} {:>10}/{:<7} {:>14}/{:<7} {:>14.0f} {:>16}\n", b, k.roles_same, k.roles, k.inst_same, k.inst,
                 k.roles ? static_cast<double>(k.scored) / static_cast<double>(k.roles) : 0.0, med);
      j["sets"][dir.string()][std::to_string(b)] = {{"roles", k.roles},           {"roles_first_equal", k.roles_same},
                                                     {"instances", k.inst},        {"instances_first_equal", k.inst_same},
                                                     {"scored", k.scored},         {"ranks_where_different", k.ranks}};
    }
  }
  if (!out.empty()) write_file_atomic(out, j.dump(2) + "\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--jig_rank_agreement=", 0) != 0) continue;
    std::string out;
    for (int k = 1; k < argc; ++k)
      if (std::string(argv[k]).rfind("--jig_out=", 0) == 0) out = std::string(argv[k]).substr(10);
    return rank_agreement(a.substr(21), out);
  }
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
                 {"enumerate_brute_over_indexed_default_sampling",
                  ratio("enumerate_brute_default_sampling", "enumerate_indexed_default_sampling")},
                 {"rank_rbf_first_over_enumerate_pen_cap", ratio("rank_rbf_first_pen_cap.json", "enumerate_pen_cap.json")},
                 {"rank_rbf_first_over_enumerate_screwdriver_sheath",
                  ratio("rank_rbf_first_screwdriver_sheath.json", "enumerate_screwdriver_sheath.json")},
                 {"rank_rbf_exact_over_enumerate_pen_cap", ratio("rank_rbf_exact_pen_cap.json", "enumerate_pen_cap.json")},
                 {"rank_rbf_exact_over_enumerate_screwdriver_sheath",
                  ratio("rank_rbf_exact_screwdriver_sheath.json", "enumerate_screwdriver_sheath.json")}};
  fmt::print("{}\n", j["ratios"].dump(2));
  if (!out->empty()) write_file_atomic(*out, j.dump(2) + "\n");
  return 0;
}
