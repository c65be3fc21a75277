#include "jig/draw/plan_figure.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

namespace jig::draw {

namespace {
const char* kFixed = "#9e9e9e";
const char* kSupport = "#616161";
const char* kObject = "#bbdefb";
const char* kMoved = "#ffcc80";
const char* kFinger = "#43a047";
const char* kContact = "#e53935";
constexpr double kPanelSize = 400.0;   // [px] the larger side of a panel's view
constexpr double kTitleHeight = 24.0;  // [px]
constexpr double kMinPanelWidth = 300.0;  // [px]
const char* kArrow = "#6a1b9a";

// The key to the symbols, below the panels.
struct LegendEntry {
  enum class Symbol { dashed_outline, filled_moved, filled_object, filled_fixed, filled_support, finger, contact, arrow };
  Symbol symbol;
  std::string text;
};
std::vector<LegendEntry> legend_entries() {
  using S = LegendEntry::Symbol;
  return {{S::dashed_outline, "moved body at pick (start)"},
          {S::filled_moved, "moved body at the end of the move"},
          {S::arrow, "slide (pre -> to)"},
          {S::finger, "finger (dashed: at pick)"},
          {S::contact, "contact point"},
          {S::filled_support, "support"},
          {S::filled_fixed, "fixed body"},
          {S::filled_object, "other object"}};
}
constexpr double kLegendFont = 11.0, kLegendRow = 20.0, kLegendSymbol = 22.0, kLegendGap = 14.0;  // [px]
double legend_entry_width(const LegendEntry& e) {
  return kLegendSymbol + 6 + text_box({0, 0}, e.text, kLegendFont, Anchor::start).x1 + kLegendGap;
}
// Rows of entries that fit `width`.
std::vector<std::vector<const LegendEntry*>> legend_rows(const std::vector<LegendEntry>& es, double width) {
  std::vector<std::vector<const LegendEntry*>> rows(1);
  double x = 8;
  for (const auto& e : es) {
    const double ew = legend_entry_width(e);
    if (x + ew > width - 4 && !rows.back().empty()) rows.emplace_back(), x = 8;
    rows.back().push_back(&e);
    x += ew;
  }
  return rows;
}
double legend_height(const std::vector<LegendEntry>& es, double width) {
  return static_cast<double>(legend_rows(es, width).size()) * kLegendRow + 10;
}
void draw_legend(Canvas& canvas, const std::vector<LegendEntry>& es, Box box) {
  using S = LegendEntry::Symbol;
  canvas.begin_panel(box);
  double y = box.y0 + 6;
  for (const auto& row : legend_rows(es, box.x1 - box.x0)) {
    double x = box.x0 + 8;
    for (const LegendEntry* e : row) {
      const double cy = y + kLegendRow / 2, x1 = x + kLegendSymbol;
      const Vec2d tl{x, cy - 6};
      switch (e->symbol) {
        case S::dashed_outline: canvas.rect(tl, kLegendSymbol, 12, Style{"#ef6c00", "none", 1.0, true}); break;
        case S::filled_moved: canvas.rect(tl, kLegendSymbol, 12, Style{"#ef6c00", kMoved, 1.0, false, 0.8}); break;
        case S::filled_object: canvas.rect(tl, kLegendSymbol, 12, Style{"#1565c0", kObject, 1.0, false, 0.8}); break;
        case S::filled_fixed: canvas.rect(tl, kLegendSymbol, 12, Style{"#424242", kFixed, 1.0, false, 0.8}); break;
        case S::filled_support: canvas.rect(tl, kLegendSymbol, 12, Style{"#424242", kSupport, 1.0, false, 0.8}); break;
        case S::finger: canvas.circle({x + kLegendSymbol / 2, cy}, 6, Style{kFinger, "none", 1.5}); break;
        case S::contact: canvas.circle({x + kLegendSymbol / 2, cy}, 3.5, Style{"none", kContact}); break;
        case S::arrow: canvas.arrow({x, cy}, {x1, cy}, Style{kArrow, "none", 2.0}); break;
      }
      canvas.text({x1 + 6, cy + 4}, e->text, kLegendFont, Anchor::start);
      x += legend_entry_width(*e);
    }
    y += kLegendRow;
  }
  canvas.end_panel();
}

std::vector<Vec2d> placed(const Body& b, const Pose2d& p) {
  std::vector<Vec2d> out;
  for (Vec2d v : b.polygon) out.push_back(p.apply(v));
  return out;
}

// A shape in the table frame [mm], placed into its panel at render time.
struct Shape {
  enum class Kind { polygon, circle, arrow, dot, text };
  Kind kind = Kind::polygon;
  std::vector<Vec2d> points;  // polygon vertices; circle/dot/text: [centre]; arrow: [from, to]
  double radius = 0;          // circle, dot [mm]
  std::string fill = "none";
  std::string stroke = "#000000";
  bool dashed = false;
  std::string text;
};
struct Panel {
  std::string title;
  std::vector<Shape> shapes;
};

Shape poly(std::vector<Vec2d> pts, const std::string& fill, const std::string& stroke, bool dashed = false) {
  return {Shape::Kind::polygon, std::move(pts), 0, fill, stroke, dashed, {}};
}
Shape circle(Vec2d c, double r, const std::string& stroke, bool dashed = false) {
  return {Shape::Kind::circle, {c}, r, "none", stroke, dashed, {}};
}
Shape text(Vec2d at, std::string t) { return {Shape::Kind::text, {at}, 0, "none", "#000000", false, std::move(t)}; }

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

Canvas plan_canvas(const Scene& scene, const Plan& plan) {
  std::vector<Panel> panels;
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
      grow(placed(*body, m.pre));  // the slide starts there: its arrow stays in the view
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
      arrow.stroke = kArrow;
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
    panels.push_back(std::move(panel));
  }
  Panel last;
  last.title = plan.solved ? "assembled" : fmt::format("infeasible: {}", plan.reason.value_or(""));
  bodies(last, "");
  panels.push_back(std::move(last));
  const double pad = 0.05 * std::max(xmax - xmin, ymax - ymin) + 2 * r;
  xmin -= pad, ymin -= pad, xmax += pad, ymax += pad;

