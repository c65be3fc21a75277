// Benchmark runner (run.hpp).
#include "jig/bench/run.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "jig/bench/recheck.hpp"
#include "jig/bench/shard.hpp"
#include "jig/core/assert.hpp"
#include "jig/core/plan.hpp"
#include "jig/geometry/check.hpp"
#include "jig/core/error.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/core/file_io.hpp"
#include "jig/draw/canvas.hpp"

namespace jig::bench {

namespace fs = std::filesystem;
using Json = nlohmann::json;

const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::solved: return "solved";
    case Outcome::infeasible: return "infeasible";
    case Outcome::invalid: return "invalid";
    case Outcome::timeout: return "timeout";
    case Outcome::error: return "error";
  }
  return "?";
}

Dataset open_dataset(const fs::path& path) {
  Dataset d;
  if (fs::is_directory(path)) {
    d.name = (path.filename().empty() ? path.parent_path() : path).filename().string();
    for (const auto& e : fs::directory_iterator(path)) {
      const fs::path p = e.path();
      if (!e.is_regular_file() || p.extension() != ".json") continue;
      if (p.filename() == "manifest.json" || p.filename() == "expected.json") continue;
      d.scenes.push_back(p);
    }
    std::sort(d.scenes.begin(), d.scenes.end());
    if (d.scenes.empty()) throw InputError(fmt::format("{}: no scene files (*.json) in the folder", path.string()));
    if (fs::exists(path / "expected.json")) {
      const Json j = Json::parse(read_file(path / "expected.json"), nullptr, false);
      if (!j.is_object() || !j.contains("solved") || !j["solved"].is_number_integer())
        throw InputError(fmt::format("{}: field 'solved' must be an integer", (path / "expected.json").string()));
      d.expected_solved = j["solved"].get<int>();
    }
  } else if (fs::is_regular_file(path)) {
    d.name = path.stem().string();
    d.scenes.push_back(path);
  } else {
    throw InputError(fmt::format("{}: no such dataset (a folder of scenes or a scene file)", path.string()));
  }
  return d;
}

namespace {
InstanceResult run_one(const std::string& dataset, const fs::path& file, const RunOptions& o) {
  const grasp::PlannerOptions& po = o.planner;
  InstanceResult r;
  r.dataset = dataset;
  r.file = file.filename().string();
  r.ranker = po.ranker;
  try {
    const Scene scene = read_scene(file);
    r.objects = static_cast<int>(scene.objects.size());
    for (const std::string& id : {scene.goal.a, scene.goal.b})
      if (const Body* b = scene.find(id)) r.vertices += static_cast<int>(b->polygon.size());
    const Plan plan = grasp::plan_assembly(scene, po);
    r.time_ms = plan.stats.time_ms;
    r.candidates = plan.stats.candidates;
    r.ranked = plan.stats.ranked;
    r.backtracks = plan.stats.backtracks;
    r.tried = plan.stats.tried;
    r.checker_rejections = plan.stats.checker_rejections;
    r.moves = static_cast<int>(plan.moves.size());
    if (!o.recheck_exe.empty()) {
      JIG_ASSERT(!o.plans_dir.empty(), "run_bench: recheck_exe needs plans_dir");
      const fs::path plan_file = o.plans_dir / (dataset + "-" + r.file);
      write_plan(plan_file, plan);
      if (plan.solved) {
        // The independent oracle: the written file, read by another process.
        const RecheckResult rc = recheck_plan_file(o.recheck_exe, file, plan_file, o.recheck_time_limit_s);
        r.recheck_ms = rc.time_ms;
        r.outcome = rc.valid ? Outcome::solved : Outcome::invalid;
        if (!rc.valid) r.reason = rc.message;
      }
    } else if (plan.solved) {
      const CheckReport report = check_plan(scene, plan);
      r.outcome = report.valid() ? Outcome::solved : Outcome::invalid;
      if (!report.valid()) r.reason = to_string(report.violations.front(), plan);
    }
    if (o.physics && plan.solved && r.outcome == Outcome::solved) {
      const PhysicsVerdict v = o.physics(file, scene, plan);
      r.physical = v.success ? 1 : 0;
      r.physics_failure = v.failure;
      r.physics_rate = v.success_rate;
      r.replay_ms = v.replay_ms;
    }
    if (!plan.solved) {
      r.reason = plan.reason.value_or("");
      r.outcome = r.reason == "time limit" ? Outcome::timeout : Outcome::infeasible;
    }
  } catch (const std::exception& e) {
    r.outcome = Outcome::error;
    r.reason = e.what();
  }
  return r;
}
}  // namespace

