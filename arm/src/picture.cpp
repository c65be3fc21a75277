#include "jig/arm/picture.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <iterator>

namespace jig::arm {

namespace {
constexpr double kPxPerMm = 3.0;  // [px/mm]
constexpr double kPad = 20.0;     // [mm] around the reach and the path

// Largest horizontal reach of a top-down grasp at height z [mm].
double reach_at(const ArmConfig& arm, double z) {
  const double zw = z + arm.table_height + arm.links.hand - arm.links.base;
  const double d = arm.links.upper_arm + arm.links.forearm;
  return zw < d ? std::sqrt(d * d - zw * zw) : 0.0;
}
constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
}  // namespace

draw::Canvas trajectory_canvas(const Trajectory& traj, const ArmConfig& arm, const std::vector<PictureBody>& bodies) {
  using draw::Style;
  const double r_grasp = reach_at(arm, arm.motion.grasp_height), r_safe = reach_at(arm, arm.motion.safe_height);
  double x0 = arm.X_WB.tx - r_grasp, x1 = arm.X_WB.tx + r_grasp, y0 = arm.X_WB.ty - r_grasp, y1 = arm.X_WB.ty + r_grasp;
  for (const auto& w : traj.steps) {
    if (w.move < 0) continue;
    x0 = std::min(x0, w.pose.x), x1 = std::max(x1, w.pose.x), y0 = std::min(y0, w.pose.y), y1 = std::max(y1, w.pose.y);
  }
  for (const auto& b : bodies)
    for (const Vec2d& v : b.polygon) x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
  const double W = x1 - x0 + 2 * kPad, H = y1 - y0 + 2 * kPad;
  draw::Canvas c(W * kPxPerMm, H * kPxPerMm);
  // Table frame [mm] -> pixels, y up.
  auto P = [&](double x, double y) { return Vec2d{(x - x0 + kPad) * kPxPerMm, (y1 - y + kPad) * kPxPerMm}; };
  const Vec2d base = P(arm.X_WB.tx, arm.X_WB.ty);
  c.circle(base, r_grasp * kPxPerMm, Style{"#bbbbbb", "#f4f4f4", 1.5});
  c.circle(base, r_safe * kPxPerMm, Style{"#bbbbbb", "none", 1.5, true});
  c.circle(base, 4 * kPxPerMm, Style{"none", "#444444"});
  // The bodies under the paths: dashed outlines where they start, filled where the plan leaves them.
  for (const auto& b : bodies) {
    if (b.polygon.empty()) continue;
    std::vector<Vec2d> px;
    Vec2d mid{0, 0};
    for (const Vec2d& v : b.polygon) px.push_back(P(v.x, v.y)), mid = mid + P(v.x, v.y);
    mid = mid * (1.0 / static_cast<double>(px.size()));
    if (b.at_start)
      c.polygon(std::move(px), Style{"#9e9e9e", "none", 1.5, true});
    else
      c.polygon(std::move(px), Style{"#616161", "#e0e0e0", 1.5, false, 0.8});
    c.text(mid + Vec2d{0, 7}, b.id, 21, draw::Anchor::middle, b.at_start ? "#9e9e9e" : "#424242");
  }
  c.text(base + Vec2d{18, 9},
         fmt::format("base; reach {:.0f} mm at z {:.0f}, {:.0f} mm at z {:.0f}", r_grasp, arm.motion.grasp_height, r_safe,
                     arm.motion.safe_height),
         21, draw::Anchor::start);
  const Waypoint* prev = nullptr;
  for (const auto& w : traj.steps) {
    if (w.move < 0) {
      prev = nullptr;
      continue;
    }
    const std::string colour = kColours[static_cast<std::size_t>(w.move) % std::size(kColours)];
    if (prev && prev->move == w.move) {
      const bool carry = w.phase == "carry";
      const bool slide = w.phase.rfind("slide", 0) == 0;
      c.line(P(prev->pose.x, prev->pose.y), P(w.pose.x, w.pose.y), Style{colour, "none", (slide ? 2.0 : 0.8) * kPxPerMm, carry});
    }
    if (w.phase == "close" || w.phase == "open") {
      const double half = w.opening / 2, cs = std::cos(w.pose.yaw), sn = std::sin(w.pose.yaw);
      c.line(P(w.pose.x - half * cs, w.pose.y - half * sn), P(w.pose.x + half * cs, w.pose.y + half * sn),
             Style{colour, "none", 1.2 * kPxPerMm});
      c.text(P(w.pose.x, w.pose.y) + Vec2d{12, -12}, fmt::format("move {} {}", w.move + 1, w.phase == "close" ? "pick" : "release"),
             21, draw::Anchor::start, colour);
    }
    prev = &w;
  }
  return c;
}

}  // namespace jig::arm
