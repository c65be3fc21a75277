#include "jig/geometry/draw.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace jig {

namespace {
const char* kFixed = "#9e9e9e";
const char* kSupport = "#616161";
const char* kObject = "#bbdefb";
const char* kMoved = "#ffcc80";
const char* kFinger = "#43a047";
const char* kContact = "#e53935";

std::vector<Vec2d> placed(const Body& b, const Pose2d& p) {
  std::vector<Vec2d> out;
  for (Vec2d v : b.polygon) out.push_back(p.apply(v));
  return out;
}

Shape poly(std::vector<Vec2d> pts, const std::string& fill, const std::string& stroke, bool dashed = false) {
  Shape s;
  s.kind = Shape::Kind::polygon;
  s.points = std::move(pts);
  s.fill = fill;
  s.stroke = stroke;
  s.dashed = dashed;
  return s;
}
Shape circle(Vec2d c, double r, const std::string& stroke, bool dashed = false) {
  Shape s;
  s.kind = Shape::Kind::circle;
  s.points = {c};
  s.radius = r;
  s.stroke = stroke;
  s.dashed = dashed;
  return s;
}
Shape text(Vec2d at, std::string t) {
  Shape s;
  s.kind = Shape::Kind::text;
  s.points = {at};
  s.text = std::move(t);
  return s;
}

Vec2d centroid(const std::vector<Vec2d>& pts) {
  Vec2d c{0, 0};
  for (Vec2d p : pts) c = c + p;
  return c * (1.0 / static_cast<double>(pts.size()));
}

// Outward normal of polygon `pts` (CCW) at boundary point x, edge rule only.
Vec2d normal_at(const std::vector<Vec2d>& pts, Vec2d x) {
  double best = 1e300;
  Vec2d n{0, 0};
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vec2d a = pts[i], b = pts[(i + 1) % pts.size()], ab = b - a;
    const double t = std::clamp((x - a).dot(ab) / ab.dot(ab), 0.0, 1.0);
    const double d = (x - (a + ab * t)).norm();
    if (d < best) {
      best = d;
      n = Vec2d{ab.y, -ab.x} * (1.0 / ab.norm());
    }
  }
  return n;
}
}  // namespace

Figure plan_figure(const Scene& scene, const Plan& plan) {
  Figure fig;
  std::map<std::string, Pose2d> pose;
  for (const Body& b : scene.objects) pose[b.id] = {0, 0, 0};
  const double r = scene.gripper.finger_radius;
  double xmin = 1e300, ymin = 1e300, xmax = -1e300, ymax = -1e300;
  auto grow = [&](const std::vector<Vec2d>& pts) {
    for (Vec2d p : pts) {
      xmin = std::min(xmin, p.x);
      ymin = std::min(ymin, p.y);
      xmax = std::max(xmax, p.x);
      ymax = std::max(ymax, p.y);
    }
  };
  auto bodies = [&](Panel& panel, const std::string& skip) {
    for (const Body& b : scene.fixed) {
      const bool sup = scene.support && *scene.support == b.id;
      panel.shapes.push_back(poly(b.polygon, sup ? kSupport : kFixed, "#424242"));
      panel.shapes.push_back(text(centroid(b.polygon), b.id));
      grow(b.polygon);
    }
    for (const Body& b : scene.objects) {
      if (b.id == skip) continue;
      const auto pts = placed(b, pose[b.id]);
      panel.shapes.push_back(poly(pts, kObject, "#1565c0"));
      panel.shapes.push_back(text(centroid(pts), b.id));
      grow(pts);
    }
  };
  for (std::size_t i = 0; i < plan.moves.size(); ++i) {
    const Move& m = plan.moves[i];
    const Body* body = scene.find(m.object);
    Panel panel;
    panel.title = fmt::format("{}. {} {} ({:.1f} mm slide)", i + 1, to_string(m.role), m.object, m.distance);
    bodies(panel, m.object);
    if (body) {
      const auto at_pick = placed(*body, m.from), at_to = placed(*body, m.to);
      grow(at_pick);
      grow(at_to);
      panel.shapes.push_back(poly(at_pick, "none", "#ef6c00", true));
      panel.shapes.push_back(poly(at_to, kMoved, "#ef6c00"));
      panel.shapes.push_back(text(centroid(at_to), m.object));
      const Pose2d carry = m.to.compose(m.from.inverse());
      for (const Vec2d c : m.fingers) {
        const Vec2d ctr = c + normal_at(at_pick, c) * r;
        panel.shapes.push_back(circle(ctr, r, kFinger, true));
        panel.shapes.push_back(circle(carry.apply(ctr), r, kFinger));
      }
      const Vec2d mid_to = carry.apply((m.fingers[0] + m.fingers[1]) * 0.5);
      Shape arrow;
      arrow.kind = Shape::Kind::arrow;
      arrow.points = {mid_to - m.direction * m.distance, mid_to};
      arrow.stroke = "#6a1b9a";
      panel.shapes.push_back(arrow);
    }
    if (m.contact) {
      Shape dot;
      dot.kind = Shape::Kind::dot;
      dot.points = {m.contact->point};
      dot.radius = std::max(1.0, r * 0.4);
      dot.fill = kContact;
      dot.stroke = kContact;
      panel.shapes.push_back(dot);
    }
    pose[m.object] = m.to;
    fig.panels.push_back(std::move(panel));
  }
  Panel last;
  last.title = plan.solved ? "assembled" : fmt::format("infeasible: {}", plan.reason.value_or(""));
  bodies(last, "");
  fig.panels.push_back(std::move(last));
  const double pad = 0.05 * std::max(xmax - xmin, ymax - ymin) + 2 * r;
  fig.xmin = xmin - pad;
  fig.ymin = ymin - pad;
  fig.xmax = xmax + pad;
  fig.ymax = ymax + pad;
  return fig;
}