namespace {
// Runs f(i) for i in [0, n) on `jobs` threads, each into its own slot, so
// results do not depend on which thread runs which item; `done(k)` is called
// serialised after each item (k items finished).
template <class F, class D>
void parallel_for(std::size_t n, int jobs, F f, D done) {
  std::atomic<std::size_t> next{0};
  std::size_t finished = 0;
  std::mutex m;
  auto worker = [&] {
    for (std::size_t i; (i = next++) < n;) {
      f(i);
      const std::lock_guard<std::mutex> lock(m);
      done(++finished);
    }
  };
  const int threads_n = std::max(1, std::min<int>(jobs, static_cast<int>(std::max<std::size_t>(1, n))));
  std::vector<std::thread> threads;
  for (int t = 1; t < threads_n; ++t) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
}

std::vector<std::pair<std::string, fs::path>> work_list(const std::vector<Dataset>& datasets) {
  std::vector<std::pair<std::string, fs::path>> work;
  for (const Dataset& d : datasets)
    for (const fs::path& p : d.scenes) work.emplace_back(d.name, p);
  return work;
}
}  // namespace

std::vector<InstanceResult> run_bench(const std::vector<Dataset>& datasets, const RunOptions& o) {
  const auto work = work_list(datasets);
  std::vector<InstanceResult> results(work.size());
  parallel_for(
      work.size(), o.jobs, [&](std::size_t i) { results[i] = run_one(work[i].first, work[i].second, o); },
      [&](std::size_t k) {
        if (o.progress) o.progress(k, work.size());
      });
  return results;
}

std::vector<ReferenceRecord> run_reference(const std::vector<Dataset>& datasets, const ReferenceRunOptions& o) {
  const auto work = work_list(datasets);
  std::vector<ReferenceRecord> out(work.size());
  parallel_for(
      work.size(), o.jobs,
      [&](std::size_t i) {
        ReferenceRecord& r = out[i];
        r.dataset = work[i].first;
        r.file = work[i].second.filename().string();
        r.ran = true;
        try {
          const Scene scene = read_scene(work[i].second);
          for (const std::string& id : {scene.goal.a, scene.goal.b})
            if (const Body* b = scene.find(id)) r.vertices += static_cast<int>(b->polygon.size());
          if (r.vertices > o.max_vertices) {
            r.ran = false;
            return;
          }
          r.result = reference_solve(scene, o.reference);
        } catch (const std::exception& e) {
          r.error = e.what();
        }
      },
      [&](std::size_t k) {
        if (o.progress) o.progress(k, work.size());
      });
  return out;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, k == 0 ? 0 : k - 1)];
}

double loglog_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (!(x[i] > 0) || !(y[i] > 0)) continue;
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly, ++n;
  }
  const double den = n * sxx - sx * sx;
  if (n < 2 || den <= 1e-12 * std::max(1.0, n * sxx)) return 0;
  // Sizes within a factor 2 of each other tell nothing about the exponent.
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  if (*hi < 2 * *lo) return 0;
  return (n * sxy - sx * sy) / den;
}

