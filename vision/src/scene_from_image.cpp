#include "jig/vision/scene_from_image.hpp"

#include <fmt/core.h>

#include <cmath>

#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"
#include "jig/core/json_fields.hpp"
#include "jig/geometry/scene_io.hpp"

#include "inside.hpp"

namespace jig::vision {
namespace {

constexpr double kPickTolerancePx = 3.0;  // a click this close outside a contour still picks it

using detail::inside;

double dist_to(const std::vector<Vec2d>& poly, Vec2d p) {
  double best = 1e300;
  for (std::size_t i = 0, n = poly.size(); i < n; ++i) {
    const Vec2d a = poly[i], ab = poly[(i + 1) % n] - a;
    const double l2 = ab.dot(ab);
    const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, (p - (a + ab * t)).norm());
  }
  return best;
}

}  // namespace

GoalSpec parse_goal(const std::string& text, const std::string& source, std::vector<std::string>* warnings) {
  const json::Json doc = json::parse(text, source);
  const json::Field root(doc, source);
  root.require_object();
  GoalSpec g;
  if (root.has("units")) {
    const std::string u = root["units"].string();
    if (u != "px" && u != "mm") root["units"].fail(fmt::format("expected \"px\" or \"mm\", got \"{}\"", u));
    g.units_mm = u == "mm";
  }
  if (root.has("support")) g.support = root["support"].vec2();
  g.a = root["a"].vec2();
  g.b = root["b"].vec2();
  const json::Field pp = root["point_pairs"];
  if (pp.array_size() != 2) pp.fail("expected two point pairs [[a-point, b-point], [a-point, b-point]]");
  for (std::size_t i = 0; i < 2; ++i) {
    const json::Field pair = pp[i];
    if (pair.array_size() != 2) pair.fail("expected [a-point, b-point]");
    g.point_pairs[i] = {pair[std::size_t{0}].vec2(), pair[std::size_t{1}].vec2()};
  }
  if (root.has("overlap")) g.overlap = root["overlap"].boolean();
  if (root.has("gripper")) {
    const json::Field gr = root["gripper"];
    Gripper grip;
    if (gr.has("max_opening")) grip.max_opening = gr["max_opening"].positive_number();
    if (gr.has("min_opening")) grip.min_opening = gr["min_opening"].nonnegative_number();
    if (gr.has("finger_radius")) grip.finger_radius = gr["finger_radius"].nonnegative_number();
    if (gr.has("friction")) grip.friction = gr["friction"].nonnegative_number();
    g.gripper = grip;
  }
  if (root.has("workspace")) {
    const json::Field w = root["workspace"];
    g.workspace = Workspace{w["center"].vec2(), w["min_radius"].nonnegative_number(), w["max_radius"].positive_number()};
  }
  if (root.has("clearance")) g.clearance = root["clearance"].nonnegative_number();
  if (root.has("support_friction")) g.support_friction = root["support_friction"].nonnegative_number();
  if (warnings)
    root.warn_unknown({"units", "support", "a", "b", "point_pairs", "overlap", "gripper", "workspace", "clearance",
                       "support_friction"},
                      *warnings);
  return g;
}

std::string goal_to_json(const GoalSpec& g) {
  json::Json j;
  j["units"] = g.units_mm ? "mm" : "px";
  if (g.support) j["support"] = json::to_json(*g.support);
  j["a"] = json::to_json(g.a);
  j["b"] = json::to_json(g.b);
  j["point_pairs"] = {{json::to_json(g.point_pairs[0][0]), json::to_json(g.point_pairs[0][1])},
                      {json::to_json(g.point_pairs[1][0]), json::to_json(g.point_pairs[1][1])}};
  j["overlap"] = g.overlap;
  if (g.clearance) j["clearance"] = *g.clearance;
  if (g.support_friction) j["support_friction"] = *g.support_friction;
  if (g.gripper)
    j["gripper"] = {{"max_opening", g.gripper->max_opening}, {"min_opening", g.gripper->min_opening},
                    {"finger_radius", g.gripper->finger_radius}, {"friction", g.gripper->friction}};
  if (g.workspace)
    j["workspace"] = {{"center", json::to_json(g.workspace->center)}, {"min_radius", g.workspace->min_radius},
                      {"max_radius", g.workspace->max_radius}};
  return j.dump(2) + "\n";
}

GoalSpec read_goal(const std::filesystem::path& path, std::vector<std::string>* warnings) {
  return parse_goal(read_file(path), path.string(), warnings);
}

