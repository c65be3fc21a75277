// Iso-lines of a bilinear field by marching squares, and the raster reference (iso_contour.hpp).
#include "jig/vision/iso_contour.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <opencv2/imgproc.hpp>

#include "jig/core/assert.hpp"
#include "detect_steps.hpp"

namespace jig::vision {

double loop_area(const Loop& p) {
  double a = 0;
  for (std::size_t i = 0, n = p.size(); i < n; ++i) a += p[i].cross(p[(i + 1) % n]);
  return 0.5 * a;
}

float bilinear_sample(const cv::Mat& f, double x, double y) {
  x = std::clamp(x, 0.0, static_cast<double>(f.cols - 1));
  y = std::clamp(y, 0.0, static_cast<double>(f.rows - 1));
  const int x0 = std::min(static_cast<int>(x), f.cols - 2 < 0 ? 0 : f.cols - 2);
  const int y0 = std::min(static_cast<int>(y), f.rows - 2 < 0 ? 0 : f.rows - 2);
  const int x1 = std::min(x0 + 1, f.cols - 1), y1 = std::min(y0 + 1, f.rows - 1);
  const double ax = x - x0, ay = y - y0;
  const float* r0 = f.ptr<float>(y0);
  const float* r1 = f.ptr<float>(y1);
  return static_cast<float>((1 - ay) * ((1 - ax) * r0[x0] + ax * r0[x1]) + ay * ((1 - ax) * r1[x0] + ax * r1[x1]));
}

namespace {

// The samples on a grid with a ring of one outside sample around the field:
// sample (X, Y), X in [-1, W], Y in [-1, H], at index (Y + 1) * stride + X + 1.
// Edge ids: 2 * index for the edge to (X + 1, Y), 2 * index + 1 for the edge to (X, Y + 1).
struct Tracer {
  int w = 0, h = 0, stride = 0;
  std::vector<std::uint8_t> state;  // 0 outside and allowed, 1 inside, 2 forced outside (ring or not allowed)
  std::vector<float> v;             // f - level at allowed samples
  std::vector<std::int32_t> succ;   // per edge: the edge the iso-line leaves its cell by (-1: none)
  std::vector<std::int32_t> extra;  // per edge: index in `extras` of a point after its crossing, or -1
  std::vector<Vec2d> extras;        // where the outline follows a pixel edge inside the cell (a forced corner)
  std::vector<std::int32_t> starts; // edges with a successor, in scan order
  std::vector<std::uint8_t> inside; // state == 1

  void reset(const cv::Mat& f, float level, const cv::Mat& allowed) {
    w = f.cols, h = f.rows, stride = w + 2;
    const std::size_t n = static_cast<std::size_t>(stride) * static_cast<std::size_t>(h + 2);
    state.assign(n, 2);
    inside.assign(n, 0);  // 1 where inside: trace_cells skips 8 cells at a time where all their corners agree
    v.resize(n);
    succ.resize(2 * n);   // written before read: only the edges in `starts` are read
    extra.resize(2 * n);  // likewise (link() sets it for each start)
    extras.clear();
    starts.clear();
    for (int y = 0; y < h; ++y) {
      const float* fr = f.ptr<float>(y);
      const std::uint8_t* ar = allowed.empty() ? nullptr : allowed.ptr<std::uint8_t>(y);
      std::uint8_t* s = &state[static_cast<std::size_t>((y + 1) * stride + 1)];
      float* vr = &v[static_cast<std::size_t>((y + 1) * stride + 1)];
      std::uint8_t* in = &inside[static_cast<std::size_t>((y + 1) * stride + 1)];
      for (int x = 0; x < w; ++x) {
        vr[x] = fr[x] - level;  // also where not allowed: the interpolation up to the pixel edge uses it
        s[x] = (ar && !ar[x]) ? 2 : vr[x] > 0 ? 1 : 0;
        in[x] = s[x] == 1;
      }
    }
    // The ring repeats the nearest sample (the clamped bilinear field of the reference).
    auto ring = [&](int x, int y) {
      v[static_cast<std::size_t>(y * stride + x)] = v[static_cast<std::size_t>((std::clamp(y, 1, h)) * stride + std::clamp(x, 1, w))];
    };
    for (int y = 1; y <= h; ++y) ring(0, y), ring(w + 1, y);
    for (int x = 0; x < w + 2; ++x) ring(x, 0), ring(x, h + 1);
  }

