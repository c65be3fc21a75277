// detect()'s steps and their references (detect_steps.hpp).
#include "detect_steps.hpp"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "buffers.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace jig::vision::detail {

namespace {

int find_root(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    i = parent[static_cast<std::size_t>(i)];
  }
  return i;
}

// Union-find over the runs (the smaller index the root): each run joined with the
// 8-connected runs of the row above ([c, d) touches [a, b) when c <= b and d >= a).
void join_runs(const RowRuns& rr, std::vector<int>& parent) {
  parent.resize(rr.runs.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (int y = 1; y < rr.height; ++y) {
    int j = rr.start[static_cast<std::size_t>(y) - 1];
    const int j1 = rr.start[static_cast<std::size_t>(y)];
    for (int i = j1; i < rr.start[static_cast<std::size_t>(y) + 1]; ++i) {
      const auto [a, b] = rr.runs[static_cast<std::size_t>(i)];
      while (j < j1 && rr.runs[static_cast<std::size_t>(j)].second < a) ++j;  // ends left of a - 1
      for (int k = j; k < j1 && rr.runs[static_cast<std::size_t>(k)].first <= b; ++k) {
        const int ra = find_root(parent, i), rb = find_root(parent, k);
        if (ra != rb) parent[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
      }
    }
  }
}

}  // namespace

std::vector<int> component_areas(const cv::Mat& mask) {
  thread_local RowRuns rr;
  thread_local std::vector<int> parent, area_of_root;
  row_runs(mask, rr);
  join_runs(rr, parent);
  area_of_root.assign(rr.runs.size(), 0);
  for (std::size_t i = 0; i < rr.runs.size(); ++i)
    area_of_root[static_cast<std::size_t>(find_root(parent, static_cast<int>(i)))] += rr.runs[i].second - rr.runs[i].first;
  std::vector<int> out;
  for (std::size_t i = 0; i < rr.runs.size(); ++i)
    if (parent[i] == static_cast<int>(i)) out.push_back(area_of_root[i]);
  return out;
}

std::vector<int> component_areas_reference(const cv::Mat& mask) {
  cv::Mat lab;
  const int m = cv::connectedComponents(mask, lab, 8, CV_32S, cv::CCL_BBDT);
  std::vector<int> area(static_cast<std::size_t>(std::max(1, m)), 0);
  for (int y = 0; y < lab.rows; ++y)
    for (int x = 0; x < lab.cols; ++x) ++area[static_cast<std::size_t>(lab.at<int>(y, x))];
  return {area.begin() + 1, area.end()};
}

std::vector<ComponentStats> label_components(const cv::Mat& fg, cv::Mat& labels, const cv::Mat& edge,
                                             std::vector<char>* at_edge, const RowRuns* fg_runs) {
  CV_Assert(fg.type() == CV_8U);
  CV_Assert(edge.empty() || (edge.type() == CV_8U && edge.size() == fg.size()));
  reuse(labels, fg.size(), CV_32S);
  // The foreground's row runs, joined (union-find, the smaller index the root) with the
  // 8-connected runs of the row above.
  thread_local RowRuns own;
  thread_local std::vector<int> parent;
  if (!fg_runs) row_runs(fg, own);
  const RowRuns& rr = fg_runs ? *fg_runs : own;
  CV_Assert(rr.width == fg.cols && rr.height == fg.rows);
  const std::size_t nr = rr.runs.size();
  join_runs(rr, parent);
  auto find = [&](int i) { return find_root(parent, i); };
  // cv::CCL_BBDT's numbering: components in the order of their first 2x2 block (pairs of rows,
  // pairs of columns) in raster order, where BBDT makes each component's first provisional label.
  thread_local std::vector<int> comp_of, order;
  thread_local std::vector<std::pair<int, int>> first;  // per root: (block row, block column) of its first block
  comp_of.assign(nr, -1);
  first.clear();
  order.clear();
  for (int y = 0; y < fg.rows; ++y)
    for (int i = rr.start[static_cast<std::size_t>(y)]; i < rr.start[static_cast<std::size_t>(y) + 1]; ++i) {
      const int r = find(i);
      const std::pair<int, int> key{y >> 1, rr.runs[static_cast<std::size_t>(i)].first >> 1};
      if (comp_of[static_cast<std::size_t>(r)] < 0) {
        comp_of[static_cast<std::size_t>(r)] = static_cast<int>(first.size());
        first.push_back(key);
      } else if (key < first[static_cast<std::size_t>(comp_of[static_cast<std::size_t>(r)])]) {
        first[static_cast<std::size_t>(comp_of[static_cast<std::size_t>(r)])] = key;
      }
    }
  const int n = static_cast<int>(first.size());
  order.resize(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return first[static_cast<std::size_t>(a)] < first[static_cast<std::size_t>(b)]; });
  thread_local std::vector<int> label_of;  // per component index: its label
  label_of.resize(static_cast<std::size_t>(n));
  for (int l = 0; l < n; ++l) label_of[static_cast<std::size_t>(order[static_cast<std::size_t>(l)])] = l + 1;
  struct Acc {
    int left = INT_MAX, top = INT_MAX, right = -1, bottom = -1, area = 0;
    std::uint64_t sx = 0, sy = 0;  // exact sums, as connectedComponentsWithStats' integrals
  };
  std::vector<Acc> acc(static_cast<std::size_t>(n));
  if (at_edge) at_edge->assign(static_cast<std::size_t>(n) + 1, 0);
  for (int y = 0; y < fg.rows; ++y) {
    int* lab = labels.ptr<int>(y);
    std::memset(lab, 0, sizeof(int) * static_cast<std::size_t>(fg.cols));
    const unsigned char* e = edge.empty() ? nullptr : edge.ptr<unsigned char>(y);
    for (int i = rr.start[static_cast<std::size_t>(y)]; i < rr.start[static_cast<std::size_t>(y) + 1]; ++i) {
      const auto [a, b] = rr.runs[static_cast<std::size_t>(i)];
      const int l = label_of[static_cast<std::size_t>(comp_of[static_cast<std::size_t>(find(i))])];
      std::fill(lab + a, lab + b, l);
      Acc& s = acc[static_cast<std::size_t>(l - 1)];
      s.left = std::min(s.left, a);
      s.right = std::max(s.right, b - 1);
      s.top = std::min(s.top, y);
      s.bottom = std::max(s.bottom, y);
      const int len = b - a;
      s.area += len;
      s.sx += static_cast<std::uint64_t>(a + b - 1) * static_cast<std::uint64_t>(len) / 2;  // a + ... + (b - 1)
      s.sy += static_cast<std::uint64_t>(y) * static_cast<std::uint64_t>(len);
      if (e && !(*at_edge)[static_cast<std::size_t>(l)])
        for (int x = a; x < b; ++x)
          if (e[x]) {
            (*at_edge)[static_cast<std::size_t>(l)] = 1;
            break;
          }
    }
  }
  std::vector<ComponentStats> out(acc.size());
  for (std::size_t i = 0; i < acc.size(); ++i) {
    const Acc& a = acc[i];
    out[i] = {a.left, a.top, a.right - a.left + 1, a.bottom - a.top + 1, a.area,
              {static_cast<double>(a.sx) / a.area, static_cast<double>(a.sy) / a.area}};
  }
  return out;
}

