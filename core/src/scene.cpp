#include "jig/core/scene.hpp"

#include <fmt/core.h>

#include <cmath>
#include <set>

#include "jig/core/assert.hpp"
#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"
#include "jig/core/json_fields.hpp"

namespace jig {

namespace {
using json::Field;
using json::Json;

// A length in mm: >= 0 and at most kMaxCoordinate.
double length(const Field& f) {
  const double v = f.nonnegative_number();
  if (v > kMaxCoordinate) f.fail(fmt::format("{:g} mm is out of range (<= {:g} mm)", v, kMaxCoordinate));
  return v;
}
double positive_length(const Field& f) {
  const double v = f.positive_number();
  if (v > kMaxCoordinate) f.fail(fmt::format("{:g} mm is out of range (<= {:g} mm)", v, kMaxCoordinate));
  return v;
}

// Relative difference of the point-pair distances allowed (spec section 3).
constexpr double kPointPairTolerance = 0.05;

std::vector<Body> parse_bodies(const Field& f, std::set<std::string>& ids, const RingValidator& validate,
                               std::vector<std::string>* warnings, const InputLimits& limits) {
  std::vector<Body> out;
  if (ids.size() + f.array_size() > limits.max_bodies)
    f.fail(fmt::format("{} bodies in all exceed the limit of {}", ids.size() + f.array_size(), limits.max_bodies));
  for (std::size_t i = 0; i < f.array_size(); ++i) {
    const Field b = f[i];
    b.require_object();
    Body body;
    body.id = b["id"].string();
    if (body.id.empty()) b["id"].fail("empty id");
    if (!ids.insert(body.id).second) b["id"].fail(fmt::format("duplicate id \"{}\"", body.id));
    const Field poly = b["polygon"];
    const std::vector<Vec2d> pts = poly.points(limits.max_vertices);
    try {
      body.polygon = validate(pts, fmt::format("body \"{}\"", body.id));
    } catch (const InvalidPolygon& e) {
      throw InvalidPolygon(fmt::format("{}: {}", poly.where(), e.what()));
    }
    if (warnings) b.warn_unknown({"id", "polygon"}, *warnings);
    out.push_back(std::move(body));
  }
  return out;
}

std::array<PointPair, 2> parse_point_pairs(const Field& f) {
  if (f.array_size() != 2) f.fail(fmt::format("expected 2 point pairs, got {}", json::brief(f.value())));
  std::array<PointPair, 2> pairs;
  for (std::size_t i = 0; i < 2; ++i) {
    const Field pair = f[i];
    if (pair.array_size() != 2) pair.fail(fmt::format("expected [a-point, b-point], got {}", json::brief(pair.value())));
    pairs[i] = {pair[std::size_t{0}].vec2(), pair[std::size_t{1}].vec2()};
  }
  return pairs;
}
}  // namespace

const Body* Scene::find(const std::string& id) const {
  for (const auto* list : {&fixed, &objects})
    for (const Body& b : *list)
      if (b.id == id) return &b;
  return nullptr;
}

Pose2d relative_from_point_pairs(const std::array<PointPair, 2>& pairs) {
  const Vec2d a1 = pairs[0][0], b1 = pairs[0][1], a2 = pairs[1][0], b2 = pairs[1][1];
  const Vec2d da = a2 - a1, db = b2 - b1;
  const double la = da.norm(), lb = db.norm();
  if (la == 0 || lb == 0)
    throw InputError(fmt::format("goal point pairs are degenerate: |a2-a1| = {:g} mm, |b2-b1| = {:g} mm", la, lb));
  if (std::abs(la - lb) > kPointPairTolerance * std::max(la, lb))
    throw InputError(fmt::format(
        "goal point pairs are inconsistent: |a2-a1| = {:g} mm but |b2-b1| = {:g} mm (more than 5% apart)", la, lb));
  const double theta = std::atan2(db.cross(da), db.dot(da));
  const Pose2d rot{0, 0, theta};
  const Vec2d rb = rot.apply(b1 + b2);
  const Vec2d t = ((a1 + a2) - rb) * 0.5;
  return {t.x, t.y, theta};
}

Pose2d goal_relative(const Scene& scene) {
  if (scene.goal.relative) return *scene.goal.relative;
  return relative_from_point_pairs(*scene.goal.point_pairs);
}

Scene parse_scene_with(const std::string& text, const std::string& source, const RingValidator& validate,
                       std::vector<std::string>* warnings, const InputLimits& limits) {
  JIG_ASSERT(validate, "parse_scene_with: no ring validator");
  const Json doc = json::parse(text, source);
  const Field root(doc, source);
  root.require_object();
  Scene s;
  const std::string format = root["format"].string();
  if (format != "jig-scene/1") root["format"].fail(fmt::format("expected \"jig-scene/1\", got \"{}\"", format));
  if (root.has("units")) {
    const std::string units = root["units"].string();
    if (units != "mm") root["units"].fail(fmt::format("expected \"mm\", got \"{}\"", units));
  }
  std::set<std::string> ids;
  s.fixed = parse_bodies(root["fixed"], ids, validate, warnings, limits);
  s.objects = parse_bodies(root["objects"], ids, validate, warnings, limits);

  const Field goal = root["goal"];
  goal.require_object();
  s.goal.a = goal["a"].string();
  s.goal.b = goal["b"].string();
  for (const char* key : {"a", "b"}) {
    const std::string id = goal[key].string();
    bool is_object = false;
    for (const Body& b : s.objects) is_object = is_object || b.id == id;
    if (!is_object) {
      bool is_fixed = false;
      for (const Body& b : s.fixed) is_fixed = is_fixed || b.id == id;
      goal[key].fail(is_fixed ? fmt::format("\"{}\" is a fixed body; the goal pair must be objects", id)
                              : fmt::format("unknown object id \"{}\"", id));
    }
  }
  if (s.goal.a == s.goal.b) goal["b"].fail(fmt::format("a and b are the same object \"{}\"", s.goal.a));
  const bool has_rel = goal.has("relative"), has_pairs = goal.has("point_pairs");
  if (has_rel && has_pairs) goal.fail("give either \"relative\" or \"point_pairs\", not both");
  if (!has_rel && !has_pairs) goal.fail("missing required field 'relative' (or 'point_pairs')");
  if (has_rel) s.goal.relative = goal["relative"].pose();
  if (has_pairs) {
    s.goal.point_pairs = parse_point_pairs(goal["point_pairs"]);
    try {
      (void)relative_from_point_pairs(*s.goal.point_pairs);
    } catch (const InputError& e) {
      goal["point_pairs"].fail(e.what());
    }
  }
  if (goal.has("overlap")) s.goal.overlap = goal["overlap"].boolean();
  if (warnings) goal.warn_unknown({"a", "b", "relative", "point_pairs", "overlap"}, *warnings);

  if (root.has("support")) {
    const Field sup = root["support"];
    const std::string id = sup.string();
    bool found = false;
    for (const Body& b : s.fixed) found = found || b.id == id;
    if (!found) sup.fail(fmt::format("\"{}\" is not a fixed body", id));
    s.support = id;
  }

  const Field g = root["gripper"];
  g.require_object();
  s.gripper.max_opening = positive_length(g["max_opening"]);
  s.gripper.min_opening = g.has("min_opening") ? length(g["min_opening"]) : 0.0;
  if (s.gripper.min_opening > s.gripper.max_opening)
    g["min_opening"].fail(fmt::format("min_opening {:g} exceeds max_opening {:g}", s.gripper.min_opening, s.gripper.max_opening));
  s.gripper.finger_radius = positive_length(g["finger_radius"]);
  s.gripper.friction = g["friction"].nonnegative_number();
  if (warnings) g.warn_unknown({"max_opening", "min_opening", "finger_radius", "friction"}, *warnings);

  // Required (spec section 6: only `support` and `workspace` are optional).
  s.support_friction = root["support_friction"].nonnegative_number();
  s.clearance = length(root["clearance"]);
  if (root.has("workspace")) {
    const Field w = root["workspace"];
    w.require_object();
    Workspace ws{w["center"].vec2(), length(w["min_radius"]), positive_length(w["max_radius"])};
    if (ws.min_radius >= ws.max_radius)
      w["max_radius"].fail(fmt::format("max_radius {:g} must exceed min_radius {:g}", ws.max_radius, ws.min_radius));
    s.workspace = ws;
    if (warnings) w.warn_unknown({"center", "min_radius", "max_radius"}, *warnings);
  }
  // "physics" (spec section 6) is read by jig::physics (read_params), not here.
  if (warnings)
    root.warn_unknown({"format", "units", "fixed", "objects", "goal", "support", "gripper", "support_friction",
                       "clearance", "workspace", "physics"},
                      *warnings);
  return s;
}

Scene read_scene_with(const std::filesystem::path& path, const RingValidator& validate,
                      std::vector<std::string>* warnings, const InputLimits& limits) {
  return parse_scene_with(read_file(path), display_name(path), validate, warnings, limits);
}

std::string scene_to_json(const Scene& s) {
  auto bodies = [](const std::vector<Body>& list) {
    Json arr = Json::array();
    for (const Body& b : list) {
      Json poly = Json::array();
      for (Vec2d p : b.polygon) poly.push_back(json::to_json(p));
      arr.push_back(Json{{"id", b.id}, {"polygon", std::move(poly)}});
    }
    return arr;
  };
  Json doc = Json::object();
  doc["format"] = "jig-scene/1";
  doc["units"] = "mm";
  doc["fixed"] = bodies(s.fixed);
  doc["objects"] = bodies(s.objects);
  Json goal{{"a", s.goal.a}, {"b", s.goal.b}, {"overlap", s.goal.overlap}};
  if (s.goal.relative) goal["relative"] = json::to_json(*s.goal.relative);
  if (s.goal.point_pairs) {
    Json pp = Json::array();
    for (const PointPair& p : *s.goal.point_pairs) pp.push_back(Json::array({json::to_json(p[0]), json::to_json(p[1])}));
    goal["point_pairs"] = std::move(pp);
  }
  doc["goal"] = std::move(goal);
  if (s.support) doc["support"] = *s.support;
  doc["gripper"] = Json{{"max_opening", s.gripper.max_opening},
                        {"min_opening", s.gripper.min_opening},
                        {"finger_radius", s.gripper.finger_radius},
                        {"friction", s.gripper.friction}};
  doc["support_friction"] = s.support_friction;
  doc["clearance"] = s.clearance;
  if (s.workspace)
    doc["workspace"] = Json{{"center", json::to_json(s.workspace->center)},
                            {"min_radius", s.workspace->min_radius},
                            {"max_radius", s.workspace->max_radius}};
  return doc.dump(2) + "\n";
}

void write_scene(const std::filesystem::path& path, const Scene& scene) { write_file_atomic(path, scene_to_json(scene)); }

}  // namespace jig
