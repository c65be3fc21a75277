// 3-contact candidate enumeration: indexed (kd-tree) vs the all-triples
// reference, in ONE run, for n = 250, 500, 1000, 2000 boundary samples per
// object on the project's pen/cap scene (datasets/grasp/pen_cap.json).
// The brute force at n = 2000 runs on every 8th support sample only (its time
// is scaled by 8 and its set is compared with the index restricted to those
// samples); this is said in the table.
//
//   bench_grasp [--jig_out=FILE.json] [Google Benchmark flags]
#include <benchmark/benchmark.h>
#include <fmt/core.h>

#include <time.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "jig/core/file_io.hpp"
#include "jig/core/scene.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/grasp/enumerate.hpp"
#include "run_benchmarks.hpp"

namespace {
using jig::grasp::GraspProblem;
using jig::grasp::Role;
using jig::grasp::Triple;
using clock_type = std::chrono::steady_clock;

// CPU time of this thread [ms]: robust to other processes on a shared machine.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

struct Row {
  std::size_t samples[2] = {0, 0};
  std::size_t candidates = 0;
  std::size_t pairs = 0;
  double prep_ms = 0, indexed_ms = INFINITY, brute_ms = 0, closure_ms = 0;
  double indexed_cpu_ms = INFINITY, brute_cpu_ms = 0;
  int brute_stride = 1;
  bool same = false;
  std::size_t compared = 0;
};
std::map<int, Row> g_rows;
std::map<int, std::unique_ptr<GraspProblem>> g_problems;

const jig::Scene& scene() {
  static const jig::Scene s = jig::read_scene(std::filesystem::path(JIG_DATASETS) / "grasp" / "pen_cap.json");
  return s;
}

GraspProblem& problem(int n) {
  auto& p = g_problems[n];
  if (!p) {
    jig::grasp::GraspOptions o;
    o.samples_per_object = n;
    o.sampling.edge_midpoints = false;
    const auto t0 = clock_type::now();
    p = std::make_unique<GraspProblem>(GraspProblem::from_scene(scene(), o));
    g_rows[n].prep_ms = std::chrono::duration<double, std::milli>(clock_type::now() - t0).count();
    g_rows[n].samples[0] = p->samples(0).size();
    g_rows[n].samples[1] = p->samples(1).size();
  }
  return *p;
}

void BM_Indexed(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  GraspProblem& g = problem(n);
  Row& row = g_rows[n];
  std::size_t count = 0;
  for (auto _ : state) {
    const auto t0 = clock_type::now();
    const double c0 = thread_cpu_ms();
    count = 0;
    for (int role = 0; role < 2; ++role) {
      const auto c = g.candidates(static_cast<Role>(role));
      count += c.size();
      benchmark::DoNotOptimize(c.data());
    }
    row.indexed_ms = std::min(row.indexed_ms, std::chrono::duration<double, std::milli>(clock_type::now() - t0).count());
    row.indexed_cpu_ms = std::min(row.indexed_cpu_ms, thread_cpu_ms() - c0);
  }
  row.candidates = count;
  row.pairs = g.finger_pair_count(Role::fingers_on_a) + g.finger_pair_count(Role::fingers_on_b);
  state.counters["candidates"] = static_cast<double>(count);
  state.counters["candidates_per_s"] =
      benchmark::Counter(static_cast<double>(count), benchmark::Counter::kIsIterationInvariantRate);
  // Closure classification of the output (same cost for either enumerator).
  const auto t0 = clock_type::now();
  std::size_t closed = 0;
  for (int role = 0; role < 2; ++role)
    for (const Triple& t : g.candidates(static_cast<Role>(role))) closed += g.force_closed(static_cast<Role>(role), t);
  row.closure_ms = std::chrono::duration<double, std::milli>(clock_type::now() - t0).count();
  benchmark::DoNotOptimize(closed);
}

void BM_Brute(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  GraspProblem& g = problem(n);
  Row& row = g_rows[n];
  row.brute_stride = n >= 2000 ? 8 : 1;
  std::array<std::vector<Triple>, 2> out;
  std::array<std::vector<std::uint32_t>, 2> subset;
  for (int role = 0; role < 2; ++role)
    for (std::uint32_t k = 0; k < g.samples(GraspProblem::supported_object(static_cast<Role>(role))).size(); k += row.brute_stride)
      subset[role].push_back(k);
  for (auto _ : state) {
    const auto t0 = clock_type::now();
    const double c0 = thread_cpu_ms();
    for (int role = 0; role < 2; ++role) out[role] = g.candidates_brute(static_cast<Role>(role), subset[role]);
    row.brute_ms = std::chrono::duration<double, std::milli>(clock_type::now() - t0).count() * row.brute_stride;
    row.brute_cpu_ms = (thread_cpu_ms() - c0) * row.brute_stride;
  }
  std::size_t count = 0;
  row.same = true;
  for (int role = 0; role < 2; ++role) {
    std::vector<Triple> expect;
    for (const Triple& t : g.candidates(static_cast<Role>(role)))
      if (t.s % row.brute_stride == 0) expect.push_back(t);
    row.same = row.same && expect == out[role];
    count += out[role].size();
  }
  row.compared = count;
  state.counters["candidates"] = static_cast<double>(count);
  state.counters["sampled_1_in"] = row.brute_stride;
  state.counters["same_set"] = row.same;
}

}  // namespace