std::vector<ComponentStats> label_components_reference(const cv::Mat& fg, cv::Mat& labels) {
  cv::Mat stats, centroids;
  const int n = cv::connectedComponentsWithStats(fg, labels, stats, centroids, 8, CV_32S, cv::CCL_BBDT);
  std::vector<ComponentStats> out;
  for (int l = 1; l < n; ++l)
    out.push_back({stats.at<int>(l, cv::CC_STAT_LEFT), stats.at<int>(l, cv::CC_STAT_TOP), stats.at<int>(l, cv::CC_STAT_WIDTH),
                   stats.at<int>(l, cv::CC_STAT_HEIGHT), stats.at<int>(l, cv::CC_STAT_AREA),
                   {centroids.at<double>(l, 0), centroids.at<double>(l, 1)}});
  return out;
}

cv::Point farthest_inside(const cv::Mat& inside) {
  CV_Assert(inside.type() == CV_8U);
  const int W = inside.cols, H = inside.rows;
  if (W == 0 || H == 0) return {-1, -1};
  // g: vertical distance [px] to the nearest outside pixel in the column (beyond the
  // image is outside), by a downward and an upward pass.
  thread_local std::vector<int> g;
  g.resize(static_cast<std::size_t>(W) * static_cast<std::size_t>(H));
  auto G = [&](int x, int y) -> int& { return g[static_cast<std::size_t>(y) * static_cast<std::size_t>(W) + static_cast<std::size_t>(x)]; };
  for (int y = 0; y < H; ++y) {
    const unsigned char* m = inside.ptr<unsigned char>(y);
    int* row = &G(0, y);
    if (y == 0)
      for (int x = 0; x < W; ++x) row[x] = m[x] ? 1 : 0;
    else {
      const int* above = &G(0, y - 1);
      for (int x = 0; x < W; ++x) row[x] = m[x] ? above[x] + 1 : 0;
    }
  }
  for (int x = 0; x < W; ++x) G(x, H - 1) = std::min(G(x, H - 1), 1);  // beyond the last row is outside
  for (int y = H - 2; y >= 0; --y) {
    const int* below = &G(0, y + 1);
    int* row = &G(0, y);
    for (int x = 0; x < W; ++x) row[x] = std::min(row[x], below[x] + 1);
  }
  // The rows' runs of inside pixels: in run [a, b) the horizontal distance to the outside
  // (beyond the image included) is min(x - a + 1, b - x).
  thread_local RowRuns rr;
  row_runs(inside, rr);
  auto bound = [&](int x, int a, int b, const int* row) { return std::min({row[x], x - a + 1, b - x}); };
  // Upper bound per row: max over x of min(g, horizontal distance).
  thread_local std::vector<int> ub;
  ub.assign(static_cast<std::size_t>(H), 0);
  for (int y = 0; y < H; ++y) {
    const int* row = &G(0, y);
    int best = 0;
    for (int i = rr.start[static_cast<std::size_t>(y)]; i < rr.start[static_cast<std::size_t>(y) + 1]; ++i) {
      const auto [a, b] = rr.runs[static_cast<std::size_t>(i)];
      for (int x = a; x < b; ++x) best = std::max(best, bound(x, a, b, row));
    }
    ub[static_cast<std::size_t>(y)] = best;
  }
  thread_local std::vector<int> order;
  order.resize(static_cast<std::size_t>(H));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const int ua = ub[static_cast<std::size_t>(a)], ubb = ub[static_cast<std::size_t>(b)];
    return ua != ubb ? ua > ubb : a < b;
  });
  // The distance as cv::distanceTransform gives it: the float square root of the squared distance.
  auto key = [](long long d2) { return std::sqrt(static_cast<float>(d2)); };
  // The exact squared distance of pixel x of a row: min over the columns i of (x - i)^2 + g(i)^2,
  // the two outside columns beyond the image (i = -1, W) included (what the lower envelope of
  // those parabolas, Felzenszwalb and Huttenlocher's algorithm, gave for every pixel of the row).
  // Only the pixels whose own bound p = min(g, horizontal distance) can still beat the best are
  // evaluated, over the columns |x - i| < p (the others give at least p^2, which is at least the
  // distance: the outside pixel p away gives p^2; the columns beyond the image are at least p
  // away): along a long object every row's ridge holds nearly the best distance, so rows are not
  // pruned, pixels are.
  float best_key = -1;
  int best_x = -1, best_y = -1, p_min = 0;
  for (const int y : order) {
    const int u = ub[static_cast<std::size_t>(y)];
    if (u == 0) break;
    const float uk = key(static_cast<long long>(u) * u);
    if (uk < best_key || (uk == best_key && y > best_y)) break;  // the rows after have no larger bound
    const int* row = &G(0, y);
    for (int r = rr.start[static_cast<std::size_t>(y)]; r < rr.start[static_cast<std::size_t>(y) + 1]; ++r) {
      const auto [a, b] = rr.runs[static_cast<std::size_t>(r)];
      for (int x = a; x < b; ++x) {
        const int p = bound(x, a, b, row);
        if (p < p_min) continue;  // key(p^2) < best_key
        const float pk = key(static_cast<long long>(p) * p);
        if (pk < best_key || (pk == best_key && (y > best_y || (y == best_y && x > best_x)))) continue;  // cannot win
        long long d2 = static_cast<long long>(p) * p;
        const int i0 = std::max(0, x - p + 1), i1 = std::min(W - 1, x + p - 1);
        for (int i = i0; i <= i1; ++i) {
          const long long dx = x - i, gi = row[i];
          d2 = std::min(d2, dx * dx + gi * gi);
        }
        const float kq = key(d2);
        if (kq > best_key || (kq == best_key && (y < best_y || (y == best_y && x < best_x)))) {
          best_key = kq, best_x = x, best_y = y;
          p_min = std::max(0, static_cast<int>(best_key) - 1);  // the least p with key(p^2) >= best_key
          while (key(static_cast<long long>(p_min) * p_min) < best_key) ++p_min;
        }
      }
    }
  }
  return {best_x, best_y};
}

