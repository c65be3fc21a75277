// Planning time over a generated set of scenes (seeded: two smooth star
// polygons next to a wall, in a random assembled relation), with the indexed
// grasp enumerator and with the brute-force one, in one run. Reports median,
// p95 and max per mode as counters. Run:
//   build/release/bench/planner/bench_planner --benchmark_out=bench/results/planner.json
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>

#include "jig/geometry/scene_io.hpp"
#include "jig/corpus/random_polygon.hpp"
#include "jig/grasp/planner.hpp"

namespace {
using namespace jig;

std::vector<Scene> scene_set(int count, int vertices) {
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Scene> out;
  for (int i = 0; i < count; ++i) {
    StarPolygonOptions oa;
    oa.radius = 14;
    oa.jitter = 0.25;
    oa.smooth = true;
    oa.center = {100, 100};
    StarPolygonOptions ob = oa;
    ob.radius = 11;
    ob.center = {220, 110};
    Scene s;
    s.fixed.push_back({"wall", {{0, 0}, {320, 0}, {320, 10}, {0, 10}}});
    s.objects.push_back({"a", random_star_polygon(rng, vertices, oa)});
    s.objects.push_back({"b", random_star_polygon(rng, vertices, ob)});
    const double theta = u(rng) * 6.28, dir = u(rng) * 6.28;
    const Vec2d target = Vec2d{100, 100} + Vec2d{std::cos(dir), std::sin(dir)} * 13.0;
    const Vec2d rcb = Pose2d{0, 0, theta}.apply({220, 110});
    s.goal = {"a", "b", Pose2d{target.x - rcb.x, target.y - rcb.y, theta}, std::nullopt, true};
    s.support = "wall";
    s.gripper = {60, 0, 3, 0.5};
    out.push_back(parse_scene(scene_to_json(s), "bench"));
  }
  return out;
}

void BM_Plan(benchmark::State& state) {
  const bool brute = state.range(0) != 0;
  const std::vector<Scene> scenes = scene_set(30, static_cast<int>(state.range(1)));
  std::vector<double> ms;
  int solved = 0;
  for (auto _ : state) {
    ms.clear();
    solved = 0;
    for (const Scene& s : scenes) {
      grasp::PlannerOptions o;
      o.brute = brute;
      o.max_grasps_per_role = 60;
      o.grasp.sampling.spacing = static_cast<double>(state.range(2)) / 10.0;
      const auto t0 = std::chrono::steady_clock::now();
      const Plan p = grasp::plan_assembly(s, o);
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      solved += p.solved;
    }
  }
  std::sort(ms.begin(), ms.end());
  state.counters["median_ms"] = ms[ms.size() / 2];
  state.counters["p95_ms"] = ms[static_cast<std::size_t>(0.95 * static_cast<double>(ms.size() - 1))];
  state.counters["max_ms"] = ms.back();
  state.counters["solved"] = solved;
  state.counters["scenes"] = static_cast<double>(scenes.size());
}
}  // namespace

// Args: brute (0/1), vertices per object, contact spacing [0.1 mm].
BENCHMARK(BM_Plan)->ArgNames({"brute", "n", "spacing_dmm"})->Args({0, 24, 20})->Args({1, 24, 20})->Args({0, 48, 10})->Args({1, 48, 10})->Args({0, 48, 5})->Args({1, 48, 5})
    ->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