  const int cols = std::min<int>(3, static_cast<int>(panels.size()));
  const int rows = (static_cast<int>(panels.size()) + cols - 1) / cols;
  const double w = xmax - xmin, h = ymax - ymin;
  const double scale = kPanelSize / std::max(w, h);  // [px per mm]
  // A panel is at least kMinPanelWidth wide (room for its title); the view is centred in it.
  const double pw = std::max(w * scale, kMinPanelWidth), ph = h * scale + kTitleHeight;
  const double view_dx = (pw - w * scale) / 2;
  const std::vector<LegendEntry> legend = legend_entries();
  const double legend_h = legend_height(legend, cols * pw);
  Canvas canvas(cols * pw, rows * ph + legend_h);
  std::vector<Box> taken;  // text boxes placed so far (labels must not overlap)
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const double ox = static_cast<double>(k % cols) * pw, oy = static_cast<double>(k / cols) * ph;
    // Table frame [mm] -> panel pixels, y up.
    auto X = [&](Vec2d p) { return Vec2d{ox + view_dx + (p.x - xmin) * scale, oy + kTitleHeight + (ymax - p.y) * scale}; };
    const Box panel_box{ox, oy, ox + pw, oy + ph};
    canvas.begin_panel(panel_box);
    canvas.rect({ox, oy}, pw, ph, Style{"#cccccc"});
    // The title in one line: smaller type, then cut with "...", until it fits.
    {
      std::string title = panels[k].title;
      double fs = 14;
      const Vec2d at{ox + 6, oy + 17};
      while (text_box(at, title, fs, Anchor::start).x1 > ox + pw - 4) {
        if (fs > 10) fs -= 1;
        else if (title.size() > 4) title = title.substr(0, title.size() - 4) + "...";
        else break;
      }
      canvas.text(at, title, fs, Anchor::start);
      taken.push_back(text_box(at, title, fs, Anchor::start));
    }
    std::vector<const Shape*> labels;
    // What labels keep off as well (not a layout error when they cannot): the
    // slide arrows, the fingers and the contact dots of this panel [px].
    std::vector<Box> marks;
    const auto mark = [&](Vec2d a, Vec2d b, double grow_px) {
      marks.push_back({std::min(a.x, b.x) - grow_px, std::min(a.y, b.y) - grow_px, std::max(a.x, b.x) + grow_px,
                       std::max(a.y, b.y) + grow_px});
    };
    for (const Shape& sh : panels[k].shapes) {
      if (sh.kind == Shape::Kind::arrow) mark(X(sh.points[0]), X(sh.points[1]), 4);
      if (sh.kind == Shape::Kind::circle || sh.kind == Shape::Kind::dot) {
        const double rp = std::max(3.0, sh.radius * scale);
        mark(X(sh.points[0]), X(sh.points[0]), rp);
      }
    }
    for (const Shape& sh : panels[k].shapes) {
      switch (sh.kind) {
        case Shape::Kind::polygon: {
          std::vector<Vec2d> pts;
          for (Vec2d p : sh.points) pts.push_back(X(p));
          canvas.polygon(std::move(pts), Style{sh.stroke, sh.fill, 1.0, sh.dashed, 0.8});
          break;
        }
        case Shape::Kind::circle:
          canvas.circle(X(sh.points[0]), sh.radius * scale, Style{sh.stroke, "none", 1.5, sh.dashed});
          break;
        case Shape::Kind::dot:
          canvas.circle(X(sh.points[0]), std::max(3.0, sh.radius * scale), Style{"none", sh.fill});
          break;
        case Shape::Kind::arrow:
          canvas.arrow(X(sh.points[0]), X(sh.points[1]), Style{sh.stroke, "none", 2.0});
          break;
        case Shape::Kind::text:
          labels.push_back(&sh);  // placed after the shapes, clear of each other
          break;
      }
    }
    // Labels: at the body's centroid if that is free, else the nearest free
    // spot on rings around it, inside the panel below the title.
    const Box room{ox + 2, oy + kTitleHeight, ox + pw - 2, oy + ph - 2};
    for (const Shape* sh : labels) {
      const Vec2d c = X(sh->points[0]) + Vec2d{0, 4};
      bool placed_ok = false;
      for (int pass = 0; pass < 2 && !placed_ok; ++pass) {  // clear of the marks first, then of labels only
      for (double fs : {11.0, 9.0}) {
        for (int ring = 0; ring <= 12 && !placed_ok; ++ring) {
          const int n = ring == 0 ? 1 : 8 + 4 * ring;
          for (int j = 0; j < n && !placed_ok; ++j) {
            const double a = 2 * std::numbers::pi * j / n + (ring % 2) * 0.3;
            const Vec2d at = c + Vec2d{std::cos(a) * 9.0 * ring, -std::sin(a) * 6.0 * ring};
            const Box b = text_box(at, sh->text, fs, Anchor::middle);
            if (!b.inside(room)) continue;
            if (std::any_of(taken.begin(), taken.end(), [&](const Box& t) { return t.overlaps(b); })) continue;
            if (pass == 0 && (ring > 6 || std::any_of(marks.begin(), marks.end(), [&](const Box& t) { return t.overlaps(b); })))
              continue;
            canvas.text(at, sh->text, fs, Anchor::middle);
            taken.push_back(b);
            placed_ok = true;
          }
        }
        if (placed_ok) break;
      }
      }
      if (!placed_ok) {
        // No free spot: drawn where it belongs (layout_problems reports it).
        canvas.text(c, sh->text, 9.0, Anchor::middle);
        taken.push_back(text_box(c, sh->text, 9.0, Anchor::middle));
      }
    }
    canvas.end_panel();
  }
  draw_legend(canvas, legend, {0, rows * ph, cols * pw, rows * ph + legend_h});
  return canvas;
}

}  // namespace jig::draw