cv::Point farthest_inside_reference(const cv::Mat& inside) {
  cv::Mat pad;
  cv::copyMakeBorder(cv::Mat(inside != 0), pad, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  cv::Mat dist;
  cv::distanceTransform(pad, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  double mx = 0;
  cv::Point at;
  cv::minMaxLoc(dist, nullptr, &mx, nullptr, &at);
  if (mx <= 0) return {-1, -1};
  return {at.x - 1, at.y - 1};
}

namespace {

// Float bits mapped so that unsigned order is float order.
inline std::uint32_t ordered_bits(float v) {
  std::uint32_t u;
  std::memcpy(&u, &v, 4);
  return (u & 0x80000000u) ? ~u : (u | 0x80000000u);
}
inline float from_ordered_bits(std::uint32_t k) {
  const std::uint32_t u = (k & 0x80000000u) ? (k & 0x7fffffffu) : ~k;
  float v;
  std::memcpy(&v, &u, 4);
  return v;
}

}  // namespace

float masked_median(const cv::Mat& f, const cv::Mat& mask) {
  CV_Assert(f.type() == CV_32F && mask.type() == CV_8U && f.size() == mask.size());
  thread_local std::vector<std::uint32_t> keys;
  keys.clear();
  std::uint32_t lo = ~std::uint32_t{0}, hi = 0;
  for (int y = 0; y < f.rows; ++y) {
    const float* a = f.ptr<float>(y);
    const unsigned char* m = mask.ptr<unsigned char>(y);
    for (int x = 0; x < f.cols; ++x) {
      if (x + 8 <= f.cols) {  // 8 mask pixels at a time where none is set (a ring is thin)
        std::uint64_t w;
        std::memcpy(&w, m + x, 8);
        if (w == 0) {
          x += 7;
          continue;
        }
      }
      if (m[x]) {
        const std::uint32_t k = ordered_bits(a[x]);
        keys.push_back(k);
        lo = std::min(lo, k);
        hi = std::max(hi, k);
      }
    }
  }
  if (keys.empty()) return 0.0f;
  std::size_t k = keys.size() / 2, n = keys.size();
  // Radix selection on the bits below the keys' common prefix (bits above `top` are the same in
  // all), 11 bits a pass from the top, each pass keeping the bucket that holds rank k, until
  // one key or no bit is left (then the keys left are equal).
  int top = lo == hi ? -1 : 31 - __builtin_clz(lo ^ hi);
  std::array<std::uint32_t, 2048> hist;
  while (top >= 0 && n > 1) {
    const int sh = std::max(0, top - 10);
    const std::uint32_t mk = (2u << (top - sh)) - 1;  // top - sh + 1 bits
    std::fill(hist.begin(), hist.begin() + mk + 1, 0u);
    for (std::size_t i = 0; i < n; ++i) ++hist[(keys[i] >> sh) & mk];
    std::uint32_t b = 0;
    while (k >= hist[b]) k -= hist[b++];
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (((keys[i] >> sh) & mk) == b) keys[m++] = keys[i];
    n = m;
    top = sh - 1;
  }
  return from_ordered_bits(keys[k]);
}

namespace {

// Half-widths of the rows of the disk kernel of radius r (row dy + r for dy in [-r, r]):
// OpenCV's MORPH_ELLIPSE kernel, each of whose rows is one run centred on the anchor column.
const std::vector<int>& disk_half_widths(int r) {
  CV_Assert(r >= 0 && r <= 100);
  thread_local std::vector<std::vector<int>> cache;
  if (cache.size() <= static_cast<std::size_t>(r)) cache.resize(static_cast<std::size_t>(r) + 1);
  std::vector<int>& w = cache[static_cast<std::size_t>(r)];
  if (w.empty()) {
    const cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * r + 1, 2 * r + 1});
    for (int y = 0; y < k.rows; ++y) {
      const unsigned char* row = k.ptr<unsigned char>(y);
      int first = -1, last = -1;
      for (int x = 0; x < k.cols; ++x)
        if (row[x]) {
          if (first < 0) first = x;
          last = x;
        }
      // One centred run a row (what the fill below assumes); checked, not hoped for.
      CV_Assert(first >= 0 && first + last == 2 * r);
      for (int x = first; x <= last; ++x) CV_Assert(row[x]);
      w.push_back(r - first);
    }
  }
  return w;
}

}  // namespace