Summary summarise(const std::string& name, const std::vector<InstanceResult>& results) {
  Summary s;
  s.name = name;
  std::vector<double> times, cands, xs, rechecks, replays, planned;
  double bt = 0, tried = 0, rate_sum = 0;
  int rated = 0;
  int n_solved = 0;
  for (const InstanceResult& r : results) {
    ++s.instances;
    switch (r.outcome) {
      case Outcome::solved: ++s.solved; break;
      case Outcome::infeasible: ++s.infeasible; break;
      case Outcome::invalid: ++s.invalid; break;
      case Outcome::timeout: ++s.timeouts; break;
      case Outcome::error: ++s.errors; break;
    }
    times.push_back(r.time_ms);
    cands.push_back(static_cast<double>(r.candidates));
    xs.push_back(r.vertices);
    bt += static_cast<double>(r.backtracks);
    s.checker_rejections += r.checker_rejections;
    if (r.recheck_ms > 0) rechecks.push_back(r.recheck_ms), s.recheck_total += r.recheck_ms;
    if (r.outcome == Outcome::solved) tried += static_cast<double>(r.tried), ++n_solved;
    if (r.physical >= 0) {
      ++s.replayed;
      s.physical += r.physical;
      replays.push_back(r.replay_ms);
      planned.push_back(r.time_ms);
      if (r.physics_rate >= 0) rate_sum += r.physics_rate, ++rated;
    }
  }
  s.physics_rate_mean = rated ? rate_sum / rated : -1;
  s.replay_median = percentile(replays, 0.5);
  s.planning_median_replayed = percentile(planned, 0.5);
  s.time_median = percentile(times, 0.5);
  s.time_p95 = percentile(times, 0.95);
  s.time_max = percentile(times, 1.0);
  s.candidates_median = percentile(cands, 0.5);
  s.backtracks_mean = results.empty() ? 0 : bt / static_cast<double>(results.size());
  s.tried_mean = n_solved ? tried / n_solved : 0;
  s.rechecked = static_cast<int>(rechecks.size());
  s.recheck_median = percentile(rechecks, 0.5);
  s.recheck_max = percentile(rechecks, 1.0);
  s.vertices_median = static_cast<int>(percentile(xs, 0.5));
  s.exponent = loglog_slope(xs, times);
  return s;
}

std::string format_table(const std::vector<Summary>& rows) {
  std::string out = fmt::format("{:<22} {:>6} {:>6} {:>6} {:>7} {:>6} {:>5} {:>9} {:>9} {:>9} {:>8} {:>8} {:>6} {:>6} {:>7} {:>9}\n",
                                "dataset", "inst", "solved", "infeas", "invalid", "tmout", "error", "med ms",
                                "p95 ms", "max ms", "cand med", "bt mean", "tried", "exp", "chk rej", "rchk med");
  for (const Summary& s : rows)
    out += fmt::format("{:<22} {:>6} {:>6} {:>6} {:>7} {:>6} {:>5} {:>9.1f} {:>9.1f} {:>9.1f} {:>8.0f} {:>8.2f} {:>6.2f} {:>6.2f} {:>7} {:>9.1f}\n",
                       s.name, s.instances, s.solved, s.infeasible, s.invalid, s.timeouts, s.errors, s.time_median,
                       s.time_p95, s.time_max, s.candidates_median, s.backtracks_mean, s.tried_mean, s.exponent,
                       s.checker_rejections, s.recheck_median);
  // jig bench --physics: physical success of the solved plans beside solved/invalid.
  if (std::any_of(rows.begin(), rows.end(), [](const Summary& s) { return s.replayed > 0; })) {
    out += fmt::format("{:<22} {:>8} {:>8} {:>7} {:>11} {:>11} {:>11}\n", "physics", "replayed", "assembled", "rate",
                       "noise rate", "replay med", "plan med");
    for (const Summary& s : rows)
      out += fmt::format("{:<22} {:>8} {:>8} {:>6.1f}% {:>10} {:>8.1f} ms {:>8.1f} ms\n", s.name, s.replayed, s.physical,
                         s.replayed ? 100.0 * s.physical / s.replayed : 0.0,
                         s.physics_rate_mean >= 0 ? fmt::format("{:.1f}%", 100 * s.physics_rate_mean) : std::string("-"),
                         s.replay_median, s.planning_median_replayed);
  }
  return out;
}

