// `jig bench [DATASET...] [--json [FILE]] [--plots DIR] [--ranker R]... [--jobs N]
// [--plans DIR] [--generate DIR --from SRC ...]`: plans every instance, writes
// every plan to a file and re-checks each solved one from that file in a
// separate `jig check` process (this executable, /proc/self/exe), prints a
// per-dataset and overall table (cli.md).
// Exit 1 when a plan is invalid or fewer are solved than a dataset's expected.json.
#ifdef JIG_HAVE_bench_runner
#include <fmt/format.h>

#include <stdlib.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <chrono>
#include <optional>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "arg_checks.hpp"
#include "command.hpp"
#include "ui.hpp"
#include "jig/grasp/ranker.hpp"
#include "jig/physics/replay.hpp"
#include "jig/bench/generate.hpp"
#include "jig/bench/paths.hpp"
#include "jig/bench/recheck.hpp"
#include "jig/bench/run.hpp"
#include "jig/bench/shard.hpp"
#include "jig/core/error.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/grasp/contacts.hpp"
#include "jig/core/file_io.hpp"
#include "jig/core/plan.hpp"

namespace {
namespace fs = std::filesystem;

struct Options {
  std::vector<std::string> datasets;
  std::string json, plots;
  std::vector<std::string> rankers{"quality"};
  int jobs = 1;
  double time_limit = 20;
  int max_grasps = 400;
  double spacing = 2.0;
  std::uint64_t seed = 1;
  int min_solved = -1;
  bool reference = false;
  double reference_time_limit = 60;
  int reference_max_vertices = 200;
  std::string reference_plans;
  std::string plans;                 // where the plans are written; empty: a temporary folder
  std::string shard;                 // "K/N": only that slice, its records into --json (shard.hpp)
  std::vector<std::string> merge;    // `jig bench merge SHARD...`
  double recheck_time_limit = 60;    // [s] per `jig check` re-check process
  bool physics = false;              // replay every solved plan (jig::physics)
  int physics_trials = 0;            // and N noisy replays of it
  // --generate
  std::string generate;
  std::vector<std::string> from{"own"};
  jig::bench::GenerateOptions gen;
  std::vector<std::string> cuts{"straight", "stepped", "peg"}, supports{"wall", "corner", "post"};
};

// A bar redrawn in place on a terminal; on a log (not a tty), a line every 10%.
void progress(std::size_t done, std::size_t total, const std::string& what) {
  if (jig::app::verbosity() == jig::app::Verbosity::quiet) return;
  static const bool tty = isatty(fileno(stderr)) != 0;
  if (!tty) {
    if (done == total || (done * 10 / total) != ((done - 1) * 10 / total))
      fmt::print(stderr, "{}/{} {}\n", done, total, what);
    return;
  }
  const int width = 30;
  const int fill = total ? static_cast<int>(width * done / total) : width;
  fmt::print(stderr, "\r[{}{}] {}/{} {}", std::string(fill, '#'), std::string(width - fill, '-'), done, total, what);
  if (done == total) fmt::print(stderr, "\n");
}

int generate(const Options& o) {
  jig::bench::GenerateOptions g = o.gen;
  g.cuts.clear(), g.supports.clear();
  for (const std::string& c : o.cuts) {
    const auto k = jig::parse_cut_kind(c);
    if (!k) throw jig::InputError(fmt::format("--cuts: unknown cut '{}' (straight, stepped, peg)", c));
    g.cuts.push_back(*k);
  }
  for (const std::string& s : o.supports) {
    const auto k = jig::bench::parse_support_kind(s);
    if (!k) throw jig::InputError(fmt::format("--supports: unknown support '{}' (wall, corner, post)", s));
    g.supports.push_back(*k);
  }
  std::vector<jig::Outline> outlines;
  for (const std::string& src : o.from)
    for (jig::Outline& ol : jig::bench::load_outlines(src, jig::bench::shared_datasets(), jig::bench::project_datasets()))
      outlines.push_back(std::move(ol));
  fmt::print(stderr, "generating {} instances from {} outlines (seed {})\n", g.count, outlines.size(), g.seed);
  const auto instances = jig::bench::generate(outlines, g);
  jig::bench::write_instances(o.generate, instances, g, o.from);
  fmt::print(stderr, "wrote {} scenes and manifest.json to {}\n", instances.size(), o.generate);
  return 0;
}

// A fresh folder under the system's temp directory, removed with everything in it.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "jig-bench-XXXXXX").string();
    if (!mkdtemp(tmpl.data()))
      throw jig::InputError(fmt::format("{}: cannot create a temporary folder for the plans ({})", tmpl, std::strerror(errno)));
    path = tmpl;
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// "svm:models/a.model" -> "svm_models_a.model": one folder name per ranker.
std::string folder_name(const std::string& ranker) {
  std::string out = ranker;
  for (char& c : out)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-') c = '_';
  return out;
}

int report(const Options& o, const std::vector<jig::bench::Dataset>& sets, int min_solved,
           const std::vector<std::pair<std::string, std::vector<jig::bench::InstanceResult>>>& by_ranker,
           const std::vector<jig::bench::ReferenceRecord>& ref, const std::string& checker);

// The planner options a shard's header records (results do not depend on --jobs).
nlohmann::json shard_options(const Options& o) {
  return {{"seed", o.seed}, {"time_limit", o.time_limit}, {"max_grasps", o.max_grasps}, {"spacing", o.spacing},
          {"recheck_time_limit", o.recheck_time_limit}, {"min_solved", o.min_solved}};
}

int bench(const Options& o) {
  std::optional<jig::bench::ShardSpec> shard;
  if (!o.shard.empty()) {
    shard = jig::bench::parse_shard(o.shard);
    if (o.json.empty())
      throw jig::InputError("--shard: give --json SHARD.json (the shard's records, for `jig bench merge`)");
    if (o.reference) throw jig::InputError("--shard: --reference runs on whole datasets, not on a shard");
    if (!o.plots.empty()) throw jig::InputError("--shard: --plots are drawn by `jig bench merge SHARD... --plots DIR`");
  }
  // Outputs are checked before minutes of planning (a typo costs nothing).
  if (!o.json.empty()) jig::check_writable(o.json);
  // Every solved plan is re-checked from its file by `<this executable> check`.
  const fs::path exe = jig::bench::self_executable();
  std::optional<TempDir> tmp;
  fs::path plans_root = o.plans;
  if (plans_root.empty()) plans_root = tmp.emplace().path;
  std::vector<jig::bench::Dataset> all_sets;
  if (o.datasets.empty()) all_sets.push_back(jig::bench::open_dataset(jig::bench::regression_set()));
  for (const std::string& d : o.datasets) all_sets.push_back(jig::bench::open_dataset(d));
  // --shard K/N: only instances i with i mod N == K - 1 of the whole list (shard.hpp).
  const jig::bench::ShardRun shard_run = jig::bench::make_shard_run(all_sets, o.rankers, shard_options(o));
  std::vector<std::size_t> shard_indices;
  const std::vector<jig::bench::Dataset> sets = shard ? jig::bench::slice(all_sets, *shard, shard_indices) : all_sets;
  // Every scene is read once before the planning: an unreadable one is one
  // line and exit 2 now, not minutes later among the results.
  for (const auto& d : sets)
    for (const auto& f : d.scenes) (void)jig::read_scene(f);
  std::size_t total = 0;
  for (const auto& d : sets) total += d.scenes.size();
  if (shard)
    fmt::print(stderr, "shard {}/{}: {} of {} instances\n", shard->k, shard->n, total, shard_run.total);
  std::vector<std::pair<std::string, std::vector<jig::bench::InstanceResult>>> by_ranker;
  for (const std::string& ranker : o.rankers) {
    jig::bench::RunOptions ro;
    ro.planner.ranker = ranker;
    ro.planner.seed = o.seed;
    // Built once: a model file is read once, not per instance inside its plan time.
    ro.planner.ranker_instance = jig::grasp::make_ranker(ranker, o.seed);
    ro.planner.time_limit_s = o.time_limit;
    ro.planner.max_grasps_per_role = o.max_grasps;
    ro.planner.grasp.sampling.spacing = o.spacing;
    ro.jobs = o.jobs;
    ro.recheck_exe = exe;
    ro.recheck_time_limit_s = o.recheck_time_limit;
    ro.plans_dir = o.rankers.size() > 1 ? plans_root / folder_name(ranker) : plans_root;
    if (o.physics)
      ro.physics = [trials = o.physics_trials](const fs::path& file, const jig::Scene& scene, const jig::Plan& plan) {
        const jig::physics::Params params = jig::physics::read_params(file);
        jig::bench::PhysicsVerdict v;
        const auto t0 = std::chrono::steady_clock::now();
        const jig::physics::ReplayResult r = jig::physics::replay(scene, plan, params);
        v.replay_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        v.success = r.success;
        if (!r.success) v.failure = jig::physics::key(r.failure);
        // Noise seeds 1001.. (as bench/physics/replay_set.py), apart from jig plan --physics's 1..N.
        if (trials > 0) v.success_rate = jig::physics::replay_trials(scene, plan, params, trials, true, 1001).success_rate;
        return v;
      };
    std::error_code ec;
    fs::create_directories(ro.plans_dir, ec);
    if (ec) throw jig::InputError(fmt::format("{}: cannot create folder ({})", ro.plans_dir.string(), ec.message()));
    const std::string what = "instances (" + ranker + ")";
    ro.progress = [&](std::size_t done, std::size_t n) {
      if (done == n || done % std::max<std::size_t>(1, n / 200) == 0) progress(done, n, what);
    };
    fmt::print(stderr, "planning {} instances with ranker {}, {} jobs\n", total, ranker, o.jobs);
    by_ranker.emplace_back(ranker, jig::bench::run_bench(sets, ro));
  }
  if (shard) {
    // The shard's own table, then its records for `jig bench merge` (which applies expected.json).
    std::vector<std::vector<jig::bench::InstanceResult>> results;
    for (auto& [ranker, rs] : by_ranker) {
      fmt::print(stderr, "\nranker {} (shard {}/{}):\n{}", ranker, shard->k, shard->n,
                 jig::bench::format_table({jig::bench::summarise("shard", rs)}));
      results.push_back(rs);
    }
    jig::write_file_atomic(o.json, jig::bench::shard_jsonl(shard_run, *shard, shard_indices, results));
    if (o.json != "-") fmt::print(stderr, "shard records -> {}\n", o.json);
    const jig::bench::Summary s = jig::bench::summarise("shard", by_ranker.front().second);
    for (const auto& r : by_ranker.front().second)
      if (r.outcome == jig::bench::Outcome::invalid || r.outcome == jig::bench::Outcome::error)
        fmt::print(stderr, "{}: {}/{}: {}\n", jig::bench::to_string(r.outcome), r.dataset, r.file, r.reason);
    return s.errors > 0 ? 2 : s.invalid > 0 ? 1 : 0;
  }
  // Completeness reference: the exhaustive search of reference.hpp (shares no
  // code with the planner) on the instances of at most --reference-max-vertices.
  std::vector<jig::bench::ReferenceRecord> ref;
  if (o.reference) {
    jig::bench::ReferenceRunOptions ro;
    ro.reference.time_limit_s = o.reference_time_limit;
    ro.max_vertices = o.reference_max_vertices;
    ro.jobs = o.jobs;
    ro.progress = [&](std::size_t done, std::size_t n) {
      if (done == n || done % std::max<std::size_t>(1, n / 200) == 0) progress(done, n, "instances (reference)");
    };
    fmt::print(stderr, "reference: exhaustive search (spacing {} mm, positions every {} mm, {} extra angles, {} directions), "
               "instances up to {} vertices, {} s each\n", ro.reference.spacing, ro.reference.position_step,
               ro.reference.angle_steps, ro.reference.directions, ro.max_vertices, ro.reference.time_limit_s);
    ref = jig::bench::run_reference(sets, ro);
    if (!o.reference_plans.empty()) {
      std::error_code ec;
      fs::create_directories(o.reference_plans, ec);
      if (ec) throw jig::InputError(fmt::format("{}: cannot create folder ({})", o.reference_plans, ec.message()));
      for (const auto& r : ref)
        if (r.result.plan) jig::write_plan(fs::path(o.reference_plans) / (r.dataset + "-" + r.file), *r.result.plan);
      fmt::print(stderr, "reference plans -> {}\n", o.reference_plans);
    }
  }
  return report(o, sets, o.min_solved, by_ranker, ref, exe.filename().string());
}

// `jig bench merge SHARD...`: the shards' records joined in run order, then the
// table, JSON and plots exactly as one run reports them.
int merge(const Options& o) {
  if (!o.json.empty()) jig::check_writable(o.json);
  std::vector<std::filesystem::path> files(o.merge.begin(), o.merge.end());
  const jig::bench::MergedRun m = jig::bench::merge_shards(files);
  std::vector<jig::bench::Dataset> sets;
  for (std::size_t d = 0; d < m.run.dataset_names.size(); ++d)
    sets.push_back({m.run.dataset_names[d], {}, m.run.dataset_expected[d]});
  const int min_solved = m.run.options.value("min_solved", -1);
  fmt::print(stderr, "merged {} shards: {} instances, rankers {}\n", files.size(), m.run.total, fmt::join(m.run.rankers, ", "));
  return report(o, sets, min_solved, m.by_ranker, {}, "jig");
}

int report(const Options& o, const std::vector<jig::bench::Dataset>& sets, int min_solved,
           const std::vector<std::pair<std::string, std::vector<jig::bench::InstanceResult>>>& by_ranker,
           const std::vector<jig::bench::ReferenceRecord>& ref, const std::string& checker) {
  const auto& results = by_ranker.front().second;
  int code = 0;
  std::vector<jig::bench::Summary> rows;
  for (const auto& d : sets) {
    std::vector<jig::bench::InstanceResult> mine;
    for (const auto& r : results)
      if (r.dataset == d.name) mine.push_back(r);
    rows.push_back(jig::bench::summarise(d.name, mine));
    const int expected = min_solved >= 0 && sets.size() == 1 ? min_solved : d.expected_solved;
    if (expected >= 0 && rows.back().solved < expected) {
      fmt::print(stderr, "REGRESSION: {}: {} solved, expected at least {}\n", d.name, rows.back().solved, expected);
      code = 1;
    }
  }
  const jig::bench::Summary overall = jig::bench::summarise("all", results);
  // Scaling: slope of the datasets' median time against their median size (log-log).
  double median_exponent = 0;
  if (rows.size() >= 3) {  // a series of sizes (e.g. the same instances resampled)
    std::vector<double> xs, ys;
    for (const auto& r : rows) xs.push_back(r.vertices_median), ys.push_back(r.time_median);
    median_exponent = jig::bench::loglog_slope(xs, ys);
  }
  for (const auto& [ranker, rs] : by_ranker) {
    std::vector<jig::bench::Summary> table = rows;
    if (ranker != by_ranker.front().first) {
      table.clear();
      for (const auto& d : sets) {
        std::vector<jig::bench::InstanceResult> mine;
        for (const auto& r : rs)
          if (r.dataset == d.name) mine.push_back(r);
        table.push_back(jig::bench::summarise(d.name, mine));
      }
    }
    table.push_back(jig::bench::summarise("all", rs));
    fmt::print(stderr, "\nranker {}:\n{}", ranker, jig::bench::format_table(table));
  }
  for (const auto& r : results)
    if (r.outcome == jig::bench::Outcome::invalid || r.outcome == jig::bench::Outcome::error)
      fmt::print(stderr, "{}: {}/{}: {}\n", jig::bench::to_string(r.outcome), r.dataset, r.file, r.reason);
  fmt::print(stderr, "re-check: {} plans re-checked from their files by separate `{} check` processes: median {:.1f} ms, "
             "max {:.1f} ms, {:.0f} ms in all; {} plans rejected by the planner's own final check (checker_rejections)\n",
             overall.rechecked, checker, overall.recheck_median, overall.recheck_max, overall.recheck_total,
             overall.checker_rejections);
  if (!o.plans.empty()) fmt::print(stderr, "plans -> {}\n", o.plans);
  if (median_exponent != 0)
    fmt::print(stderr, "time exponent over the datasets' medians (log-log fit of median ms vs median vertices): {:.2f}\n",
               median_exponent);
  nlohmann::json reference_json;
  if (o.reference) {
    int ran = 0, solvable = 0, unsolvable = 0, unknown = 0, errors = 0, both = 0, jig_on_unsolvable = 0, rejected = 0;
    std::vector<double> ref_times;
    nlohmann::json missed = nlohmann::json::array();
    for (std::size_t i = 0; i < ref.size(); ++i) {
      const auto& r = ref[i];
      if (!r.ran) continue;
      ++ran;
      if (!r.error.empty()) {
        ++errors;
        fmt::print(stderr, "reference error: {}/{}: {}\n", r.dataset, r.file, r.error);
        continue;
      }
      ref_times.push_back(r.result.time_ms);
      rejected += r.result.checker_rejected > 0;
      const bool j_ok = results[i].outcome == jig::bench::Outcome::solved;
      switch (r.result.status) {
        case jig::bench::ReferenceStatus::solvable:
          ++solvable, both += j_ok;
          if (!j_ok) missed.push_back(r.dataset + "/" + r.file);
          break;
        case jig::bench::ReferenceStatus::unsolvable: ++unsolvable, jig_on_unsolvable += j_ok; break;
        case jig::bench::ReferenceStatus::unknown: ++unknown; break;
      }
    }
    fmt::print(stderr, "\nreference: {} instances searched ({} skipped as larger than {} vertices): {} solvable, {} unsolvable, "
               "{} unknown (time limit), {} errors, {} with a found plan rejected by the checker; time median {:.0f} ms, max {:.0f} ms\n",
               ran, ref.size() - static_cast<std::size_t>(ran), o.reference_max_vertices, solvable, unsolvable, unknown,
               errors, rejected, jig::bench::percentile(ref_times, 0.5), jig::bench::percentile(ref_times, 1.0));
    fmt::print(stderr, "jig solved {} of the {} solvable ({:.1f}%); jig solved {} the reference found unsolvable "
               "(plans outside its form, e.g. clear moves)\n",
               both, solvable, solvable ? 100.0 * both / solvable : 0.0, jig_on_unsolvable);
    for (const auto& m : missed) fmt::print(stderr, "  solvable, not solved by jig: {}\n", m.get<std::string>());
    reference_json = {{"searched", ran},
                      {"solvable", solvable},
                      {"unsolvable", unsolvable},
                      {"unknown", unknown},
                      {"errors", errors},
                      {"jig_solved_of_solvable", both},
                      {"jig_solved_of_unsolvable", jig_on_unsolvable},
                      {"missed", missed},
                      {"time_ms", {{"median", jig::bench::percentile(ref_times, 0.5)},
                                   {"max", jig::bench::percentile(ref_times, 1.0)}}}};
  }
  if (overall.invalid > 0) {
    fmt::print(stderr, "FAIL: {} invalid plans\n", overall.invalid);
    code = 1;
  }
  if (overall.errors > 0) {
    // Instances that could not be read or planned (a bad scene file): bad input.
    fmt::print(stderr, "FAIL: {} instances could not be read (listed above)\n", overall.errors);
    code = 2;
  }
  if (!o.json.empty()) {
    std::string text = jig::bench::results_json(results, rows, overall);
    {
      auto j = nlohmann::json::parse(text);
      j["summary"]["median_time_exponent"] = median_exponent;
      if (o.reference) {
        j["summary"]["reference"] = reference_json;
        // Per instance: the reference's verdict ("not searched" above --reference-max-vertices).
        for (std::size_t i = 0; i < ref.size() && i < j["instances"].size(); ++i)
          j["instances"][i]["reference"] = !ref[i].ran             ? "not searched"
                                           : !ref[i].error.empty() ? "error"
                                                                   : jig::bench::to_string(ref[i].result.status);
      }
      for (std::size_t k = 1; k < by_ranker.size(); ++k)
        j["summary"]["rankers"][by_ranker[k].first] =
            nlohmann::json::parse(jig::bench::results_json(by_ranker[k].second, {}, jig::bench::summarise("all", by_ranker[k].second)))["summary"];
      // File names are bytes: one that is not UTF-8 is written with U+FFFD.
      text = j.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
    }
    jig::write_file_atomic(o.json, text);
  }
  if (!o.plots.empty())
    for (const fs::path& p : jig::bench::write_plots(o.plots, results, by_ranker)) fmt::print(stderr, "plot: {}\n", p.string());
  return code;
}

const bool registered = jig::app::add_command(
    "bench", "Plans and checks every instance of benchmark datasets (default: the regression set); or --generate one",
    [](CLI::App& sub) -> jig::app::Runner {
      auto o = std::make_shared<Options>();
      sub.add_option("DATASET", o->datasets, "Folders of jig-scene/1 files (or scene files); default datasets/regression");
      // `--json` alone prints to stdout as every other command's --json does; `--json FILE` writes FILE (as before).
      sub.add_option("--json", o->json, "One record per instance plus the summary (JSON): to FILE, or stdout without one (or -)")
          ->expected(0, 1)->default_str("-");
      sub.add_option("--plots", o->plots, "Write SVG plots into this folder");
      sub.add_option("--ranker", o->rankers, "quality | svm:MODEL | random; several (comma-separated) compare them, the first is reported")
          ->delimiter(',')->capture_default_str();
      sub.add_flag("--physics", o->physics,
                   "Replay every solved plan in the physics world (as jig replay): physical success per dataset and ranker");
      sub.add_option("--physics-trials", o->physics_trials, "--physics: also N noisy replays of each (jig replay --noise, seeds 1001..)")
          ->capture_default_str()->check(CLI::Range(0, 1000));
      sub.add_option("--jobs", o->jobs, "Instances planned in parallel")->capture_default_str()->check(CLI::Range(1, 256));
      sub.add_option("--time-limit", o->time_limit, "Per-instance time limit [s]")->capture_default_str()
          ->check(jig::app::finite_above(0, 1e7));
      sub.add_option("--max-grasps", o->max_grasps, "Ranked grasps tried per role")->capture_default_str()
          ->check(CLI::Range(1, 1000000));
      sub.add_option("--spacing", o->spacing, "Contact sample spacing [mm]")->capture_default_str()
          ->check(jig::app::finite_in(jig::grasp::kMinSampleSpacing, 1e6));
      sub.add_option("--seed", o->seed, "Planner seed (random ranker); with --generate, the generator's seed")->capture_default_str()
          ->check(jig::app::decimal_digits());
      sub.add_option("--min-solved", o->min_solved, "Exit 1 when fewer are solved (one dataset; overrides its expected.json)")
          ->check(CLI::Range(0, 100000000));
      sub.add_flag("--reference", o->reference,
                   "Also run the exhaustive completeness reference (independent of the planner) and compare");
      sub.add_option("--reference-time-limit", o->reference_time_limit, "Reference: time limit per instance [s]")
          ->capture_default_str()->check(jig::app::finite_above(0, 1e7));
      sub.add_option("--reference-max-vertices", o->reference_max_vertices,
                     "Reference: only instances with at most this many vertices (a + b)")
          ->capture_default_str()->check(CLI::Range(0, 1000000));
      sub.add_option("--reference-plans", o->reference_plans, "Reference: write the plans it finds into this folder (DATASET-FILE)");
      sub.add_option("--plans", o->plans,
                     "Write every plan into this folder (DATASET-FILE; a subfolder per ranker with several); "
                     "default a temporary folder, removed afterwards");
      sub.add_option("--recheck-time-limit", o->recheck_time_limit,
                     "Time limit of each separate `jig check` re-check process [s]; past it the plan counts as invalid")
          ->capture_default_str()->check(jig::app::finite_above(0, 1e7));
      sub.add_option("--generate", o->generate, "Generate instances into this folder instead of benchmarking");
      sub.add_option("--from", o->from, "--generate: outline sources: esicup, mpeg7, own, a folder or a file")
          ->delimiter(',')->capture_default_str();
      sub.add_option("--count", o->gen.count, "--generate: instances")->capture_default_str()->check(CLI::Range(1, 1000000));
      sub.add_option("--resample", o->gen.resample, "--generate: resample outlines to N vertices (0: simplify instead)")->capture_default_str()
          ->check(CLI::Range(0, 100000));
      sub.add_option("--simplify", o->gen.simplify_tolerance, "--generate: simplification tolerance [mm]")->capture_default_str()
          ->check(jig::app::finite_in(0, 1e3));
      sub.add_option("--min-size", o->gen.min_size, "--generate: smallest outline size [mm]")->capture_default_str()
          ->check(jig::app::finite_above(0, 1e5));
      sub.add_option("--max-size", o->gen.max_size, "--generate: largest outline size [mm]")->capture_default_str()
          ->check(jig::app::finite_above(0, 1e5));
      sub.add_option("--max-distractors", o->gen.max_distractors, "--generate: distractor objects, 0..N")->capture_default_str()
          ->check(CLI::Range(0, 100));
      sub.add_option("--overlap", o->gen.overlap, "--generate: goal.overlap of the scenes")->capture_default_str();
      sub.add_option("--cuts", o->cuts, "--generate: straight,stepped,peg")->delimiter(',')->capture_default_str();
      sub.add_option("--supports", o->supports, "--generate: wall,corner,post")->delimiter(',')->capture_default_str();
      sub.add_option("--shard", o->shard,
                     "K/N: plan only instances i with i mod N == K-1 (K in 1..N) and write their records (JSON Lines) to --json");
      CLI::App* m = sub.add_subcommand("merge", "Joins the shard files of `jig bench --shard K/N` into the table, JSON and plots of one run");
      m->add_option("SHARD", o->merge, "Shard files (--json of each `jig bench --shard K/N`), all N of them")->required();
      m->add_option("--json", o->json, "The merged run as `jig bench --json` writes it: to FILE, or stdout without one (or -)")
          ->expected(0, 1)->default_str("-");
      m->add_option("--plots", o->plots, "Write SVG plots into this folder");
      return [o, m]() {
        if (m->parsed()) return merge(*o);
        if (!o->generate.empty()) {
          o->gen.seed = o->seed;
          return generate(*o);
        }
        return bench(*o);
      };
    });
}  // namespace
#endif