  Vec2d pos(int i) const { return {static_cast<double>(i % stride - 1), static_cast<double>(i / stride - 1)}; }

  // The crossing on edge `e` and whether it is cut at the pixel edge (by a forced sample).
  Vec2d crossing(std::int32_t e, bool* cut) const {
    const int a = e >> 1, b = (e & 1) ? a + stride : a + 1;
    const int p = state[static_cast<std::size_t>(a)] == 1 ? a : b, q = p == a ? b : a;  // p inside, q outside
    const float vp = v[static_cast<std::size_t>(p)], vq = v[static_cast<std::size_t>(q)];
    double t;
    *cut = false;
    if (state[static_cast<std::size_t>(q)] == 2) {  // the region ends at the pixel edge, t = 0.5, at the latest
      t = vq <= 0 ? static_cast<double>(vp) / (static_cast<double>(vp) - vq) : 1.0;
      if (t >= 0.5) t = 0.5, *cut = true;
    } else {
      t = static_cast<double>(vp) / (static_cast<double>(vp) - vq);  // vp > 0 >= vq
    }
    return pos(p) + (pos(q) - pos(p)) * t;
  }

  // f - level at the midpoint of edge e.
  double mid_value(std::int32_t e) const {
    const int a = e >> 1, b = (e & 1) ? a + stride : a + 1;
    return 0.5 * (static_cast<double>(v[static_cast<std::size_t>(a)]) + v[static_cast<std::size_t>(b)]);
  }

  // The outline crosses cell `cell` (its corner a) from edge `from` to edge `to`. Where a
  // crossing is cut at a pixel edge, the outline follows that pixel edge (the line from the
  // edge's midpoint to the cell centre, along which f is linear) up to the iso-line, or
  // to the centre when f stays above the level there (then on to the other crossing).
  void link(int cell, std::int32_t from, std::int32_t to) {
    succ[static_cast<std::size_t>(from)] = to;
    extra[static_cast<std::size_t>(from)] = -1;
    starts.push_back(from);
    bool c0 = false, c1 = false;
    const Vec2d p0 = crossing(from, &c0), p1 = crossing(to, &c1);
    const int a = cell;
    if (!c0 && !c1) {
      // The iso-line bends inside the cell (a hyperbola): add its point on the chord's
      // perpendicular bisector when it is more than kBend from the chord. f is quadratic
      // along that line: g(s) = g0 + g1 s + g2 s^2, in the cell's coordinates (u, w).
      constexpr double kBend = 0.02;  // [px]
      const Vec2d o = pos(a), m = (p0 + p1) * 0.5 - o, d = p1 - p0;
      const double len = d.norm();
      if (len == 0) return;
      const Vec2d n{-d.y / len, d.x / len};
      const double va = v[static_cast<std::size_t>(a)], vb = v[static_cast<std::size_t>(a + 1)],
                   vc = v[static_cast<std::size_t>(a + stride + 1)], vd = v[static_cast<std::size_t>(a + stride)];
      const double B = vb - va, C = vd - va, D = va - vb + vc - vd;
      const double g0 = va + B * m.x + C * m.y + D * m.x * m.y, g1 = B * n.x + C * n.y + D * (m.x * n.y + m.y * n.x),
                   g2 = D * n.x * n.y;
      double best = 1e9;
      auto consider = [&](double t) {
        const Vec2d q = m + n * t;
        if (q.x >= 0 && q.x <= 1 && q.y >= 0 && q.y <= 1 && std::abs(t) < std::abs(best)) best = t;
      };
      if (std::abs(g2) < 1e-12) {
        if (g1 != 0) consider(-g0 / g1);
      } else if (const double disc = g1 * g1 - 4 * g2 * g0; disc >= 0) {
        const double r = std::sqrt(disc);
        consider((-g1 + r) / (2 * g2));
        consider((-g1 - r) / (2 * g2));
      }
      if (std::abs(best) > kBend && std::abs(best) < 1) {
        extra[static_cast<std::size_t>(from)] = static_cast<std::int32_t>(extras.size());
        extras.push_back(o + m + n * best);
      }
      return;
    }
    const Vec2d centre = pos(a) + Vec2d{0.5, 0.5};
    Vec2d q = centre;
    if (!(c0 && c1)) {
      // The pixel edge through the cut crossing m runs across the cell to the opposite
      // edge's midpoint m2; past the centre it is still a pixel edge of a forced sample
      // only when the corner beyond (q2) is forced too.
      const std::int32_t e = c0 ? from : to;
      const Vec2d m = c0 ? p0 : p1;
      const int ea = e >> 1, eb = (e & 1) ? ea + stride : ea + 1;
      const int off = (e & 1) ? (ea == a ? 1 : -1) : (ea == a ? stride : -stride);
      const int forced = state[static_cast<std::size_t>(ea)] == 2 ? ea : eb;
      const double gm = mid_value(e), gm2 = mid_value(2 * (ea + off) + (e & 1));
      double t = gm2 < 0 ? gm / (gm - gm2) : 2.0;
      if (t > 0.5 && state[static_cast<std::size_t>(forced + off)] != 2) t = 0.5;
      t = std::min(t, 1.0);
      q = m + (pos(ea + off) - pos(ea)) * t;  // m2 - m
      if (q == (c0 ? p1 : p0)) return;
    } else if (std::abs(p0.x - p1.x) > 0.49 && std::abs(p0.y - p1.y) > 0.49) {
      // two cut crossings on adjacent edges: around the corner at the centre
    } else {
      return;  // opposite edges: the straight line through the centre is the pixel edge
    }
    extra[static_cast<std::size_t>(from)] = static_cast<std::int32_t>(extras.size());
    extras.push_back(q);
  }