std::string figure_to_svg(const Figure& f) {
  const int cols = std::min<int>(3, static_cast<int>(f.panels.size()));
  const int rows = (static_cast<int>(f.panels.size()) + cols - 1) / cols;
  const double w = f.xmax - f.xmin, h = f.ymax - f.ymin;
  const double scale = 400.0 / std::max(w, h);  // px per mm
  const double pw = w * scale, ph = h * scale + 24;
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" font-family=\"sans-serif\">\n"
      "<defs><marker id=\"head\" markerWidth=\"8\" markerHeight=\"8\" refX=\"6\" refY=\"4\" orient=\"auto\">"
      "<path d=\"M0,0 L8,4 L0,8 z\" fill=\"#6a1b9a\"/></marker></defs>\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      cols * pw, rows * ph);
  for (std::size_t k = 0; k < f.panels.size(); ++k) {
    const double ox = static_cast<double>(k % cols) * pw, oy = static_cast<double>(k / cols) * ph;
    auto X = [&](Vec2d p) { return Vec2d{ox + (p.x - f.xmin) * scale, oy + 24 + (f.ymax - p.y) * scale}; };
    const Panel& panel = f.panels[k];
    s += fmt::format("<g><rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"none\" stroke=\"#cccccc\"/>\n", ox,
                     oy, pw, ph);
    s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"14\">{}</text>\n", ox + 6, oy + 17, panel.title);
    for (const Shape& sh : panel.shapes) {
      const std::string dash = sh.dashed ? " stroke-dasharray=\"4,3\"" : "";
      switch (sh.kind) {
        case Shape::Kind::polygon: {
          std::string pts;
          for (Vec2d p : sh.points) {
            const Vec2d q = X(p);
            pts += fmt::format("{:.2f},{:.2f} ", q.x, q.y);
          }
          s += fmt::format("<polygon points=\"{}\" fill=\"{}\" fill-opacity=\"0.8\" stroke=\"{}\"{}/>\n", pts, sh.fill, sh.stroke, dash);
          break;
        }
        case Shape::Kind::circle: {
          const Vec2d c = X(sh.points[0]);
          s += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"{:.2f}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\"{}/>\n", c.x,
                           c.y, sh.radius * scale, sh.stroke, dash);
          break;
        }
        case Shape::Kind::dot: {
          const Vec2d c = X(sh.points[0]);
          s += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"{:.2f}\" fill=\"{}\"/>\n", c.x, c.y, std::max(3.0, sh.radius * scale), sh.fill);
          break;
        }
        case Shape::Kind::arrow: {
          const Vec2d a = X(sh.points[0]), b = X(sh.points[1]);
          s += fmt::format("<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"{}\" stroke-width=\"2\" marker-end=\"url(#head)\"/>\n",
                           a.x, a.y, b.x, b.y, sh.stroke);
          break;
        }
        case Shape::Kind::text: {
          const Vec2d c = X(sh.points[0]);
          s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"11\" text-anchor=\"middle\">{}</text>\n", c.x, c.y, sh.text);
          break;
        }
      }
    }
    s += "</g>\n";
  }
  s += "</svg>\n";
  return s;
}

}  // namespace jig
