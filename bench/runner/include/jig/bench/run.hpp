#pragma once
// Benchmark runner: plans every instance of one or more datasets, checks every
// solved plan with the independent checker, and summarises. With
// RunOptions::recheck_exe (what `jig bench` sets) each plan is written to a file
// and that file is re-checked by a separate `jig check` process (recheck.hpp);
// without it, check_plan runs on the in-memory plan.
// Results depend only on the instances and options, not on `jobs` (except
// time_ms and, near the time limit, which instances time out).
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "jig/bench/reference.hpp"
#include "jig/grasp/planner.hpp"

namespace jig::bench {

enum class Outcome { solved, infeasible, invalid, timeout, error };
const char* to_string(Outcome o);

struct InstanceResult {
  std::string dataset;   // folder name
  std::string file;      // scene file name
  std::string ranker;
  int vertices = 0;      // vertices of a + b
  int objects = 0;       // movable objects
  Outcome outcome = Outcome::error;
  std::string reason;    // infeasible reason, first violation, or error message
  int moves = 0;
  double time_ms = 0;
  long long candidates = 0, ranked = 0, backtracks = 0;
  long long tried = 0;   // ranked grasps tried (the successful one included)
  long long checker_rejections = 0;  // plans the planner built and its final check_plan rejected
  double recheck_ms = 0;  // [ms] wall time of the separate `jig check` process (0: none ran)
  // With RunOptions::physics (jig bench --physics), solved plans only:
  int physical = -1;            // 1 the replay ends assembled, 0 a physical failure, -1 not replayed
  std::string physics_failure;  // its key ("slipped_in_fingers", ...), empty on success
  double physics_rate = -1;     // success rate of the noisy replays (-1: none)
  double replay_ms = 0;         // [ms] the unperturbed replay
};

// What a physics replay says of one plan (filled by the caller's RunOptions::physics).
struct PhysicsVerdict {
  bool success = false;
  std::string failure;       // key of the failure, empty on success
  double success_rate = -1;  // over noisy trials, -1 when none ran
  double replay_ms = 0;      // [ms]
};

struct Dataset {
  std::string name;
  std::vector<std::filesystem::path> scenes;  // sorted
  int expected_solved = -1;                    // from <dir>/expected.json {"solved": N}, -1 if none
};

// A folder (every *.json but manifest.json / expected.json, sorted) or one scene
// file. Throws InputError naming the path when missing or empty.
Dataset open_dataset(const std::filesystem::path& path);

struct RunOptions {
  grasp::PlannerOptions planner;  // ranker, seed, time limit, ...
  int jobs = 1;                   // worker threads
  // Re-check each solved plan from its written file with `recheck_exe check
  // SCENE PLAN` in a separate process (a non-zero exit: invalid, with the
  // checker's message). Empty: check_plan on the in-memory plan.
  std::filesystem::path recheck_exe;
  std::filesystem::path plans_dir;   // where plans are written as DATASET-FILE; required with recheck_exe
  double recheck_time_limit_s = 60;  // [s] per re-check process; past it the child is killed (invalid)
  // Called after each finished instance (from worker threads, serialised): done, total.
  std::function<void(std::size_t, std::size_t)> progress;
  // Optional: replays each solved (and checked) plan of the scene in that file;
  // called from worker threads.
  std::function<PhysicsVerdict(const std::filesystem::path&, const Scene&, const Plan&)> physics;
};

// Plans and checks every scene of every dataset; results in dataset, file order.
std::vector<InstanceResult> run_bench(const std::vector<Dataset>& datasets, const RunOptions& options);

struct Summary {
  std::string name;  // dataset name or "all"
  int instances = 0, solved = 0, infeasible = 0, invalid = 0, timeouts = 0, errors = 0;
  double time_median = 0, time_p95 = 0, time_max = 0;  // [ms] over all instances
  double candidates_median = 0, backtracks_mean = 0;
  double tried_mean = 0;  // mean grasps tried over solved instances
  long long checker_rejections = 0;  // sum over the instances
  int rechecked = 0;                 // instances re-checked by a separate process
  double recheck_median = 0, recheck_max = 0, recheck_total = 0;  // [ms] over those
  int vertices_median = 0;
  double exponent = 0;  // least-squares slope of log(time) vs log(vertices), 0 if undefined
  int replayed = 0, physical = 0;     // solved plans replayed, and those that ended assembled
  double physics_rate_mean = -1;      // mean noisy success rate over the replayed (-1: none)
  double replay_median = 0;           // [ms] median unperturbed replay
  double planning_median_replayed = 0;  // [ms] median planning time of the same instances
};

// The completeness reference (reference.hpp) over datasets, for instances of at
// most `max_vertices` vertices (a + b): the others are listed with ran = false.
struct ReferenceRunOptions {
  ReferenceOptions reference;
  int max_vertices = 200;
  int jobs = 1;
  std::function<void(std::size_t, std::size_t)> progress;
};
struct ReferenceRecord {
  std::string dataset, file;
  int vertices = 0;
  bool ran = false;
  ReferenceResult result;
  std::string error;  // a scene the reference could not take
};
std::vector<ReferenceRecord> run_reference(const std::vector<Dataset>& datasets, const ReferenceRunOptions& options);

Summary summarise(const std::string& name, const std::vector<InstanceResult>& results);
// Nearest-rank percentile (q in [0, 1]) of `v` (copied); 0 for an empty vector.
double percentile(std::vector<double> v, double q);
// Least-squares slope of log(y) against log(x) over pairs with x, y > 0 (0 if < 2 distinct x
// or the largest x is less than twice the smallest).
double loglog_slope(const std::vector<double>& x, const std::vector<double>& y);

// The table (one row per summary), for stderr.
std::string format_table(const std::vector<Summary>& rows);
// {"summary": {...cli.md fields..., "datasets": [...]}, "instances": [...]}.
std::string results_json(const std::vector<InstanceResult>& results, const std::vector<Summary>& per_dataset,
                         const Summary& overall);

// SVG plots into `dir`: time_vs_vertices.svg (log-log, fitted slope), solve_rate.svg
// (per dataset), and, when `by_ranker` has more than one entry, rankers.svg
// (backtracks and time before success per ranker). Returns the files written.
std::vector<std::filesystem::path> write_plots(
    const std::filesystem::path& dir, const std::vector<InstanceResult>& results,
    const std::vector<std::pair<std::string, std::vector<InstanceResult>>>& by_ranker);

}  // namespace jig::bench
