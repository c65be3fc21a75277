// The learned ranker: training time for 3,000 and 30,000 labels, prediction
// throughput (grasps per second, one core), and ranking all candidates of a
// scene vs enumerating them.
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

#include "jig/geometry/file_io.hpp"
#include "jig/geometry/scene.hpp"
#include "jig/grasp/enumerate.hpp"
#include "jig/grasp/labelling.hpp"
#include "jig/grasp/ranker.hpp"
#include "jig/grasp/svm.hpp"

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
  real_outlines(JIG_SHARED_DATASETS, outlines, names);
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

void BM_FitFixed(benchmark::State& state) {
  const auto data = make_labels(static_cast<std::size_t>(state.range(0)));
  std::size_t svs = 0;
  for (auto _ : state) {
    const double t0 = cpu_ms();
    const SvmModel m = SvmModel::fit(data, "paper9", 100, 0.5, true);
    g_results[fmt::format("fit_cpu_ms_{}", state.range(0))] = cpu_ms() - t0;
    svs = m.support_vectors();
  }
  state.counters["labels"] = static_cast<double>(data.size());
  state.counters["support_vectors"] = static_cast<double>(svs);
}

void BM_TrainGridSearch(benchmark::State& state) {
  const auto data = make_labels(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    const double t0 = cpu_ms();
    const SvmModel m = SvmModel::train(data, TrainOptions{});
    g_results[fmt::format("train_grid_cpu_ms_{}", state.range(0))] = cpu_ms() - t0;
    benchmark::DoNotOptimize(m.c());
  }
  state.counters["labels"] = static_cast<double>(data.size());
}

void BM_Predict(benchmark::State& state) {
  const auto data = make_labels(3000);
  const SvmModel m = SvmModel::fit(data, "paper9", 100, 0.5, true);
  std::size_t k = 0;
  double sum = 0;
  for (auto _ : state) {
    sum += m.probability(data[k++ % data.size()].grasp);
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["support_vectors"] = static_cast<double>(m.support_vectors());
}

// Ranking every candidate of the pen/cap scene (spacing 2 mm) with the SVM vs
// enumerating them (indexed).
void BM_RankVsEnumerate(benchmark::State& state) {
  const auto data = make_labels(3000);
  const auto model_path = std::filesystem::temp_directory_path() / "jig_bench_rank.model";
  SvmModel::fit(data, "paper9", 100, 0.5, true).save(model_path);
  const auto ranker = make_ranker("svm:" + model_path.string());
  const auto quality = make_ranker("quality");
  const jig::Scene s = jig::read_scene(std::filesystem::path(JIG_DATASETS) / "grasp" / "pen_cap.json");
  const double t_prep = cpu_ms();
  const GraspProblem g = GraspProblem::from_scene(s);
  const double prep_ms = cpu_ms() - t_prep;
  for (auto _ : state) {
    const double t0 = cpu_ms();
    std::array<std::vector<Triple>, 2> c{g.candidates(0), g.candidates(1)};
    const double t1 = cpu_ms();
    double best = 0;
    for (int role = 0; role < 2; ++role)
      for (double v : ranker->score(g, role, c[role])) best = std::max(best, v);
    const double t2 = cpu_ms();
    for (int role = 0; role < 2; ++role)
      for (double v : quality->score(g, role, c[role])) best = std::max(best, v);
    const double t3 = cpu_ms();
    benchmark::DoNotOptimize(best);
    g_results["scene_candidates"] = static_cast<double>(c[0].size() + c[1].size());
    g_results["scene_enumerate_cpu_ms"] = t1 - t0;
    g_results["scene_sampling_cpu_ms"] = prep_ms;
    g_results["scene_rank_svm_cpu_ms"] = t2 - t1;
    g_results["scene_rank_quality_cpu_ms"] = t3 - t2;
  }
  std::filesystem::remove(model_path);
}
}  // namespace

BENCHMARK(BM_FitFixed)->Arg(3000)->Arg(30000)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrainGridSearch)->Arg(3000)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Predict);
BENCHMARK(BM_RankVsEnumerate)->Iterations(3)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  std::string out;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--jig_out=", 0) == 0) out = a.substr(10);
    else args.push_back(argv[i]);
  }
  int n_args = static_cast<int>(args.size());
  benchmark::Initialize(&n_args, args.data());
  if (benchmark::ReportUnrecognizedArguments(n_args, args.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  nlohmann::json j(g_results);
  fmt::print("\n{}\n", j.dump(1));
  if (!out.empty()) jig::write_file_atomic(out, j.dump(1) + "\n");
  return 0;
}