namespace {

// The first x in [x, W) where (p[x] != 0) == set, else W: 16 pixels at a time (SSE2).
inline int next_with(const unsigned char* p, int x, int W, bool set) {
#if defined(__SSE2__)
  const __m128i zero = _mm_setzero_si128();
  for (; x + 16 <= W; x += 16) {
    const unsigned zeros = static_cast<unsigned>(
        _mm_movemask_epi8(_mm_cmpeq_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + x)), zero)));
    const unsigned hit = set ? zeros ^ 0xffffu : zeros;
    if (hit) return x + __builtin_ctz(hit);
  }
#endif
  while (x < W && (p[x] != 0) != set) ++x;
  return x;
}

}  // namespace

void row_runs(const cv::Mat& src, RowRuns& out) {
  CV_Assert(src.type() == CV_8U);
  const int W = src.cols, H = src.rows;
  out.width = W;
  out.height = H;
  out.runs.clear();
  out.start.assign(static_cast<std::size_t>(H) + 1, 0);
  for (int y = 0; y < H; ++y) {
    out.start[static_cast<std::size_t>(y)] = static_cast<int>(out.runs.size());
    const unsigned char* p = src.ptr<unsigned char>(y);
    for (int x = next_with(p, 0, W, true); x < W; x = next_with(p, x, W, true)) {
      const int a = x;
      x = next_with(p, x, W, false);
      out.runs.emplace_back(a, x);
    }
  }
  out.start[static_cast<std::size_t>(H)] = static_cast<int>(out.runs.size());
}

