#include "jig/arm/svg.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

namespace jig::arm {

namespace {
// Largest horizontal reach of a top-down grasp at height z [mm].
double reach_at(const ArmConfig& arm, double z) {
  const double zw = z + arm.table_height + arm.links.hand - arm.links.base;
  const double d = arm.links.upper_arm + arm.links.forearm;
  return zw < d ? std::sqrt(d * d - zw * zw) : 0.0;
}
constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
}  // namespace

std::string trajectory_svg(const Trajectory& traj, const ArmConfig& arm) {
  const double r_grasp = reach_at(arm, arm.motion.grasp_height), r_safe = reach_at(arm, arm.motion.safe_height);
  double x0 = arm.X_WB.tx - r_grasp, x1 = arm.X_WB.tx + r_grasp, y0 = arm.X_WB.ty - r_grasp, y1 = arm.X_WB.ty + r_grasp;
  for (const auto& w : traj.steps) {
    if (w.move < 0) continue;
    x0 = std::min(x0, w.pose.x), x1 = std::max(x1, w.pose.x), y0 = std::min(y0, w.pose.y), y1 = std::max(y1, w.pose.y);
  }
  const double pad = 20, W = x1 - x0 + 2 * pad, H = y1 - y0 + 2 * pad;
  // Table frame y up: flip in the SVG.
  auto X = [&](double x) { return x - x0 + pad; };
  auto Y = [&](double y) { return y1 - y + pad; };
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" viewBox=\"0 0 {:.1f} {:.1f}\" "
      "font-family=\"sans-serif\" font-size=\"7\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      W * 3, H * 3, W, H);
  s += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"{:.2f}\" fill=\"#f4f4f4\" stroke=\"#bbb\" stroke-width=\"0.5\"/>\n",
                   X(arm.X_WB.tx), Y(arm.X_WB.ty), r_grasp);
  s += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"{:.2f}\" fill=\"none\" stroke=\"#bbb\" stroke-dasharray=\"3 2\" stroke-width=\"0.5\"/>\n",
                   X(arm.X_WB.tx), Y(arm.X_WB.ty), r_safe);
  s += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"4\" fill=\"#444\"/>\n", X(arm.X_WB.tx), Y(arm.X_WB.ty));
  s += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\">base; reach {:.0f} mm at z {:.0f}, {:.0f} mm at z {:.0f}</text>\n",
                   X(arm.X_WB.tx) + 6, Y(arm.X_WB.ty) + 3, r_grasp, arm.motion.grasp_height, r_safe, arm.motion.safe_height);
  const Waypoint* prev = nullptr;
  for (const auto& w : traj.steps) {
    if (w.move < 0) {
      prev = nullptr;
      continue;
    }
    const char* colour = kColours[static_cast<std::size_t>(w.move) % std::size(kColours)];
    if (prev && prev->move == w.move) {
      const bool carry = w.phase == "carry";
      const bool slide = w.phase.rfind("slide", 0) == 0;
      s += fmt::format("<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"{}\" stroke-width=\"{}\"{}/>\n",
                       X(prev->pose.x), Y(prev->pose.y), X(w.pose.x), Y(w.pose.y), colour, slide ? 2.0 : 0.8,
                       carry ? " stroke-dasharray=\"4 2\"" : "");
    }
    if (w.phase == "close" || w.phase == "open") {
      const double half = w.opening / 2, c = std::cos(w.pose.yaw), sn = std::sin(w.pose.yaw);
      s += fmt::format("<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"{}\" stroke-width=\"1.2\"/>\n",
                       X(w.pose.x - half * c), Y(w.pose.y - half * sn), X(w.pose.x + half * c), Y(w.pose.y + half * sn), colour);
      s += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\" fill=\"{}\">move {} {}</text>\n", X(w.pose.x) + 4,
                       Y(w.pose.y) - 4, colour, w.move + 1, w.phase == "close" ? "pick" : "release");
    }
    prev = &w;
  }
  s += "</svg>\n";
  return s;
}

}  // namespace jig::arm