int object_at(const Detection& det, const calib::Calibration& calib, Vec2d p, bool units_mm) {
  int best = -1;
  double best_d = 1e300;
  for (std::size_t i = 0; i < det.objects.size(); ++i) {
    const auto& o = det.objects[i];
    if (units_mm) {
      if (!o.polygon_mm.empty() && inside(o.polygon_mm, p)) return static_cast<int>(i);
      const double d = o.polygon_mm.empty() ? 1e300 : dist_to(o.polygon_mm, p) / calib.mm_per_px(calib.to_pixel(p));
      if (d < best_d) best_d = d, best = static_cast<int>(i);
    } else {
      const int u = static_cast<int>(std::lround(p.x)), v = static_cast<int>(std::lround(p.y));
      if (u >= 0 && v >= 0 && u < det.labels.cols && v < det.labels.rows && det.labels.at<int>(v, u) == o.label)
        return static_cast<int>(i);
      if (inside(o.contour_px, p)) return static_cast<int>(i);
      const double d = dist_to(o.contour_px, p);
      if (d < best_d) best_d = d, best = static_cast<int>(i);
    }
  }
  return best_d <= kPickTolerancePx ? best : -1;
}

Scene build_scene(const Detection& det, const calib::Calibration& calib, const GoalSpec& g, const std::string& source) {
  const char* unit = g.units_mm ? "mm" : "px";
  auto describe = [&]() {
    std::string s;
    for (const auto& o : det.objects)
      s += g.units_mm ? fmt::format(" {} at ({:.1f}, {:.1f}) mm;", o.label, o.centroid_mm.x, o.centroid_mm.y)
                      : fmt::format(" {} at ({:.0f}, {:.0f}) px;", o.label, o.centroid_px.x, o.centroid_px.y);
    return s.empty() ? std::string(" none") : s;
  };
  auto pick = [&](const char* role, Vec2d p) {
    const int i = object_at(det, calib, p, g.units_mm);
    if (i < 0)
      throw InputError(fmt::format("{}: {}: point ({:.6g}, {:.6g}) {} is not inside any object found (objects:{})", source,
                                   role, p.x, p.y, unit, describe()));
    return i;
  };
  const int ia = pick("a", g.a), ib = pick("b", g.b);
  const int is = g.support ? pick("support", *g.support) : -1;
  if (ia == ib) throw InputError(fmt::format("{}: a and b pick the same object ({})", source, det.objects[ia].label));
  if (is >= 0 && (is == ia || is == ib))
    throw InputError(fmt::format("{}: support and {} pick the same object ({})", source, is == ia ? "a" : "b",
                                 det.objects[is].label));
  Scene s;
  auto body = [&](int k, std::string id) {
    Body b;
    b.id = std::move(id);
    b.polygon = det.objects[static_cast<std::size_t>(k)].polygon_mm;
    return b;
  };
  s.objects.push_back(body(ia, "a"));
  s.objects.push_back(body(ib, "b"));
  if (is >= 0) s.fixed.push_back(body(is, "support"));
  int other = 0;
  for (std::size_t i = 0; i < det.objects.size(); ++i) {
    const int k = static_cast<int>(i);
    if (k == ia || k == ib || k == is || det.objects[i].polygon_mm.empty()) continue;
    s.fixed.push_back(body(k, fmt::format("obj{}", ++other)));
  }
  s.goal.a = s.objects[0].id;  // (not from literals: GCC 12 -Wrestrict false positive, PR 105329)
  s.goal.b = s.objects[1].id;
  s.goal.overlap = g.overlap;
  std::array<PointPair, 2> pairs{};
  for (std::size_t i = 0; i < 2; ++i)
    for (std::size_t j = 0; j < 2; ++j)
      pairs[i][j] = g.units_mm ? g.point_pairs[i][j] : calib.to_table(g.point_pairs[i][j]);
  try {
    (void)relative_from_point_pairs(pairs);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: point_pairs: {}", source, e.what()));
  }
  s.goal.point_pairs = pairs;
  if (is >= 0) s.support = "support";
  if (g.gripper) s.gripper = *g.gripper;
  if (g.workspace) s.workspace = g.workspace;
  if (g.clearance) s.clearance = *g.clearance;
  if (g.support_friction) s.support_friction = *g.support_friction;
  // Round trip through the validating parser: what we write is what `jig plan` reads.
  return parse_scene(scene_to_json(s), source + " (scene)");
}

}  // namespace jig::vision