namespace {
Json summary_json(const Summary& s) {
  return {{"name", s.name},
          {"instances", s.instances},
          {"solved", s.solved},
          {"infeasible", s.infeasible},
          {"invalid", s.invalid},
          {"timeouts", s.timeouts},
          {"errors", s.errors},
          {"time_ms", {{"median", s.time_median}, {"p95", s.time_p95}, {"max", s.time_max}}},
          {"candidates_median", s.candidates_median},
          {"backtracks_mean", s.backtracks_mean},
          {"tried_mean", s.tried_mean},
          {"vertices_median", s.vertices_median},
          {"time_exponent", s.exponent},
          {"checker_rejections", s.checker_rejections},
          {"recheck", {{"instances", s.rechecked},
                       {"time_ms", {{"median", s.recheck_median}, {"max", s.recheck_max}, {"total", s.recheck_total}}}}},
          {"physics", {{"replayed", s.replayed},
                       {"assembled", s.physical},
                       {"success_rate", s.replayed ? Json(static_cast<double>(s.physical) / s.replayed) : Json(nullptr)},
                       {"noise_success_rate", s.physics_rate_mean >= 0 ? Json(s.physics_rate_mean) : Json(nullptr)},
                       {"replay_ms_median", s.replay_median},
                       {"planning_ms_median", s.planning_median_replayed}}}};
}
}  // namespace

std::string results_json(const std::vector<InstanceResult>& results, const std::vector<Summary>& per_dataset,
                         const Summary& overall) {
  Json summary = summary_json(overall);
  summary["datasets"] = Json::array();
  for (const Summary& s : per_dataset) summary["datasets"].push_back(summary_json(s));
  Json list = Json::array();
  for (const InstanceResult& r : results)
    list.push_back(record_json(r));
  // File names are bytes: one that is not UTF-8 is written with U+FFFD.
  return Json{{"summary", summary}, {"instances", list}}.dump(1, ' ', false, Json::error_handler_t::replace) + "\n";
}

// --- plots, drawn with jig::draw (no plotting library among the project's dependencies) ---

namespace {
// Pixel-space plotting on a draw::Canvas.
struct Svg {
  draw::Canvas canvas;
  Svg(double w, double h) : canvas(w, h) {}
  void line(double x1, double y1, double x2, double y2, const char* color, double width = 1) {
    canvas.line({x1, y1}, {x2, y2}, draw::Style{color, "none", width});
  }
  void text(double x, double y, const std::string& s, int size = 12, draw::Anchor anchor = draw::Anchor::middle) {
    canvas.text({x, y}, s, size, anchor);
  }
  void rect(double x, double y, double rw, double rh, const char* color) {
    canvas.rect({x, y}, rw, rh, draw::Style{"none", color});
  }
  void circle(double x, double y, double r, const char* color) {
    canvas.circle({x, y}, r, draw::Style{"none", color, 1.0, false, 0.6});
  }
};

// Horizontal bar chart: one bar per (label, value), value axis from 0 to max.
void bar_panel(Svg& svg, double x0, double y0, double pw, const std::string& title,
               const std::vector<std::pair<std::string, double>>& bars, const std::string& fmt_spec) {
  svg.text(x0 + pw / 2, y0, title, 13);
  double vmax = 0;
  for (const auto& b : bars) vmax = std::max(vmax, b.second);
  if (vmax <= 0) vmax = 1;
  const double label_w = 150, bar_h = 20;
  for (std::size_t i = 0; i < bars.size(); ++i) {
    const double y = y0 + 15 + static_cast<double>(i) * (bar_h + 6);
    svg.text(x0 + label_w - 6, y + 15, bars[i].first, 12, draw::Anchor::end);
    const double len = (pw - label_w - 60) * bars[i].second / vmax;
    svg.rect(x0 + label_w, y, std::max(1.0, len), bar_h, "#4a7ebb");
    svg.text(x0 + label_w + len + 4, y + 15, fmt::format(fmt::runtime(fmt_spec), bars[i].second), 11, draw::Anchor::start);
  }
}
}  // namespace

