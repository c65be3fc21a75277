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

int object_at(const Detection& det, const calib::Calibration& calib, Vec2d p, bool units_mm) {
  // 1. The component whose pixel it is (in pixels; in mm, the pixel it maps to).
  const Vec2d q = units_mm ? calib.to_pixel(p) : p;
  const int u = static_cast<int>(std::lround(q.x)), v = static_cast<int>(std::lround(q.y));
  if (u >= 0 && v >= 0 && u < det.labels.cols && v < det.labels.rows)
    for (std::size_t i = 0; i < det.objects.size(); ++i)
      if (det.labels.at<int>(v, u) == det.objects[i].label) return static_cast<int>(i);
  // 2. The smallest object whose outer outline holds it (a click in a hole, or inside a nested one).
  int best = -1;
  double best_area = 1e300;
  for (std::size_t i = 0; i < det.objects.size(); ++i) {
    const auto& o = det.objects[i];
    const bool in = units_mm ? !o.polygon_mm.empty() && inside(o.polygon_mm, p) : inside(o.contour_px, p);
    if (in && o.area_px < best_area) best_area = o.area_px, best = static_cast<int>(i);
  }
  if (best >= 0) return best;
  // 3. The nearest outline within kPickTolerancePx.
  double best_d = 1e300;
  for (std::size_t i = 0; i < det.objects.size(); ++i) {
    const auto& o = det.objects[i];
    const double d = units_mm ? (o.polygon_mm.empty() ? 1e300 : dist_to(o.polygon_mm, p) / calib.mm_per_px(q))
                              : dist_to(o.contour_px, p);
    if (d < best_d) best_d = d, best = static_cast<int>(i);
  }
  return best_d <= kPickTolerancePx ? best : -1;
}

Scene build_scene(const Detection& det, const calib::Calibration& calib, const GoalSpec& g, const std::string& source) {
  return build_image_scene(det, calib, g, source).scene;
}

ImageScene build_image_scene(const Detection& det, const calib::Calibration& calib, const GoalSpec& g,
                             const std::string& source) {
  const char* unit = g.units_mm ? "mm" : "px";
  auto describe = [&]() {
    std::string s;
    for (const auto& o : det.objects)
      s += g.units_mm ? fmt::format(" {} at ({:.1f}, {:.1f}) mm;", o.label, calib.to_table(o.inside_px).x,
                                    calib.to_table(o.inside_px).y)
                      : fmt::format(" {} at ({:.0f}, {:.0f}) px;", o.label, o.inside_px.x, o.inside_px.y);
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
  ImageScene out;
  out.body_ids.assign(det.objects.size(), "");
  Scene s;
  auto body = [&](int k, std::string id) {
    out.body_ids[static_cast<std::size_t>(k)] = id;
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
  out.scene = parse_scene(scene_to_json(s), source + " (scene)");
  out.marks.names = out.body_ids;
  auto px = [&](Vec2d p) { return g.units_mm ? calib.to_pixel(p) : p; };
  if (g.support) out.marks.clicks.emplace_back("support", px(*g.support));
  out.marks.clicks.emplace_back("a", px(g.a));
  out.marks.clicks.emplace_back("b", px(g.b));
  for (const auto& pp : g.point_pairs) out.marks.point_pairs_px.push_back({px(pp[0]), px(pp[1])});
  return out;
}

}  // namespace jig::vision