BENCHMARK(BM_Indexed)->Arg(250)->Arg(500)->Arg(1000)->Arg(2000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Brute)->Arg(250)->Arg(500)->Arg(1000)->Arg(2000)->Iterations(1)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  const std::optional<std::string> jig_out = jig::bench::run_benchmarks(argc, argv);
  if (!jig_out) return 1;
  const std::string& out = *jig_out;

  fmt::print("\npen/cap (datasets/grasp/pen_cap.json), both roles, one run\n");
  fmt::print("| n/object | samples cap+pen | finger pairs | candidates | indexed ms | brute ms | brute/indexed | "
             "indexed CPU ms | brute CPU ms | CPU ratio | same set | indexed CPU ns/(n+cand) | closure ms | sampling ms |\n"
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& [n, r] : g_rows) {
    if (!std::isfinite(r.indexed_ms)) continue;
    const double ratio = r.brute_ms > 0 ? r.brute_ms / r.indexed_ms : 0;
    const double cpu_ratio = r.brute_cpu_ms > 0 ? r.brute_cpu_ms / r.indexed_cpu_ms : 0;
    fmt::print("| {} | {}+{} | {} | {} | {:.3f} | {:.1f}{} | {:.0f}x | {:.3f} | {:.1f} | {:.0f}x | {}{} | {:.1f} | {:.1f} | {:.1f} |\n", n,
               r.samples[0], r.samples[1], r.pairs, r.candidates, r.indexed_ms, r.brute_ms,
               r.brute_stride > 1 ? fmt::format(" (1/{} of s, x{})", r.brute_stride, r.brute_stride) : "", ratio,
               r.indexed_cpu_ms, r.brute_cpu_ms, cpu_ratio, r.same ? "yes" : "NO",
               r.brute_stride > 1 ? fmt::format(" ({} compared)", r.compared) : "",
               1e6 * r.indexed_cpu_ms / static_cast<double>(2 * n + r.candidates), r.closure_ms, r.prep_ms);
    rows.push_back({{"n", n}, {"samples", {r.samples[0], r.samples[1]}}, {"finger_pairs", r.pairs},
                    {"candidates", r.candidates}, {"indexed_ms", r.indexed_ms}, {"brute_ms", r.brute_ms},
                    {"indexed_cpu_ms", r.indexed_cpu_ms}, {"brute_cpu_ms", r.brute_cpu_ms}, {"cpu_ratio", cpu_ratio},
                    {"brute_sampled_1_in", r.brute_stride}, {"ratio", ratio}, {"same_set", r.same},
                    {"closure_ms", r.closure_ms}, {"sampling_ms", r.prep_ms}});
  }
  if (!out.empty()) {
    jig::write_file_atomic(out, nlohmann::json{{"scene", "datasets/grasp/pen_cap.json"}, {"rows", rows}}.dump(1) + "\n");
    fmt::print("wrote {}\n", out);
  }
  return 0;
}