void complement_runs(const RowRuns& in, RowRuns& out) {
  out.width = in.width;
  out.height = in.height;
  out.runs.clear();
  out.start.assign(static_cast<std::size_t>(in.height) + 1, 0);
  for (int y = 0; y < in.height; ++y) {
    out.start[static_cast<std::size_t>(y)] = static_cast<int>(out.runs.size());
    int x = 0;
    for (int i = in.start[static_cast<std::size_t>(y)]; i < in.start[static_cast<std::size_t>(y) + 1]; ++i) {
      const auto [a, b] = in.runs[static_cast<std::size_t>(i)];
      if (a > x) out.runs.emplace_back(x, a);
      x = b;
    }
    if (x < in.width) out.runs.emplace_back(x, in.width);
  }
  out.start[static_cast<std::size_t>(in.height)] = static_cast<int>(out.runs.size());
}

void fill_dilation(const RowRuns& runs, cv::Mat& dst, int r, bool invert) {
  const int W = runs.width, H = runs.height;
  CV_Assert(dst.type() == CV_8U && dst.cols == W && dst.rows == H && dst.isContinuous());
  const std::vector<int>& hw = disk_half_widths(r);
  const unsigned char on = invert ? 0 : 255;
  std::memset(dst.data, invert ? 255 : 0, static_cast<std::size_t>(W) * static_cast<std::size_t>(H));
  for (int y = 0; y < H; ++y) {  // source row y reaches the output rows y - dy
    const int b0 = runs.start[static_cast<std::size_t>(y)], b1 = runs.start[static_cast<std::size_t>(y) + 1];
    if (b0 == b1) continue;
    for (int dy = -r; dy <= r; ++dy) {
      const int Y = y - dy;
      if (Y < 0 || Y >= H) continue;
      const int w = hw[static_cast<std::size_t>(dy + r)];
      unsigned char* o = dst.ptr<unsigned char>(Y);
      for (int i = b0; i < b1; ++i) {
        const int lo = std::max(0, runs.runs[static_cast<std::size_t>(i)].first - w);
        const int hi = std::min(W, runs.runs[static_cast<std::size_t>(i)].second + w);
        std::memset(o + lo, on, static_cast<std::size_t>(hi - lo));
      }
    }
  }
}

