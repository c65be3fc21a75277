// jig_pair_bench: how well `jig pair` finds the mating pair and its pose.
// Instances as `jig bench --generate` makes them (an ESICUP or MPEG-7 outline
// cut in two: straight, stepped or peg; true T_rel known by construction),
// with 2-6 distractors from the same dataset (whole outlines and single cut
// parts of other outlines, scaled and simplified the same way) at random
// poses, the objects shuffled and renamed obj1..objN, the goal removed. For each:
// the proposals (top-1 / top-3 correct pair, T_rel within 0.5 mm and 1 degree),
// the time, and planning from the proposed goal against the true goal.
//
//   jig_pair_bench [--per-cell N] [--seed S] [--out DIR] [--no-plan] [--time-limit S] [--scenes DIR]
//
// writes DIR/pairing.json (every instance and the summary), DIR/pairing.txt (the
// tables) and DIR/failures/*.{svg,png,json} (failure cases drawn, and their scenes with the
// true goal). Progress on stderr.
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>

#include "jig/bench/generate.hpp"
#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"
#include "jig/corpus/cut.hpp"
#include "jig/corpus/outlines.hpp"
#include "jig/draw/canvas.hpp"
#include "jig/draw/png.hpp"
#include "jig/geometry/check.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/geometry/simplify.hpp"
#include "jig/grasp/planner.hpp"
#include "jig/pair/figure.hpp"
#include "jig/pair/pair.hpp"

namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using namespace jig;

constexpr double kPi = std::numbers::pi;
constexpr double kPoseTolerance = 0.5;                 // [mm] largest vertex displacement of b
constexpr double kAngleTolerance = kPi / 180.0;        // [rad] 1 degree
constexpr double kRegion[4] = {20, 20, 460, 380};      // [mm] where distractors go (x0, y0, x1, y1)
constexpr double kGap = 8.0;                           // [mm] between bounding circles

double u01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
double uniform(std::mt19937_64& rng, double lo, double hi) { return lo + (hi - lo) * u01(rng); }

Vec2d centroid(const std::vector<Vec2d>& r) {
  double a = 0, cx = 0, cy = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const Vec2d p = r[i], q = r[(i + 1) % r.size()];
    const double w = p.cross(q);
    a += w, cx += (p.x + q.x) * w, cy += (p.y + q.y) * w;
  }
  return {cx / (3 * a), cy / (3 * a)};
}
double radius_about(const std::vector<Vec2d>& r, Vec2d c) {
  double m = 0;
  for (Vec2d p : r) m = std::max(m, (p - c).norm());
  return m;
}
std::vector<Vec2d> apply(const Pose2d& X, const std::vector<Vec2d>& r) {
  std::vector<Vec2d> out;
  for (Vec2d p : r) out.push_back(X.apply(p));
  return out;
}

// An outline scaled to [40, 70] mm (longer side) about its box centre and simplified by 0.3 mm, as the generator does.
std::optional<std::vector<Vec2d>> scaled_outline(const Outline& o, std::mt19937_64& rng) {
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (Vec2d p : o.points) xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x), ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
  const double longer = std::max(xmax - xmin, ymax - ymin);
  if (!(longer > 0) || o.points.size() < 3) return std::nullopt;
  const double scale = uniform(rng, 40, 70) / longer;
  std::vector<Vec2d> ring;
  for (Vec2d p : o.points) ring.push_back((p - Vec2d{(xmin + xmax) / 2, (ymin + ymax) / 2}) * scale);
  try {
    ring = simplify_polygon(ring, 0.3);
    return exact_simple_ring(ring, "distractor");
  } catch (const InputError&) {
    return std::nullopt;
  }
}

struct Case {
  std::string name, source, cut, outline;
  int distractors = 0, objects = 0, vertices = 0;
  std::string true_a, true_b;  // renamed ids
  Scene scene;                 // with the true goal
};