std::vector<fs::path> write_plots(const fs::path& dir, const std::vector<InstanceResult>& results,
                                  const std::vector<std::pair<std::string, std::vector<InstanceResult>>>& by_ranker) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(fmt::format("{}: cannot create folder: {}", dir.string(), ec.message()));
  std::vector<fs::path> written;
  {
    // Planning time vs contour size, log-log, with the least-squares line.
    Svg svg(640, 480);
    const double L = 70, R = 610, T = 40, B = 420;
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    std::vector<double> xs, ys;
    for (const InstanceResult& r : results)
      if (r.vertices > 0 && r.time_ms > 0) {
        xs.push_back(r.vertices), ys.push_back(r.time_ms);
        xmin = std::min(xmin, std::log10(r.vertices)), xmax = std::max(xmax, std::log10(r.vertices));
        ymin = std::min(ymin, std::log10(r.time_ms)), ymax = std::max(ymax, std::log10(r.time_ms));
      }
    if (xs.empty()) xmin = 0, xmax = 1, ymin = 0, ymax = 1;
    xmin = std::floor(xmin), xmax = std::max(xmin + 1, std::ceil(xmax)), ymin = std::floor(ymin),
    ymax = std::max(ymin + 1, std::ceil(ymax));
    auto px = [&](double lx) { return L + (R - L) * (lx - xmin) / (xmax - xmin); };
    auto py = [&](double ly) { return B - (B - T) * (ly - ymin) / (ymax - ymin); };
    svg.line(L, B, R, B, "#000000"), svg.line(L, B, L, T, "#000000");
    for (double e = xmin; e <= xmax; ++e) svg.line(px(e), B, px(e), B + 5, "#000000"), svg.text(px(e), B + 20, fmt::format("1e{:.0f}", e));
    for (double e = ymin; e <= ymax; ++e)
      svg.line(L - 5, py(e), L, py(e), "#000000"), svg.text(L - 8, py(e) + 4, fmt::format("1e{:.0f}", e), 12, draw::Anchor::end);
    for (const InstanceResult& r : results)
      if (r.vertices > 0 && r.time_ms > 0)
        svg.circle(px(std::log10(r.vertices)), py(std::log10(r.time_ms)), 2.5,
                   r.outcome == Outcome::solved ? "#2a8a2a" : r.outcome == Outcome::invalid ? "#ff0000" : "#999999");
    const double k = loglog_slope(xs, ys);
    if (k != 0) {
      double mx = 0, my = 0;
      for (std::size_t i = 0; i < xs.size(); ++i) mx += std::log10(xs[i]), my += std::log10(ys[i]);
      mx /= static_cast<double>(xs.size()), my /= static_cast<double>(xs.size());
      svg.line(px(xmin), py(my + k * (xmin - mx)), px(xmax), py(my + k * (xmax - mx)), "#c04020", 1.5);
    }
    svg.text(320, 22, fmt::format("planning time vs vertices of a + b ({} instances), fitted exponent {:.2f}", xs.size(), k), 14);
    svg.text(340, 465, "vertices (a + b), log scale");
    svg.text(20, 230, "ms", 12);
    svg.text(560, 60, "green: solved, grey: not", 11, draw::Anchor::end);
    draw::write_svg(dir / "time_vs_vertices.svg", svg.canvas);
    written.push_back(dir / "time_vs_vertices.svg");
  }
  {
    // Solve rate per dataset.
    std::map<std::string, std::pair<int, int>> per;  // solved, instances
    std::vector<std::string> order;
    for (const InstanceResult& r : results) {
      if (!per.count(r.dataset)) order.push_back(r.dataset);
      per[r.dataset].first += r.outcome == Outcome::solved;
      per[r.dataset].second += 1;
    }
    std::vector<std::pair<std::string, double>> bars;
    for (const std::string& d : order)
      bars.emplace_back(fmt::format("{} ({}/{})", d, per[d].first, per[d].second),
                        100.0 * per[d].first / std::max(1, per[d].second));
    Svg svg(640, 60 + 26.0 * static_cast<double>(bars.size()));
    bar_panel(svg, 10, 25, 620, "solve rate per dataset [%]", bars, "{:.1f}%");
    draw::write_svg(dir / "solve_rate.svg", svg.canvas);
    written.push_back(dir / "solve_rate.svg");
  }
  if (std::any_of(results.begin(), results.end(), [](const InstanceResult& r) { return r.physical >= 0; })) {
    // jig bench --physics: physical success of the solved plans per dataset and ranker.
    std::vector<std::pair<std::string, double>> bars;
    for (const auto& [ranker, rs] : by_ranker) {
      std::map<std::string, std::pair<int, int>> per;  // assembled, replayed
      std::vector<std::string> order;
      for (const InstanceResult& r : rs) {
        if (r.physical < 0) continue;
        if (!per.count(r.dataset)) order.push_back(r.dataset);
        per[r.dataset].first += r.physical;
        per[r.dataset].second += 1;
      }
      for (const std::string& d : order)
        bars.emplace_back(fmt::format("{} {} ({}/{})", d, ranker, per[d].first, per[d].second),
                          100.0 * per[d].first / std::max(1, per[d].second));
    }
    Svg svg(640, 60 + 26.0 * static_cast<double>(bars.size()));
    bar_panel(svg, 10, 25, 620, "physical success of solved plans [%]", bars, "{:.1f}%");
    draw::write_svg(dir / "physical_success.svg", svg.canvas);
    written.push_back(dir / "physical_success.svg");
  }
  if (by_ranker.size() > 1) {
    // Ranker comparison on the instances every ranker solved: ranked grasps tried
    // before success (the successful one included), and planning time.
    std::vector<std::pair<std::string, double>> solved, tried, time;
    const std::size_t n = by_ranker.front().second.size();
    std::vector<bool> common(n, true);
    for (const auto& [name, rs] : by_ranker)
      for (std::size_t i = 0; i < n && i < rs.size(); ++i) common[i] = common[i] && rs[i].outcome == Outcome::solved;
    const auto n_common = std::count(common.begin(), common.end(), true);
    for (const auto& [spec, rs] : by_ranker) {
      const std::string name = spec.substr(0, spec.find(':'));  // "svm:MODEL" -> "svm"
      int s = 0;
      double bt = 0;
      std::vector<double> t;
      for (std::size_t i = 0; i < rs.size(); ++i) {
        s += rs[i].outcome == Outcome::solved;
        if (i < n && common[i]) bt += static_cast<double>(rs[i].tried), t.push_back(rs[i].time_ms);
      }
      solved.emplace_back(name, s);
      tried.emplace_back(name, n_common ? bt / static_cast<double>(n_common) : 0);
      time.emplace_back(name, percentile(t, 0.5));
    }
    const double ph = 40 + 26.0 * static_cast<double>(by_ranker.size());
    Svg svg(640, 20 + 3 * ph);
    bar_panel(svg, 10, 25, 620, fmt::format("instances solved (of {})", n), solved, "{:.0f}");
    bar_panel(svg, 10, 25 + ph, 620, fmt::format("mean grasps tried until success ({} solved by all)", n_common), tried,
              "{:.2f}");
    bar_panel(svg, 10, 25 + 2 * ph, 620, "median planning time on those [ms]", time, "{:.1f}");
    draw::write_svg(dir / "rankers.svg", svg.canvas);
    written.push_back(dir / "rankers.svg");
  }
  return written;
}

}  // namespace jig::bench