void erode_runs(const RowRuns& rr, int r, RowRuns& out) {
  const int W = rr.width, H = rr.height;
  const std::vector<int>& hw = disk_half_widths(r);
  out.width = W;
  out.height = H;
  out.runs.clear();
  out.start.assign(static_cast<std::size_t>(H) + 1, 0);
  // Outside the image counts as inside: a run reaching the left or right edge goes on beyond it.
  constexpr int kFar = INT_MAX / 4;
  thread_local std::vector<std::pair<int, int>> cur, next;
  for (int Y = 0; Y < H; ++Y) {
    out.start[static_cast<std::size_t>(Y)] = static_cast<int>(out.runs.size());
    // The row's kernel rows' runs, each shrunk by its half-width, intersected (rows beyond
    // the image: all inside).
    cur.clear();
    const int y0 = std::max(0, Y - r), y1 = std::min(H - 1, Y + r);
    for (int y = y0; y <= y1; ++y) {
      const int w = hw[static_cast<std::size_t>(y - Y + r)];
      next.clear();
      std::size_t j = 0;
      for (int i = rr.start[static_cast<std::size_t>(y)]; i < rr.start[static_cast<std::size_t>(y) + 1]; ++i) {
        int a = rr.runs[static_cast<std::size_t>(i)].first, b = rr.runs[static_cast<std::size_t>(i)].second;
        a = a == 0 ? -kFar : a + w;
        b = b == W ? kFar : b - w;
        if (a >= b) continue;
        if (y == y0) {
          next.emplace_back(a, b);
          continue;
        }
        // Intersect [a, b) with the sorted disjoint intervals of cur.
        while (j < cur.size() && cur[j].second <= a) ++j;
        for (std::size_t k = j; k < cur.size() && cur[k].first < b; ++k) {
          const int lo = std::max(a, cur[k].first), hi = std::min(b, cur[k].second);
          if (lo < hi) next.emplace_back(lo, hi);
        }
      }
      std::swap(cur, next);
      if (cur.empty()) break;
    }
    for (const auto& [a, b] : cur) {
      const int lo = std::max(0, a), hi = std::min(W, b);
      if (lo < hi) out.runs.emplace_back(lo, hi);
    }
  }
  out.start[static_cast<std::size_t>(H)] = static_cast<int>(out.runs.size());
}