// A generated instance with its distractors replaced by ones from the same dataset.
std::optional<Case> make_case(const std::vector<Outline>& outlines, const std::string& source, CutKind cut,
                              std::mt19937_64& rng) {
  bench::GenerateOptions g;
  g.max_distractors = 0;
  g.overlap = false;
  g.cuts = {cut};
  const Outline& pick = outlines[rng() % outlines.size()];
  auto inst = bench::make_instance(pick, rng, g);
  if (!inst) return std::nullopt;
  Scene s = inst->scene;
  std::vector<Body> bodies = s.objects;  // a, b
  std::vector<std::pair<Vec2d, double>> circles;
  for (const Body& b : bodies) {
    const Vec2d c = centroid(b.polygon);
    circles.push_back({c, radius_about(b.polygon, c)});
  }
  const int n_distract = 2 + static_cast<int>(rng() % 5);
  const std::vector<Vec2d>& support = s.fixed.front().polygon;
  const Vec2d sup_c = centroid(support);
  const double sup_r = radius_about(support, sup_c);
  for (int d = 0; d < n_distract; ++d) {
    std::optional<std::vector<Vec2d>> shape;
    for (int t = 0; t < 50 && !shape; ++t) {
      const Outline& o = outlines[rng() % outlines.size()];
      if (o.name == pick.name) continue;
      shape = scaled_outline(o, rng);
      if (shape && (rng() % 2) == 0) {  // a single cut part of another outline
        CutOptions co;
        co.kind = cut;
        co.point = centroid(*shape);
        co.angle = uniform(rng, 0, kPi);
        co.step = uniform(rng, 4, 10);
        co.peg_width = uniform(rng, 4, 9);
        co.peg_length = uniform(rng, 5, 12);
        co.min_area_fraction = 0.2;
        try {
          auto parts = cut_outline(*shape, co);
          if (!parts) shape.reset();
          else shape = (rng() % 2) ? parts->first : parts->second;
        } catch (const InputError&) {
          shape.reset();
        }
      }
    }
    if (!shape) return std::nullopt;
    const Vec2d c = centroid(*shape);
    const double r = radius_about(*shape, c);
    bool placed = false;
    for (int t = 0; t < 400 && !placed; ++t) {
      const Vec2d k{uniform(rng, kRegion[0] + r, kRegion[2] - r), uniform(rng, kRegion[1] + r, kRegion[3] - r)};
      // Clear of the support: the wall and corner occupy y < 10 (and x < 10); keep the post's circle.
      if (k.y - r < 10 + kGap || (inst->support == bench::SupportKind::corner && k.x - r < 10 + kGap)) continue;
      if (inst->support == bench::SupportKind::post && (k - sup_c).norm() < r + sup_r + kGap) continue;
      if (std::any_of(circles.begin(), circles.end(), [&](const auto& q) { return (q.first - k).norm() < q.second + r + kGap; }))
        continue;
      const double th = uniform(rng, -kPi, kPi);
      const Vec2d rc = Pose2d{0, 0, th}.apply(c);
      bodies.push_back({"", apply({k.x - rc.x, k.y - rc.y, th}, *shape)});
      circles.push_back({k, r});
      placed = true;
    }
    if (!placed) return std::nullopt;
  }
  // Shuffle and rename.
  std::vector<std::size_t> order(bodies.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng() % i]);
  Case c;
  s.objects.clear();
  for (std::size_t k = 0; k < order.size(); ++k) {
    Body b = bodies[order[k]];
    b.id = fmt::format("obj{}", k + 1);
    if (order[k] == 0) c.true_a = b.id;
    if (order[k] == 1) c.true_b = b.id;
    s.objects.push_back(std::move(b));
  }
  s.goal.a = c.true_a;
  s.goal.b = c.true_b;
  try {
    c.scene = parse_scene(scene_to_json(s), "pairing case");
  } catch (const InputError&) {
    return std::nullopt;
  }
  c.source = source;
  c.cut = to_string(cut);
  c.outline = inst->outline;
  c.distractors = n_distract;
  c.objects = static_cast<int>(c.scene.objects.size());
  for (const Body& b : c.scene.objects) c.vertices += static_cast<int>(b.polygon.size());
  return c;
}

// Pose error of a proposal against the truth: the largest displacement [mm] of the true
// b's vertices and the angle [rad]; nullopt when the proposal names another pair.
std::optional<std::pair<double, double>> pose_error(const Case& c, const pair::Proposal& p) {
  Pose2d rel;
  if (p.a == c.true_a && p.b == c.true_b) rel = p.relative;
  else if (p.a == c.true_b && p.b == c.true_a) rel = p.relative.inverse();
  else return std::nullopt;
  const Pose2d truth = *c.scene.goal.relative;
  double d = 0;
  for (Vec2d v : c.scene.find(c.true_b)->polygon) d = std::max(d, (rel.apply(v) - truth.apply(v)).norm());
  double a = std::fmod(std::abs(rel.theta - truth.theta), 2 * kPi);
  a = std::min(a, 2 * kPi - a);
  return std::make_pair(d, a);
}