  // Every cell whose corners differ, in scan order; with `skip`, 8 cells at a time past
  // those whose 18 corners are all inside or all outside (every_cell: the reference).
  void trace_cells(bool skip) {
    constexpr std::uint64_t kAllInside = 0x0101010101010101ull;
    for (int Y = -1; Y < h; ++Y)
      for (int X = -1; X < w; ++X) {
        const int a = (Y + 1) * stride + X + 1, b = a + 1, c = a + stride + 1, d = a + stride;
        if (skip && X + 1 + 8 <= w + 1) {
          std::uint64_t t0, t1, b0, b1;
          std::memcpy(&t0, &inside[static_cast<std::size_t>(a)], 8);
          std::memcpy(&t1, &inside[static_cast<std::size_t>(b)], 8);
          std::memcpy(&b0, &inside[static_cast<std::size_t>(d)], 8);
          std::memcpy(&b1, &inside[static_cast<std::size_t>(c)], 8);
          if ((t0 | t1 | b0 | b1) == 0 || (t0 & t1 & b0 & b1) == kAllInside) {
            X += 7;  // cells X .. X + 7 have no crossing
            continue;
          }
        }
        const int corner[4] = {a, b, c, d};
        int code = 0;
        for (int k = 0; k < 4; ++k) code |= (state[static_cast<std::size_t>(corner[k])] == 1) << k;
        if (code == 0 || code == 15) continue;
        // Edges in the cell's cyclic order a -> b -> c -> d: top, right, bottom, left.
        const std::int32_t edge[4] = {2 * a, 2 * b + 1, 2 * d, 2 * a + 1};
        auto in = [&](int k) { return (code >> (k & 3)) & 1; };
        if (code == 5 || code == 10) {  // a saddle: two inside corners on a diagonal
          bool forced = false;
          for (int k = 0; k < 4; ++k) forced |= state[static_cast<std::size_t>(corner[k])] == 2;
          const double va = v[static_cast<std::size_t>(a)], vb = v[static_cast<std::size_t>(b)],
                       vc = v[static_cast<std::size_t>(c)], vd = v[static_cast<std::size_t>(d)];
          // Bilinear saddle value (va vc - vb vd) / (va + vc - vb - vd) > 0: the inside corners join.
          const bool joined = !forced && (code == 5 ? va * vc > vb * vd : vb * vd > va * vc);
          for (int k = 0; k < 4; ++k)
            if (in(k) && !in(k + 1)) {  // edge k leaves the inside
              if (joined)
                link(a, edge[k], edge[(k + 1) & 3]);  // around the outside corner k + 1
              else
                link(a, edge[k], edge[(k + 3) & 3]);  // around the inside corner k
            }
          continue;
        }
        int from = -1, to = -1;
        for (int k = 0; k < 4; ++k) {
          if (in(k) && !in(k + 1)) from = k;
          if (!in(k) && in(k + 1)) to = k;
        }
        link(a, edge[from], edge[to]);
      }
  }