void dilate_runs(const RowRuns& rr, int r, RowRuns& out) {
  const int W = rr.width, H = rr.height;
  const std::vector<int>& hw = disk_half_widths(r);
  out.width = W;
  out.height = H;
  out.runs.clear();
  out.start.assign(static_cast<std::size_t>(H) + 1, 0);
  thread_local std::vector<std::pair<int, int>> cur;
  for (int Y = 0; Y < H; ++Y) {
    out.start[static_cast<std::size_t>(Y)] = static_cast<int>(out.runs.size());
    // The kernel rows' runs widened by their half-widths, sorted and merged where they touch.
    cur.clear();
    for (int y = std::max(0, Y - r); y <= std::min(H - 1, Y + r); ++y) {
      const int w = hw[static_cast<std::size_t>(y - Y + r)];
      for (int i = rr.start[static_cast<std::size_t>(y)]; i < rr.start[static_cast<std::size_t>(y) + 1]; ++i)
        cur.emplace_back(std::max(0, rr.runs[static_cast<std::size_t>(i)].first - w),
                         std::min(W, rr.runs[static_cast<std::size_t>(i)].second + w));
    }
    std::sort(cur.begin(), cur.end());
    for (const auto& [a, b] : cur) {
      if (out.runs.size() > static_cast<std::size_t>(out.start[static_cast<std::size_t>(Y)]) && a <= out.runs.back().second)
        out.runs.back().second = std::max(out.runs.back().second, b);
      else
        out.runs.emplace_back(a, b);
    }
  }
  out.start[static_cast<std::size_t>(H)] = static_cast<int>(out.runs.size());
}

namespace {
// src's row runs through `op` (dilate_runs or erode_runs) into dst.
void disk_on_runs(const cv::Mat& src, cv::Mat& dst, int r, void (*op)(const RowRuns&, int, RowRuns&)) {
  thread_local RowRuns runs, result;
  row_runs(src, runs);
  CV_Assert(dst.data != src.data);
  op(runs, r, result);
  fill_dilation(result, dst, 0, false);
}
}  // namespace

void dilate_disk(const cv::Mat& src, cv::Mat& dst, int r) { disk_on_runs(src, dst, r, dilate_runs); }
void erode_disk(const cv::Mat& src, cv::Mat& dst, int r) { disk_on_runs(src, dst, r, erode_runs); }

void dilate_disk_reference(const cv::Mat& src, cv::Mat& dst, int r) {
  cv::dilate(src, dst, cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * r + 1, 2 * r + 1}));
}
void erode_disk_reference(const cv::Mat& src, cv::Mat& dst, int r) {
  cv::erode(src, dst, cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * r + 1, 2 * r + 1}));
}

float masked_median_reference(const cv::Mat& f, const cv::Mat& mask) {
  std::vector<float> v;
  for (int y = 0; y < f.rows; ++y) {
    const float* a = f.ptr<float>(y);
    const unsigned char* m = mask.ptr<unsigned char>(y);
    for (int x = 0; x < f.cols; ++x)
      if (m[x]) v.push_back(a[x]);
  }
  if (v.empty()) return 0.0f;
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace jig::vision::detail