bool planned_valid(const Scene& s, double time_limit, double* ms) {
  grasp::PlannerOptions po;
  po.time_limit_s = time_limit;
  const auto t0 = std::chrono::steady_clock::now();
  const Plan plan = grasp::plan_assembly(s, po);
  *ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return plan.solved && check_plan(s, plan).valid();
}

}  // namespace

int main(int argc, char** argv) {
  int per_cell = 50;
  std::uint64_t seed = 1;
  fs::path out = "bench/pair/results";
  bool plan = true;
  double time_limit = 20;
  fs::path scenes;  // --scenes DIR: every case's scene (true goal) written there
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw InputError(a + ": needs a value");
      return argv[++i];
    };
    if (a == "--per-cell") per_cell = std::stoi(next());
    else if (a == "--seed") seed = std::stoull(next());
    else if (a == "--out") out = next();
    else if (a == "--no-plan") plan = false;
    else if (a == "--time-limit") time_limit = std::stod(next());
    else if (a == "--scenes") scenes = next();
    else {
      fmt::print(stderr, "usage: jig_pair_bench [--per-cell N] [--seed S] [--out DIR] [--no-plan] [--time-limit S] [--scenes DIR]\n");
      return 2;
    }
  }
  try {
    const fs::path shared = shared_datasets_dir(JIG_SHARED_DATASETS);
    fs::create_directories(out / "failures");
    if (!scenes.empty()) fs::create_directories(scenes);
    json records = json::array();
    std::map<std::string, std::array<int, 7>> cells;  // key -> n, top1 pair, top1 pose, top3 pose, plan true, plan proposed (correct), plan proposed (any)
    int drawn = 0, total = 0;
    const auto run_start = std::chrono::steady_clock::now();
    for (const std::string& source : {std::string("esicup"), std::string("mpeg7")}) {
      const std::vector<Outline> outlines = bench::load_outlines(source, shared, JIG_DATASETS);
      for (CutKind cut : {CutKind::straight, CutKind::stepped, CutKind::peg}) {
        std::mt19937_64 rng(seed * 1000003 + std::hash<std::string>{}(source) % 1000 * 7 + static_cast<int>(cut));
        for (int k = 0; k < per_cell;) {
          auto c = make_case(outlines, source, cut, rng);
          if (!c) continue;
          c->name = fmt::format("{}-{}-{:03d}", source, to_string(cut), k);
          ++k, ++total;
          if (!scenes.empty()) write_scene(scenes / (c->name + ".json"), c->scene);
          pair::PairOptions po;
          po.top = 3;
          const pair::PairResult r = pair::propose(c->scene.objects, po);  // the goal is not looked at
          json rec{{"name", c->name}, {"source", source}, {"cut", c->cut}, {"outline", c->outline},
                   {"objects", c->objects}, {"vertices", c->vertices}, {"distractors", c->distractors},
                   {"time_ms", r.stats.time_ms}, {"hypotheses", r.stats.hypotheses}};
          bool top1_pair = false, top1_pose = false, top3_pose = false;
          for (std::size_t i = 0; i < r.proposals.size(); ++i) {
            const auto e = pose_error(*c, r.proposals[i]);
            const bool ok = e && e->first <= kPoseTolerance && e->second <= kAngleTolerance;
            if (i == 0) {
              top1_pair = e.has_value(), top1_pose = ok;
              if (e) rec["top1_error_mm"] = e->first, rec["top1_error_deg"] = e->second * 180 / kPi;
              rec["top1"] = {{"a", r.proposals[0].a}, {"b", r.proposals[0].b}, {"kind", to_string(r.proposals[0].kind)},
                             {"score", r.proposals[0].score}};
            }
            top3_pose = top3_pose || ok;
          }
          rec["top1_pair"] = top1_pair, rec["top1_pose"] = top1_pose, rec["top3_pose"] = top3_pose;
          bool plan_true = false, plan_prop = false, plan_prop_correct = false;
          if (plan) {
            double ms_true = 0, ms_prop = 0;
            plan_true = planned_valid(c->scene, time_limit, &ms_true);
            rec["plan_true"] = plan_true, rec["plan_true_ms"] = ms_true;
            if (!r.proposals.empty()) {
              const Scene proposed = pair::with_goal(c->scene, r.proposals[0]);
              plan_prop = planned_valid(proposed, time_limit, &ms_prop);
              plan_prop_correct = plan_prop && top1_pose;
            }
            rec["plan_proposed"] = plan_prop, rec["plan_proposed_ms"] = ms_prop;
            rec["plan_proposed_correct"] = plan_prop_correct;
          }
          for (const std::string& key : {source + " " + c->cut, std::string("all")}) {
            auto& cell = cells[key];
            cell[0] += 1, cell[1] += top1_pair, cell[2] += top1_pose, cell[3] += top3_pose, cell[4] += plan_true,
                cell[5] += plan_prop_correct, cell[6] += plan_prop;
          }
          if (!top1_pose && drawn < 24) {
            const std::string title = fmt::format("{}: truth a={} b={}", c->name, c->true_a, c->true_b);
            const draw::Canvas fig = pair::pair_figure(c->scene.objects, r.proposals, title, 3);
            draw::write_svg(out / "failures" / (c->name + ".svg"), fig);
            draw::write_png(out / "failures" / (c->name + ".png"), fig);
            write_scene(out / "failures" / (c->name + ".json"), c->scene);  // with the true goal: `jig pair` it again
            ++drawn;
          }
          records.push_back(std::move(rec));
          const auto& all = cells["all"];
          fmt::print(stderr, "\r{:4d} instances: top-1 pose {:.1f}%, top-3 {:.1f}% ({:.0f} s)", total,
                     100.0 * all[2] / all[0], 100.0 * all[3] / all[0],
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count());
        }
      }
    }
    fmt::print(stderr, "\n");
    // Summary tables.
    std::string txt = fmt::format("jig_pair_bench --per-cell {} --seed {}{}\n\n", per_cell, seed, plan ? "" : " --no-plan");
    txt += fmt::format("{:<18} {:>5} {:>10} {:>11} {:>11}", "set", "n", "top-1 pair", "top-1 pose", "top-3 pose");
    txt += plan ? fmt::format(" {:>12} {:>20} {:>16}\n", "plan (true)", "plan (prop., right)", "plan (prop., any)") : "\n";
    json summary = json::object();
    for (const auto& [key, c] : cells) {
      auto pct = [&](int v) { return 100.0 * v / std::max(1, c[0]); };
      txt += fmt::format("{:<18} {:>5} {:>9.1f}% {:>10.1f}% {:>10.1f}%", key, c[0], pct(c[1]), pct(c[2]), pct(c[3]));
      txt += plan ? fmt::format(" {:>11.1f}% {:>19.1f}% {:>15.1f}%\n", pct(c[4]), pct(c[5]), pct(c[6])) : "\n";
      summary[key] = {{"n", c[0]}, {"top1_pair", pct(c[1])}, {"top1_pose", pct(c[2])}, {"top3_pose", pct(c[3])}};
      if (plan)
        summary[key]["plan_true_goal"] = pct(c[4]), summary[key]["plan_proposed_goal_correct"] = pct(c[5]),
        summary[key]["plan_proposed_goal_any"] = pct(c[6]);
    }
    // Time against objects and vertices.
    std::map<int, std::vector<double>> by_objects, by_vertices;
    for (const auto& r : records) {
      by_objects[r["objects"].get<int>()].push_back(r["time_ms"].get<double>());
      by_vertices[r["vertices"].get<int>() / 100 * 100].push_back(r["time_ms"].get<double>());
    }
    auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v.empty() ? 0.0 : v[v.size() / 2];
    };
    json timing{{"by_objects", json::object()}, {"by_vertices", json::object()}};
    txt += "\npairing time (median ms) by objects:";
    for (auto& [k, v] : by_objects) txt += fmt::format(" {}: {:.1f} (n={})", k, median(v), v.size()), timing["by_objects"][std::to_string(k)] = median(v);
    txt += "\npairing time (median ms) by vertices (bins of 100):";
    for (auto& [k, v] : by_vertices) txt += fmt::format(" {}-{}: {:.1f} (n={})", k, k + 99, median(v), v.size()), timing["by_vertices"][std::to_string(k)] = median(v);
    txt += "\n";
    const json doc{{"format", "jig-pair-bench/1"},
                   {"command", fmt::format("jig_pair_bench --per-cell {} --seed {}{}", per_cell, seed, plan ? "" : " --no-plan")},
                   {"pose_tolerance_mm", kPoseTolerance},
                   {"angle_tolerance_deg", 1.0},
                   {"summary", summary},
                   {"timing", timing},
                   {"instances", records}};
    write_file_atomic(out / "pairing.json", doc.dump(1) + "\n");
    write_file_atomic(out / "pairing.txt", txt);
    fmt::print("{}", txt);
    return 0;
  } catch (const InputError& e) {
    fmt::print(stderr, "jig_pair_bench: {}\n", e.what());
    return 2;
  }
}
