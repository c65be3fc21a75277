#include "jig/pair/figure.hpp"

#include <fmt/core.h>

#include <algorithm>

namespace jig::pair {
namespace {

constexpr double kPanel = 300;   // [px] panel side
constexpr double kMargin = 14;   // [px]
constexpr double kTitle = 34;    // [px] room for two lines of text above a panel
const char* const kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22"};

struct Box {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  void add(Vec2d p) { x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y); }
};

// Maps table mm (y up) into a panel at `left` (y down), fitting `box`.
struct View {
  Box box;
  double left = 0, top = 0, scale = 1;
  View(const Box& b, double l, double t) : box(b), left(l), top(t) {
    const double w = std::max(b.x1 - b.x0, 1e-9), h = std::max(b.y1 - b.y0, 1e-9);
    scale = (kPanel - 2 * kMargin) / std::max(w, h);
  }
  Vec2d operator()(Vec2d p) const {
    return {left + kMargin + (p.x - box.x0) * scale, top + kPanel - kMargin - (p.y - box.y0) * scale};
  }
  std::vector<Vec2d> ring(const std::vector<Vec2d>& r) const {
    std::vector<Vec2d> out;
    for (Vec2d p : r) out.push_back((*this)(p));
    return out;
  }
};

Vec2d mean(const std::vector<Vec2d>& r) {
  Vec2d m{0, 0};
  for (Vec2d p : r) m = m + p;
  return m * (1.0 / static_cast<double>(std::max<std::size_t>(1, r.size())));
}

}  // namespace

draw::Canvas pair_figure(const std::vector<Body>& objects, const std::vector<Proposal>& proposals, const std::string& title,
                         std::size_t max_panels) {
  const std::size_t n = std::min(proposals.size(), max_panels);
  draw::Canvas c(kPanel * static_cast<double>(n + 1), kPanel + kTitle);
  // Panel 0: the objects as given, each with its id.
  Box all;
  for (const Body& b : objects)
    for (Vec2d p : b.polygon) all.add(p);
  const View v0(all, 0, kTitle);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const std::string col = kColours[i % std::size(kColours)];
    c.polygon(v0.ring(objects[i].polygon), {col, col, 1.0, false, 0.25});
    c.text(v0(mean(objects[i].polygon)), objects[i].id, 11, draw::Anchor::middle, "#000000");
  }
  c.text({6, 14}, title.empty() ? fmt::format("{} objects", objects.size()) : title, 12, draw::Anchor::start);
  auto find = [&](const std::string& id) -> const Body* {
    for (const Body& b : objects)
      if (b.id == id) return &b;
    return nullptr;
  };
  for (std::size_t k = 0; k < n; ++k) {
    const Proposal& p = proposals[k];
    const Body *a = find(p.a), *b = find(p.b);
    const double left = kPanel * static_cast<double>(k + 1);
    c.line({left, kTitle}, {left, kPanel + kTitle}, {"#cccccc", "none", 1.0});
    c.text({left + 6, 14}, fmt::format("{}. a={} b={} ({})", k + 1, p.a, p.b, to_string(p.kind)), 11, draw::Anchor::start);
    c.text({left + 6, 28}, fmt::format("score {:.3g}{}", p.score, p.kind == ProposalKind::mate ? fmt::format(", contact {:.1f} mm", p.contact) : ""),
           11, draw::Anchor::start);
    if (a == nullptr || b == nullptr) continue;
    std::vector<Vec2d> bp;
    for (Vec2d q : b->polygon) bp.push_back(p.relative.apply(q));
    Box box;
    for (Vec2d q : a->polygon) box.add(q);
    for (Vec2d q : bp) box.add(q);
    const View v(box, left, kTitle);
    c.polygon(v.ring(a->polygon), {"#1f77b4", "#1f77b4", 1.0, false, 0.3});
    c.polygon(v.ring(bp), {"#ff7f0e", "#ff7f0e", 1.0, p.kind == ProposalKind::insertion_guess, 0.3});
    c.text(v(mean(a->polygon)), "a", 11);
    c.text(v(mean(bp)), "b", 11);
  }
  return c;
}

}  // namespace jig::pair