  static constexpr double kSamePoint = 1e-9;  // [px] consecutive points closer are one
  static void push(Loop& loop, Vec2d p) {
    if (loop.empty()) return loop.push_back(p);
    const Vec2d d = p - loop.back();
    // hypot >= max(|dx|, |dy|) (faithfully rounded): the norm only for the rare short step.
    if (std::abs(d.x) >= kSamePoint || std::abs(d.y) >= kSamePoint || d.norm() >= kSamePoint) loop.push_back(p);
  }

  std::vector<Loop> loops() {
    std::vector<Loop> out;
    for (const std::int32_t s : starts) {
      if (succ[static_cast<std::size_t>(s)] < 0) continue;  // already traced
      Loop loop;
      std::int32_t e = s;
      do {
        bool cut = false;
        const Vec2d p = crossing(e, &cut);
        push(loop, p);
        const std::int32_t next = succ[static_cast<std::size_t>(e)];
        JIG_ASSERT(next >= 0, "iso_loops: an open chain of crossings");
        if (const std::int32_t x = extra[static_cast<std::size_t>(e)]; x >= 0) push(loop, extras[static_cast<std::size_t>(x)]);
        succ[static_cast<std::size_t>(e)] = -1;
        e = next;
      } while (e != s);
      while (loop.size() > 1 && (loop.front() - loop.back()).norm() < kSamePoint) loop.pop_back();
      if (loop.size() >= 3) out.push_back(std::move(loop));
    }
    return out;
  }
};

}  // namespace

namespace {
std::vector<Loop> trace(const cv::Mat& f, float level, const cv::Mat& allowed, bool skip) {
  JIG_ASSERT(f.type() == CV_32F, "iso_loops: f must be CV_32F");
  JIG_ASSERT(allowed.empty() || (allowed.type() == CV_8U && allowed.size() == f.size()), "iso_loops: allowed CV_8U of f's size");
  thread_local Tracer t;
  t.reset(f, level, allowed);
  t.trace_cells(skip);
  return t.loops();
}
}  // namespace

std::vector<Loop> iso_loops(const cv::Mat& f, float level, const cv::Mat& allowed) { return trace(f, level, allowed, true); }

namespace detail {
std::vector<Loop> iso_loops_every_cell(const cv::Mat& f, float level, const cv::Mat& allowed) {
  return trace(f, level, allowed, false);
}
}  // namespace detail

std::vector<Loop> iso_loops_raster(const cv::Mat& f, float level, const cv::Mat& allowed, int upsample) {
  JIG_ASSERT(f.type() == CV_32F && upsample >= 1, "iso_loops_raster: f CV_32F, upsample >= 1");
  JIG_ASSERT(allowed.empty() || (allowed.type() == CV_8U && allowed.size() == f.size()), "iso_loops: allowed CV_8U of f's size");
  const int U = upsample;
  cv::Mat bin(f.rows * U, f.cols * U, CV_8U);
  for (int y = 0; y < bin.rows; ++y) {
    uchar* row = bin.ptr<uchar>(y);
    const double sy = (y + 0.5) / U - 0.5;
    const uchar* a = allowed.empty() ? nullptr : allowed.ptr<uchar>(y / U);
    for (int x = 0; x < bin.cols; ++x)
      row[x] = ((!a || a[x / U]) && bilinear_sample(f, (x + 0.5) / U - 0.5, sy) > level) ? 255 : 0;
  }
  std::vector<std::vector<cv::Point>> cs;
  std::vector<cv::Vec4i> hierarchy;
  cv::findContours(bin, cs, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);
  std::vector<Loop> out;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    Loop loop;
    for (const auto& q : cs[i]) loop.push_back({(q.x + 0.5) / U - 0.5, (q.y + 0.5) / U - 0.5});
    const bool hole = hierarchy[i][3] >= 0;
    if ((loop_area(loop) < 0) != hole) std::reverse(loop.begin(), loop.end());
    out.push_back(std::move(loop));
  }
  return out;
}

}  // namespace jig::vision
