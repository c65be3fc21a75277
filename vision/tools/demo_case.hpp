#pragma once
// The demo of issue 7 as a camera would see it: the bodies of
// datasets/demo/scene.json (bar, cap, pen, in their poses) on a green sheet,
// seen by a camera over the arm's workspace. jig_vision_datasets renders
// datasets/demo/{image,background1,background2}.jpg, points.json, goal.json
// and truth.json from this; `jig demo` runs the whole chain on them.
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "jig/core/scene.hpp"
#include "jig/vision/render.hpp"

namespace jig::vision::demo {

struct DemoScene {
  RenderParams params;
  std::vector<RenderObject> objects;  // as in the scene: fixed bodies, then objects
  Vec2d support, a, b;                // a table point inside the support, a and b [mm]
  std::array<PointPair, 2> point_pairs{};  // (a-point, b-point) [mm]: give the scene's goal exactly
  int grid = 3;                       // calibration marks: grid x grid over [x0, x1] x [y0, y1] [mm]
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
};

// Mean of the vertices: inside for the convex bodies of the demo (checked by the caller).
inline Vec2d vertex_mean(const std::vector<Vec2d>& p) {
  Vec2d c{0, 0};
  for (const auto& q : p) c = c + q;
  return c * (1.0 / static_cast<double>(p.size()));
}

// T(p) = R(theta) p + t.
inline Vec2d apply(const Pose2d& T, Vec2d p) {
  const double c = std::cos(T.theta), s = std::sin(T.theta);
  return {c * p.x - s * p.y + T.tx, s * p.x + c * p.y + T.ty};
}
inline Vec2d apply_inverse(const Pose2d& T, Vec2d p) {
  const double c = std::cos(T.theta), s = std::sin(T.theta);
  const Vec2d d{p.x - T.tx, p.y - T.ty};
  return {c * d.x + s * d.y, -s * d.x + c * d.y};
}

// `scene`: datasets/demo/scene.json (a support named, goal a = the cap, b = the pen).
// The point pairs are the midpoints of a's two shortest edges (the cap's mouth and
// closed end) and the points of b that land there once assembled (T_b = T_a o T_rel).
inline DemoScene demo_scene(const Scene& scene) {
  DemoScene d;
  d.params.seed = 42;
  // A camera 300 mm above the middle of the layout (4.6 px/mm), tilted and rolled a
  // little as a hand-mounted one would be; the calibration marks around the layout.
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const auto* list : {&scene.fixed, &scene.objects})
    for (const auto& body : *list)
      for (const auto& p : body.polygon) x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  d.params.camera.look_at_mm = {std::round((x0 + x1) / 2), std::round((y0 + y1) / 2)};
  d.params.camera.height_mm = 300;
  d.x0 = std::floor(x0) - 10, d.x1 = std::ceil(x1) + 10, d.y0 = std::floor(y0) - 10, d.y1 = std::ceil(y1) + 10;
  const Body* support = scene.support ? scene.find(*scene.support) : nullptr;
  const Body* a = scene.find(scene.goal.a);
  const Body* b = scene.find(scene.goal.b);
  if (!support || !a || !b) throw std::runtime_error("demo scene: needs a named support and the goal pair");
  for (const auto& f : scene.fixed) d.objects.push_back({f.id, f.polygon, {120, 120, 128}, 0.03});
  for (const auto& o : scene.objects) {
    const cv::Scalar bgr = o.id == scene.goal.a ? cv::Scalar(40, 40, 175) : cv::Scalar(185, 95, 35);
    d.objects.push_back({o.id, o.polygon, bgr, 0.04});
  }
  d.support = vertex_mean(support->polygon);
  d.a = vertex_mean(a->polygon);
  d.b = vertex_mean(b->polygon);
  const Pose2d rel = goal_relative(scene);
  std::vector<std::size_t> edges(a->polygon.size());
  for (std::size_t i = 0; i < edges.size(); ++i) edges[i] = i;
  auto len = [&](std::size_t i) { return (a->polygon[(i + 1) % edges.size()] - a->polygon[i]).norm(); };
  std::sort(edges.begin(), edges.end(), [&](std::size_t i, std::size_t j) { return len(i) < len(j); });
  for (std::size_t k = 0; k < 2; ++k) {
    const std::size_t i = edges[k];
    const Vec2d pa = (a->polygon[i] + a->polygon[(i + 1) % edges.size()]) * 0.5;
    d.point_pairs[k] = {pa, apply_inverse(rel, pa)};  // T_rel(b-point) = a-point
  }
  return d;
}

}  // namespace jig::vision::demo
