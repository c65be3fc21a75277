// The learned ranker: training time for 3,000 and 30,000 labels (rbf and
// poly2), prediction throughput (grasps per second, one core), and ranking
// all candidates of a scene vs enumerating them (what each includes: see
// BM_RankVsEnumerate).
//   bench_grasp_svm [--jig_out=FILE.json] [Google Benchmark flags]
// Labels: scenes paired from the real outlines of ../shared/datasets when
// present, else the project's pen/cap and screwdriver scenes.
#include <benchmark/benchmark.h>
#include <fmt/core.h>

#include <time.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "jig/core/file_io.hpp"
#include "jig/core/scene.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/grasp/contacts.hpp"
#include "jig/grasp/enumerate.hpp"
#include "jig/corpus/outlines.hpp"
#include "jig/grasp/labelling.hpp"
#include "jig/grasp/ranker.hpp"
#include "jig/grasp/svm.hpp"
#include "run_benchmarks.hpp"

namespace {
using namespace jig::grasp;
std::map<std::string, double> g_results;

// CPU time of this thread [ms]: robust to other processes on a shared machine.
double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

std::vector<LabelledGrasp> make_labels(std::size_t n) {
  static std::map<std::size_t, std::vector<LabelledGrasp>> cache;
  auto& out = cache[n];
  if (!out.empty()) return out;
  std::vector<std::vector<jig::Vec2d>> outlines;
  std::vector<std::string> names;
  jig::real_outlines(JIG_SHARED_DATASETS, outlines, names);
  std::vector<jig::Scene> scenes;
  if (outlines.size() >= 2) {
    scenes = scenes_from_outlines(outlines, names, static_cast<int>(n / 120 + 1), 42);
  } else {
    for (const char* f : {"pen_cap.json", "screwdriver_sheath.json"})
      scenes.push_back(jig::read_scene(std::filesystem::path(JIG_DATASETS) / "grasp" / f));
  }
  LabelOptions o;
  o.per_scene = static_cast<int>(n / scenes.size() + 1);
  for (std::size_t i = 0; i < scenes.size() && out.size() < n; ++i) {
    o.seed = 1000 + i;
    const auto rows = label_scene(scenes[i], o);
    out.insert(out.end(), rows.begin(), rows.end());
  }
  if (out.size() > n) out.resize(n);
  return out;
}

// Kernel of the fixed fits: rbf (C 100, gamma 0.5) and poly2 (C 100, gamma 0.5).
void BM_FitFixed(benchmark::State& state, const std::string& kernel) {
  const auto data = make_labels(static_cast<std::size_t>(state.range(0)));
  std::size_t svs = 0;
  for (auto _ : state) {
    const double t0 = cpu_ms();
    const SvmModel m = SvmModel::fit(data, "paper9", 100, 0.5, true, kernel);
    g_results[fmt::format("fit_{}_cpu_ms_{}", kernel, state.range(0))] = cpu_ms() - t0;
    svs = m.support_vectors();
  }
  g_results[fmt::format("fit_{}_support_vectors_{}", kernel, state.range(0))] = static_cast<double>(svs);
  state.counters["labels"] = static_cast<double>(data.size());
  state.counters["support_vectors"] = static_cast<double>(svs);
}

void BM_TrainGridSearch(benchmark::State& state, const std::string& kernel) {
  const auto data = make_labels(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    const double t0 = cpu_ms();
    TrainOptions o;
    o.kernel = kernel;
    const SvmModel m = SvmModel::train(data, o);
    g_results[fmt::format("train_grid_{}_cpu_ms_{}", kernel, state.range(0))] = cpu_ms() - t0;
    benchmark::DoNotOptimize(m.c());
  }
  state.counters["labels"] = static_cast<double>(data.size());
}

// P(good) of one grasp (features + model + Platt), grasps cycled from the labels.
void BM_Predict(benchmark::State& state, const std::string& kernel) {
  const auto data = make_labels(3000);
  const SvmModel m = SvmModel::fit(data, "paper9", 100, 0.5, true, kernel);
  std::size_t k = 0;
  double sum = 0;
  for (auto _ : state) {
    sum += m.probability(data[k++ % data.size()].grasp);
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["support_vectors"] = static_cast<double>(m.support_vectors());
}

// Ranking every candidate of a scene (pen/cap, screwdriver/sheath; default sampling, 2 mm) vs
// enumerating them, all in this one benchmark run, each step repeated and its
// minimum thread CPU time kept:
//   sampling:    sample_boundary() of both assembled outlines (doubles), the
//                contacts both enumeration and ranking start from;
//   from_scene:  GraspProblem::from_scene: the sampling (exact) + per-sample
//                exact tests (finger disk free, on the hull) + hull data;
//   candidates:  candidates(0) + candidates(1) on the built problem (pair
//                search in the kd-tree, closure, condition 5, output);
//   rank_*:      Ranker::score of all candidates of both roles (features from
//                the samples + model + Platt), on the built problem; paper9
//                features (C 100, gamma 0.5) and, *_ext and *_ext2, those sets (C 100, gamma 0.1).
void BM_RankVsEnumerate(benchmark::State& state, const std::string& scene_file) {
  const auto data = make_labels(3000);
  const auto dir = std::filesystem::temp_directory_path();
  std::map<std::string, std::unique_ptr<Ranker>> rankers;
  for (const std::string set : {"paper9", "ext", "ext2"})
    for (const std::string kernel : {"rbf", "poly2"}) {
      const std::string name = "rank_svm_" + kernel + (set == "paper9" ? "" : "_" + set);
      const auto path = dir / fmt::format("jig_bench_{}.model", name);
      SvmModel::fit(data, set, 100, set == "paper9" ? 0.5 : 0.1, true, kernel).save(path);
      rankers[name] = make_ranker("svm:" + path.string());
      std::filesystem::remove(path);
    }
  rankers["rank_quality"] = make_ranker("quality");
  const jig::Scene s = jig::read_scene(std::filesystem::path(JIG_DATASETS) / "grasp" / scene_file);
  const std::string key = std::filesystem::path(scene_file).stem().string();
  std::map<std::string, double> best;
  auto keep = [&](const std::string& k, double v) {
    auto it = best.find(k);
    if (it == best.end() || v < it->second) best[k] = v;
  };
  std::size_t n_cand = 0;
  double sink = 0;
  for (auto _ : state) {
    for (int rep = 0; rep < 20; ++rep) {
      double t0 = cpu_ms();
      const GraspProblem g = GraspProblem::from_scene(s);
      keep("from_scene", cpu_ms() - t0);
      t0 = cpu_ms();
      for (int o = 0; o < 2; ++o) sink += static_cast<double>(sample_boundary(g.polygon(o), SamplingOptions{}).size());
      keep("sampling", cpu_ms() - t0);
      t0 = cpu_ms();
      std::array<std::vector<Triple>, 2> c{g.candidates(Role::fingers_on_a), g.candidates(Role::fingers_on_b)};
      keep("candidates", cpu_ms() - t0);
      n_cand = c[0].size() + c[1].size();
      for (const auto& [name, r] : rankers) {
        if (name == "rank_quality" && rep >= 5) continue;  // slow and exact: 5 repetitions
        t0 = cpu_ms();
        for (int role = 0; role < 2; ++role)
          for (double v : r->score(g, static_cast<Role>(role), c[role])) sink += v;
        keep(name, cpu_ms() - t0);
      }
    }
  }
  benchmark::DoNotOptimize(sink);
  for (const auto& [k, v] : best) g_results[key + "_" + k + "_cpu_ms"] = v;
  g_results[key + "_candidates"] = static_cast<double>(n_cand);
  {
    const GraspProblem g = GraspProblem::from_scene(s);
    g_results[key + "_finger_pairs"] = static_cast<double>(g.finger_pair_count(Role::fingers_on_a) + g.finger_pair_count(Role::fingers_on_b));
  }
  const double enumerate_all = best["from_scene"] + best["candidates"];
  const double enumerate_no_sampling = enumerate_all - best["sampling"];
  for (const std::string r : {"rank_svm_poly2", "rank_svm_rbf", "rank_svm_poly2_ext", "rank_svm_rbf_ext", "rank_svm_poly2_ext2",
                            "rank_svm_rbf_ext2", "rank_quality"}) {
    g_results[key + "_ratio_" + r + "_over_candidates"] = best[r] / best["candidates"];
    g_results[key + "_ratio_" + r + "_over_from_scene_plus_candidates"] = best[r] / enumerate_all;
    g_results[key + "_ratio_" + r + "_over_enumeration_without_sampling"] = best[r] / enumerate_no_sampling;
    g_results[key + "_" + r + "_ns_per_candidate"] = 1e6 * best[r] / static_cast<double>(n_cand);
  }
  g_results[key + "_candidates_ns_per_candidate"] = 1e6 * best["candidates"] / static_cast<double>(n_cand);
  state.counters["candidates"] = static_cast<double>(n_cand);
}
}  // namespace

BENCHMARK_CAPTURE(BM_FitFixed, rbf, std::string("rbf"))->Arg(3000)->Arg(30000)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FitFixed, poly2, std::string("poly2"))->Arg(3000)->Arg(30000)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainGridSearch, rbf, std::string("rbf"))->Arg(3000)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainGridSearch, poly2, std::string("poly2"))->Arg(3000)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Predict, rbf, std::string("rbf"));
BENCHMARK_CAPTURE(BM_Predict, poly2, std::string("poly2"));
BENCHMARK_CAPTURE(BM_RankVsEnumerate, pen_cap, std::string("pen_cap.json"))->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RankVsEnumerate, screwdriver_sheath, std::string("screwdriver_sheath.json"))
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  const std::optional<std::string> jig_out = jig::bench::run_benchmarks(argc, argv);
  if (!jig_out) return 1;
  const std::string& out = *jig_out;
  nlohmann::json j(g_results);
  fmt::print("\n{}\n", j.dump(1));
  if (!out.empty()) jig::write_file_atomic(out, j.dump(1) + "\n");
  return 0;
}
