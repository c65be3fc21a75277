// The strip of replay frames (jig replay --png/--svg).
#include "jig/physics/figure.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <limits>

namespace jig::physics {

draw::Canvas replay_strip(const Scene& scene, const ReplayResult& result) {
  JIG_ASSERT(!result.frames.empty(), "replay_strip: no frames recorded");
  constexpr double kPanel = 220.0, kTitle = 18.0, kHeader = 24.0, kMargin = 8.0;
  constexpr std::size_t kColumns = 5;
  // Common view: every body in every frame, and the fingers.
  double x0 = std::numeric_limits<double>::max(), y0 = x0, x1 = -x0, y1 = -x0;
  auto grow = [&](Vec2d p, double r = 0.0) {
    x0 = std::min(x0, p.x - r), y0 = std::min(y0, p.y - r), x1 = std::max(x1, p.x + r), y1 = std::max(y1, p.y + r);
  };
  for (const Body& f : scene.fixed)
    for (const Vec2d& p : f.polygon) grow(p);
  for (const Frame& fr : result.frames) {
    for (const Body& o : scene.objects) {
      const auto it = fr.poses.find(o.id);
      const Pose2d T = it == fr.poses.end() ? Pose2d{} : it->second;
      for (const Vec2d& p : o.polygon) grow(T.apply(p));
    }
    for (const Vec2d& c : fr.fingers) grow(c, scene.gripper.finger_radius);
  }
  const double span = std::max({x1 - x0, y1 - y0, 1.0});
  const double s = (kPanel - 2 * kMargin) / span;
  const std::size_t n = result.frames.size();
  const std::size_t cols = std::min(n, kColumns), rows = (n + kColumns - 1) / kColumns;
  draw::Canvas canvas(static_cast<double>(cols) * kPanel, kHeader + static_cast<double>(rows) * (kPanel + kTitle));
  canvas.text({4, 16}, result.success ? "replay: assembled" : fmt::format("replay: {}", result.reason), 13.0,
              draw::Anchor::start, result.success ? "#1a7f37" : "#b42318");
  for (std::size_t i = 0; i < n; ++i) {
    const Frame& fr = result.frames[i];
    const double ox = static_cast<double>(i % kColumns) * kPanel;
    const double oy = kHeader + static_cast<double>(i / kColumns) * (kPanel + kTitle);
    auto px = [&](Vec2d p) { return Vec2d{ox + kMargin + (p.x - x0) * s, oy + kTitle + kMargin + (y1 - p.y) * s}; };
    canvas.rect({ox + 1, oy + 1}, kPanel - 2, kPanel + kTitle - 2, {"#dddddd", "none", 1.0});
    canvas.text({ox + kPanel / 2, oy + 13}, fr.label, 11.0);
    for (const Body& f : scene.fixed) {
      std::vector<Vec2d> pts;
      for (const Vec2d& p : f.polygon) pts.push_back(px(p));
      canvas.polygon(pts, {"#555555", "#aaaaaa", 1.0});
    }
    for (const Body& o : scene.objects) {
      const auto it = fr.poses.find(o.id);
      const Pose2d T = it == fr.poses.end() ? Pose2d{} : it->second;
      std::vector<Vec2d> pts;
      for (const Vec2d& p : o.polygon) pts.push_back(px(T.apply(p)));
      const std::string fill = o.id == scene.goal.a ? "#4c78a8" : o.id == scene.goal.b ? "#f58518" : "#e0e0e0";
      canvas.polygon(pts, {"#222222", fill, 1.0, false, 0.7});
    }
    for (const Vec2d& c : fr.fingers) canvas.circle(px(c), std::max(1.5, scene.gripper.finger_radius * s), {"#7a0000", "#d62728", 1.0});
  }
  return canvas;
}

}  // namespace jig::physics
