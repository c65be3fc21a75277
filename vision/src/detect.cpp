#include "jig/vision/detect.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "jig/core/error.hpp"
#include "jig/geometry/simplify.hpp"
#include "jig/vision/image_io.hpp"
#include "jig/vision/iso_contour.hpp"
#include "buffers.hpp"
#include "detect_steps.hpp"

namespace jig::vision {
namespace {

// Accumulates wall time per phase into Detection::timings_ms.
class PhaseClock {
 public:
  explicit PhaseClock(Detection& d) : d_(d), t_(std::chrono::steady_clock::now()) {}
  void lap(const char* phase) {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - t_).count();
    t_ = now;
    for (auto& [name, v] : d_.timings_ms)
      if (name == phase) {
        v += ms;
        return;
      }
    d_.timings_ms.emplace_back(phase, ms);
  }

 private:
  Detection& d_;
  std::chrono::steady_clock::time_point t_;
};

constexpr int kRoiPad = 7;              // [px] around a component's box
constexpr int kInnerErode = 2;          // [px] inside the edge: object level
constexpr int kRingNear = 3;            // [px] background ring, from ...
constexpr int kRingFar = 6;             // [px] ... to
constexpr int kAllowedDilate = 4;       // [px] the iso-line may leave the component by this much
constexpr double kRefineRange = 0.6;    // [px] search for the iso-line along the normal
constexpr double kRefineStep = 0.1;     // [px]
constexpr int kMergeErode = 3;          // [px] erosion that splits touching objects at a neck
constexpr double kMergePartFraction = 0.15;  // each split part at least this fraction of the component
constexpr double kNeckRatio = 0.5;      // waist narrower than half its depth: touching objects
constexpr double kNeckMinDepth = 4.0;   // [px] defects shallower than this are noise
constexpr double kIsoCoverage = 0.85;   // the iso-region's main piece must hold this much of the object
constexpr double kPreDecimatePx = 0.05; // [px] at least this decimation before CGAL ...
constexpr double kPreDecimateFraction = 0.5;  // ... or this fraction of the mm tolerance


Vec2d centroid_of(const std::vector<Vec2d>& p) {
  double a = 0, cx = 0, cy = 0;
  for (std::size_t i = 0, n = p.size(); i < n; ++i) {
    const Vec2d u = p[i], v = p[(i + 1) % n];
    const double c = u.cross(v);
    a += c;
    cx += (u.x + v.x) * c;
    cy += (u.y + v.y) * c;
  }
  if (a == 0) return p.empty() ? Vec2d{} : p[0];
  return {cx / (3 * a), cy / (3 * a)};
}

// The pixel of component `label` farthest from its outside (exact L2 distance in its
// box, the box edge counting as outside), from its mask `comp` on `roi` (which holds box).
Vec2d inside_pixel(const cv::Mat& comp, const cv::Rect& roi, const cv::Rect& box) {
  const cv::Point at = detail::farthest_inside(comp(box - roi.tl()));
  return {static_cast<double>(box.x + at.x), static_cast<double>(box.y + at.y)};
}

// Scratch buffers of one object's steps (grown as needed, kept by the Detector).
struct ObjectScratch {
  cv::Mat comp, others, bg, f, inner, near, far, grown, allowed, ring, tmp;
  detail::RowRuns comp_runs, comp_gaps;  // comp's row runs and their complement
};

// A detection's buffers: the image-sized ones (reused when the caller no longer holds the
// last Detection's foreground and labels, see detail::reuse) and the objects' scratch.
struct Buffers {
  cv::Mat fg, tmp, labels;
  detail::RowRuns runs, runs2;  // the foreground's row runs
  ObjectScratch s;
};

// Largest external contour of a binary image.
std::vector<cv::Point> largest_contour(const cv::Mat& bin) {
  std::vector<std::vector<cv::Point>> cs;
  cv::findContours(bin, cs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  std::vector<cv::Point> best;
  double best_a = -1;
  for (auto& c : cs) {
    const double a = cv::contourArea(c) + static_cast<double>(c.size()) * 1e-3;
    if (a > best_a) {
      best_a = a;
      best = std::move(c);
    }
  }
  return best;
}

// Sub-pixel contour of component `label` [image px], traced by `tracer`: comp, others and
// bg are the component's, the other components' and the background's masks on `roi`.
std::vector<Vec2d> subpixel_contour(const cv::Mat& bgr, const cv::Mat& comp, const cv::Mat& others, const cv::Mat& bg,
                                    const cv::Rect& roi, const BackgroundModel& model, ContourTracer tracer, int U,
                                    double shadow_floor, ObjectScratch& s) {
  using detail::view;
  const cv::Size sz = roi.size();
  cv::Mat inner = view(s.inner, sz, CV_8U), near = view(s.near, sz, CV_8U), far = view(s.far, sz, CV_8U),
          others_grown = view(s.grown, sz, CV_8U), allowed = view(s.allowed, sz, CV_8U), ring = view(s.ring, sz, CV_8U);
  // cv::erode / cv::dilate by disk(r), from the component's row runs (detail::dilate_disk).
  detail::fill_dilation(s.comp_gaps, inner, kInnerErode, true);
  const cv::Mat& inner_used = cv::countNonZero(inner) < 5 ? comp : inner;
  detail::fill_dilation(s.comp_runs, near, kRingNear, false);
  detail::fill_dilation(s.comp_runs, far, kRingFar, false);
  detail::dilate_disk(others, others_grown, 1);
  detail::fill_dilation(s.comp_runs, allowed, kAllowedDilate, false);
  // The field where it is read: within `far` (the ring, the allowed region and one pixel
  // around it); everywhere for the raster reference, which samples around its band.
  cv::Mat f = view(s.f, sz, CV_32F);
  if (tracer == ContourTracer::marching_squares)
    model.distance(bgr, roi, shadow_floor, f, far);
  else
    model.distance(bgr, roi, shadow_floor, f);
  int ring_n = 0;
  for (int y = 0; y < sz.height; ++y) {
    const uchar *fa = far.ptr<uchar>(y), *ne = near.ptr<uchar>(y), *b = bg.ptr<uchar>(y), *og = others_grown.ptr<uchar>(y);
    uchar *r = ring.ptr<uchar>(y), *al = allowed.ptr<uchar>(y);
    for (int x = 0; x < sz.width; ++x) {
      r[x] = (fa[x] & ~ne[x] & b[x]) ? 255 : 0;  // far & ~near & (lab == 0)
      ring_n += r[x] != 0;
      al[x] = al[x] & static_cast<uchar>(~og[x]);
    }
  }
  const float level_obj = detail::masked_median(f, inner_used);
  const float level_bg = ring_n > 0 ? detail::masked_median(f, ring) : 0.0f;
  const float level = 0.5f * (level_obj + level_bg);
  auto above_level = [&]() {  // countNonZero(comp & (f > level))
    double n = 0;
    for (int y = 0; y < sz.height; ++y) {
      const uchar* c = comp.ptr<uchar>(y);
      const float* fr = f.ptr<float>(y);
      for (int x = 0; x < sz.width; ++x) n += (c[x] && fr[x] > level) ? 1 : 0;
    }
    return n;
  };

  if (tracer == ContourTracer::marching_squares) {
    const std::vector<Loop> loops = iso_loops(f, level, allowed);
    const Loop* best = nullptr;
    double best_a = 0;
    for (const Loop& l : loops)
      if (const double a = loop_area(l); a > best_a) best_a = a, best = &l;  // the largest outer boundary
    if (!best) return {};
    if (best_a < kIsoCoverage * above_level()) return {};  // as below
    // Reversed: the orientation of cv::findContours' outer contours (negative shoelace area, y down), as the raster's.
    std::vector<Vec2d> out(best->rbegin(), best->rend());
    for (auto& p : out) p = p + Vec2d{static_cast<double>(roi.x), static_cast<double>(roi.y)};
    return out;
  }

  // (f > level) on the U-times finer grid of the bilinear f. Only pixels with both
  // states among their 3x3 neighbours can change inside (a bilinear value is a convex
  // combination of the 4 nearest centres), so only that band is interpolated.
  const cv::Mat b0 = (f > level) & allowed;
  cv::Mat hi, lo, bin;
  cv::dilate(b0, hi, cv::Mat());
  cv::erode(b0, lo, cv::Mat());
  cv::resize(b0, bin, {}, U, U, cv::INTER_NEAREST);
  for (int y = 0; y < f.rows; ++y) {
    const uchar* h = hi.ptr<uchar>(y);
    const uchar* l = lo.ptr<uchar>(y);
    const uchar* a = allowed.ptr<uchar>(y);
    for (int x = 0; x < f.cols; ++x) {
      if (h[x] == l[x]) continue;
      for (int j = 0; j < U; ++j) {
        uchar* row = bin.ptr<uchar>(y * U + j);
        const double sy = (y * U + j + 0.5) / U - 0.5;
        for (int i = 0; i < U; ++i)
          row[x * U + i] = (a[x] && bilinear_sample(f, (x * U + i + 0.5) / U - 0.5, sy) > level) ? 255 : 0;
      }
    }
  }
  const auto c = largest_contour(bin);
  if (c.size() < 3) return {};
  // Textured or many-coloured objects break into pieces at the mid level: then
  // the iso-line is not the object's outline, and the caller uses the mask's.
  if (cv::contourArea(c) / (U * U) < kIsoCoverage * above_level()) return {};
  std::vector<Vec2d> pts;
  pts.reserve(c.size());
  for (const auto& q : c) pts.push_back({(q.x + 0.5) / U - 0.5, (q.y + 0.5) / U - 0.5});  // ROI px
  // Move each point onto the iso-line of the bilinear field, along the contour normal.
  const std::size_t n = pts.size();
  const std::size_t k = std::min<std::size_t>(2, n / 4);
  std::vector<Vec2d> out(n);
  const int steps = static_cast<int>(std::lround(2 * kRefineRange / kRefineStep));
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2d t = pts[(i + k) % n] - pts[(i + n - k) % n];
    const double len = t.norm();
    out[i] = pts[i];
    if (len == 0 || k == 0) continue;
    const Vec2d nn{t.y / len, -t.x / len};
    double best = 1e9;
    double prev_s = -kRefineRange;
    double prev_g = bilinear_sample(f, pts[i].x + nn.x * prev_s, pts[i].y + nn.y * prev_s) - level;
    for (int j = 1; j <= steps; ++j) {
      const double s = -kRefineRange + j * kRefineStep;
      const double g = bilinear_sample(f, pts[i].x + nn.x * s, pts[i].y + nn.y * s) - level;
      if ((prev_g <= 0) != (g <= 0)) {
        const double z = prev_s + (s - prev_s) * prev_g / (prev_g - g);
        if (std::abs(z) < std::abs(best)) best = z;
      }
      prev_s = s;
      prev_g = g;
    }
    if (std::abs(best) <= kRefineRange) out[i] = pts[i] + nn * best;
  }
  for (auto& p : out) p = p + Vec2d{static_cast<double>(roi.x), static_cast<double>(roi.y)};
  return out;
}

// Two convexity defects facing each other across a short cut (a waist, as where
// two convex objects touch): cut length / smaller depth; large when there is none.
double neck_ratio(const std::vector<Vec2d>& outline) {
  std::vector<cv::Point> c;
  for (const auto& p : outline) {
    const cv::Point q(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
    if (c.empty() || q != c.back()) c.push_back(q);
  }
  while (c.size() > 1 && c.front() == c.back()) c.pop_back();
  if (c.size() < 8) return 1e9;
  std::vector<int> hull;
  cv::convexHull(c, hull, false, false);
  if (hull.size() < 4) return 1e9;
  std::sort(hull.begin(), hull.end());  // convexityDefects wants a monotonic hull
  std::vector<cv::Vec4i> defects;
  try {
    cv::convexityDefects(c, hull, defects);
  } catch (const cv::Exception&) {
    return 1e9;  // self-touching pixel contours can upset OpenCV; no warning then
  }
  std::vector<std::pair<cv::Point, double>> deep;
  for (const auto& d : defects)
    if (d[3] / 256.0 >= kNeckMinDepth) deep.emplace_back(c[static_cast<std::size_t>(d[2])], d[3] / 256.0);
  double best = 1e9;
  for (std::size_t i = 0; i < deep.size(); ++i)
    for (std::size_t j = i + 1; j < deep.size(); ++j) {
      const cv::Point e = deep[i].first - deep[j].first;
      best = std::min(best, std::hypot(e.x, e.y) / std::min(deep[i].second, deep[j].second));
    }
  return best;
}

// Whole-pixel outline from the component's mask on roi (findContours may change its input: a copy).
std::vector<Vec2d> pixel_contour(const cv::Mat& comp, const cv::Rect& roi) {
  const auto c = largest_contour(comp.clone());
  std::vector<Vec2d> out;
  for (const auto& q : c) out.push_back({static_cast<double>(q.x + roi.x), static_cast<double>(q.y + roi.y)});
  return out;
}

std::vector<Vec2d> decimate(const std::vector<Vec2d>& pts, double eps) {
  if (pts.size() < 8 || eps <= 0) return pts;
  std::vector<cv::Point2f> in, out;
  in.reserve(pts.size());
  for (const auto& p : pts) in.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
  cv::approxPolyDP(in, out, eps, true);
  if (out.size() < 3) return pts;
  std::vector<Vec2d> r;
  for (const auto& p : out) r.push_back({p.x, p.y});
  return r;
}

// Polygon in mm from a pixel contour; empty when no simple polygon results.
std::vector<Vec2d> to_polygon_mm(const std::vector<Vec2d>& contour, const calib::Calibration& calib, double tol) {
  // Decimate in pixels well inside the tolerance first: CGAL's simplification then has few points.
  const double mm_px = contour.empty() ? 1.0 : calib.mm_per_px(contour.front());
  const double pre = std::max(kPreDecimatePx, kPreDecimateFraction * tol / mm_px);
  for (double eps : {pre, 0.0}) {
    std::vector<Vec2d> mm;
    for (const auto& p : decimate(contour, eps)) mm.push_back(calib.to_table(p));
    try {
      return simplify_polygon(mm, tol);
    } catch (const InvalidPolygon&) {
      // try again without decimation, then give up (caller warns)
    }
  }
  return {};
}

}  // namespace

std::vector<Vec2d> contour_normals(const std::vector<Vec2d>& c, const cv::Mat& mask, NormalSource source) {
  const std::size_t n = c.size();
  std::vector<Vec2d> out(n);
  if (n < 3) return out;
  if (source == NormalSource::mask_gradient) {
    CV_Assert(mask.type() == CV_8U);
    // The smoothed mask and its gradients on the thread's pools (a component's ROI each call:
    // fresh buffers of that size cost page faults every time).
    thread_local cv::Mat pool_m, pool_gx, pool_gy;
    cv::Mat m = detail::view(pool_m, mask.size(), CV_32F), gx = detail::view(pool_gx, mask.size(), CV_32F),
            gy = detail::view(pool_gy, mask.size(), CV_32F);
    mask.convertTo(m, CV_32F, 1.0 / 255.0);
    cv::GaussianBlur(m, m, {0, 0}, 1.5);
    cv::Sobel(m, gx, CV_32F, 1, 0, 3);
    cv::Sobel(m, gy, CV_32F, 0, 1, 3);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2d g{bilinear_sample(gx, c[i].x, c[i].y), bilinear_sample(gy, c[i].x, c[i].y)};
      const double l = g.norm();
      out[i] = l > 0 ? g * (-1.0 / l) : Vec2d{};  // the mask decreases outwards
    }
    return out;
  }
  // Polygon: outward edge normals averaged at each vertex (orientation from the signed area).
  const double sgn = loop_area(c) > 0 ? 1.0 : -1.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2d e0 = c[i] - c[(i + n - 1) % n], e1 = c[(i + 1) % n] - c[i];
    auto outward = [&](Vec2d e) {
      const double l = e.norm();
      return l > 0 ? Vec2d{e.y, -e.x} * (sgn / l) : Vec2d{};
    };
    const Vec2d s = outward(e0) + outward(e1);
    const double l = s.norm();
    out[i] = l > 0 ? s * (1.0 / l) : outward(e1);
  }
  return out;
}

struct Detector::Impl {
  std::optional<BackgroundModel> owned;  // the Detector's copy (vision::detect() borrows the caller's)
  const BackgroundModel& model;
  std::optional<calib::Calibration> cal;
  DetectParams p;
  double shadow_floor = 1.0;
  std::vector<unsigned char> table;  // the foreground decision per colour bin
  cv::Mat region;                    // CV_8U 255/0, or empty
  bool region_from_model = false;
  cv::Mat near_outside;              // pixels next to the region's outside (8-neighbours)
  Buffers own;
  // The Detector's own buffers; vision::detect()'s are its thread's (kept between calls: fresh
  // image-sized buffers cost page faults on every call, and detail::reuse never overwrites a
  // Detection the caller still holds).
  Buffers& buf;
  cv::Mat &fg, &tmp, &labels;
  ObjectScratch& s;

  static Buffers& thread_buffers() {
    thread_local Buffers b;
    return b;
  }

  Impl(const BackgroundModel& m, const calib::Calibration* c, const DetectParams& params, bool copy)
      : owned(copy ? std::optional<BackgroundModel>(m) : std::nullopt),
        model(copy ? *owned : m),
        p(params),
        buf(copy ? own : thread_buffers()),
        fg(buf.fg),
        tmp(buf.tmp),
        labels(buf.labels),
        s(buf.s) {
    if (c) cal = *c;
    if (p.upsample < 1 || p.upsample > 8) throw InputError(fmt::format("upsample {} not in [1, 8]", p.upsample));
    if (!(p.threshold_sigma > 0 && p.threshold_sigma <= kMaxThresholdSigma))
      throw InputError(fmt::format("threshold {} sigma: must be in (0, {}] (kMaxThresholdSigma)", p.threshold_sigma,
                                   kMaxThresholdSigma));
    for (const auto& [name, r] : {std::pair{"open", p.open_radius}, std::pair{"close", p.close_radius}})
      if (r < 0 || r > kMaxMorphologyRadius)
        throw InputError(fmt::format("{} radius {} px: must be in 0..{} (kMaxMorphologyRadius)", name, r,
                                     kMaxMorphologyRadius));
    if (!(p.simplify_mm >= 0 && p.simplify_mm <= kMaxSimplifyMm))
      throw InputError(fmt::format("simplify tolerance {} mm: must be in [0, {}] mm (kMaxSimplifyMm)", p.simplify_mm,
                                   kMaxSimplifyMm));
    for (const auto& [name, a] : {std::pair{"min area", p.min_area_px}, std::pair{"max area", p.max_area_px}})
      if (!(a >= 0 && a <= kMaxAreaPx))
        throw InputError(fmt::format("{} {} px: must be in [0, {:g}] px (kMaxAreaPx)", name, a, kMaxAreaPx));
    shadow_floor = p.shadow_floor < 0 ? model.default_shadow_floor() : p.shadow_floor;
    if (!(shadow_floor > 0 && shadow_floor <= 1))
      throw InputError(fmt::format("shadow floor {}: must be in (0, 1] (the darkest a shadow leaves the sheet; 1: no shadows)",
                                   p.shadow_floor));
    table = model.foreground_table(p.threshold_sigma, shadow_floor);
    if (!p.region.empty()) {
      cv::Mat g = p.region;
      if (g.channels() != 1) cv::cvtColor(p.region, g, cv::COLOR_BGR2GRAY);
      region = g != 0;
    } else if (p.use_model_mask && !model.mask().empty()) {
      region = model.mask();
      region_from_model = true;
    }
    if (!region.empty()) cv::dilate(region == 0, near_outside, cv::Mat());
    p.region.release();  // kept as `region`
  }

  Detection run(const cv::Mat& bgr_in);
  void object(const cv::Mat& bgr, Detection& det, PhaseClock& clock, int l, const detail::ComponentStats& st, bool edge,
              int& small);
};

Detection Detector::Impl::run(const cv::Mat& bgr_in) {
  const cv::Mat bgr = to_bgr(bgr_in, "image");
  if (!region.empty() && region.size() != bgr.size()) {
    if (region_from_model)
      throw InputError(fmt::format("the background model's mask is {}x{} (learnt with --mask), the image is {}x{}",
                                   region.cols, region.rows, bgr.cols, bgr.rows));
    throw InputError(fmt::format("region mask is {}x{}, the image is {}x{}", region.cols, region.rows, bgr.cols, bgr.rows));
  }
  Detection det;
  det.shadow_floor = shadow_floor;
  det.region = region;
  PhaseClock clock(det);
  model.foreground(bgr, table, fg);
  clock.lap("foreground");
  if (!region.empty()) cv::bitwise_and(fg, region, fg);
  // Opening then closing (cv::morphologyEx's erode-dilate and dilate-erode by disk(r)) on the
  // foreground's row runs (detail::erode_runs, dilate_runs: the foreground is sparse), written once.
  detail::RowRuns& runs = buf.runs;
  bool runs_are_fg = false;  // runs still describe fg (then the labelling reuses them)
  if (p.open_radius > 0 || p.close_radius > 0) {
    detail::RowRuns& other = buf.runs2;
    detail::row_runs(fg, runs);
    if (p.open_radius > 0) {
      detail::erode_runs(runs, p.open_radius, other);
      detail::dilate_runs(other, p.open_radius, runs);
    }
    if (p.close_radius > 0) {
      detail::dilate_runs(runs, p.close_radius, other);
      detail::erode_runs(other, p.close_radius, runs);
    }
    detail::fill_dilation(runs, fg, 0, false);
    runs_are_fg = true;
  }
  if (!region.empty()) cv::bitwise_and(fg, region, fg), runs_are_fg = false;  // closing may reach past the region's edge
  if (p.fill_holes) {
    runs_are_fg = false;
    // Background reachable from the border stays; everything else is object.
    cv::Mat pad;
    cv::copyMakeBorder(fg, pad, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
    cv::floodFill(pad, cv::Point(0, 0), cv::Scalar(128));
    cv::compare(pad(cv::Rect(1, 1, fg.cols, fg.rows)), 128, fg, cv::CMP_NE);
  }
  det.foreground = fg;
  clock.lap("morphology");
  // Components touching the region's outside (8-neighbours) are flagged in the same pass.
  std::vector<char> at_region_edge;
  const std::vector<detail::ComponentStats> stats =
      detail::label_components(fg, labels, near_outside, &at_region_edge, runs_are_fg ? &runs : nullptr);
  det.labels = labels;
  clock.lap("components");
  if (stats.empty()) {
    det.warnings.push_back("no objects: no foreground in the image (nothing differs from the background model)");
    return det;
  }
  int small = 0;
  for (int l = 1; l <= static_cast<int>(stats.size()); ++l)
    object(bgr, det, clock, l, stats[static_cast<std::size_t>(l - 1)],
           !at_region_edge.empty() && at_region_edge[static_cast<std::size_t>(l)], small);
  if (small > 0 && det.objects.empty())
    det.warnings.push_back(fmt::format("no objects: {} foreground specks, all smaller than {:.0f} px", small, p.min_area_px));
  return det;
}

void Detector::Impl::object(const cv::Mat& bgr, Detection& det, PhaseClock& clock, int l, const detail::ComponentStats& st,
                            bool at_region_edge, int& small) {
  const double max_area = p.max_area_px > 0 ? p.max_area_px : 0.25 * bgr.total();
  const double area = st.area;
  const cv::Rect box(st.left, st.top, st.width, st.height);
  const Vec2d c = st.centroid;
  if (area < p.min_area_px) {
    ++small;
    return;
  }
  const cv::Rect whole(0, 0, bgr.cols, bgr.rows);
  const cv::Rect roi = cv::Rect(box.x - kRoiPad, box.y - kRoiPad, box.width + 2 * kRoiPad, box.height + 2 * kRoiPad) & whole;
  // The component's, the other components' and the background's masks on the ROI, in one pass.
  const cv::Size sz = roi.size();
  cv::Mat comp = detail::view(s.comp, sz, CV_8U), others = detail::view(s.others, sz, CV_8U), bg = detail::view(s.bg, sz, CV_8U);
  for (int y = 0; y < sz.height; ++y) {
    const int* lab = labels.ptr<int>(roi.y + y) + roi.x;
    uchar *cr = comp.ptr<uchar>(y), *o = others.ptr<uchar>(y), *b = bg.ptr<uchar>(y);
    for (int x = 0; x < sz.width; ++x) {
      const int v = lab[x];
      cr[x] = v == l ? 255 : 0;
      o[x] = (v != l && v != 0) ? 255 : 0;
      b[x] = v == 0 ? 255 : 0;
    }
  }
  // comp's row runs and their gaps: its dilations and erosions below (and in subpixel_contour) fill them.
  detail::row_runs(comp, s.comp_runs);
  detail::complement_runs(s.comp_runs, s.comp_gaps);
  const bool at_border = box.x == 0 || box.y == 0 || box.x + box.width == bgr.cols || box.y + box.height == bgr.rows;
  std::string reason;
  if (area > max_area)
    reason = fmt::format("larger than the maximum area {:.0f} px", max_area);
  else if (at_border && !p.keep_edge_components)
    reason = "touches the image border (only partly seen)";
  else if (at_region_edge && !p.keep_edge_components)
    reason = "touches the edge of the mask (only partly inside)";
  if (!reason.empty()) {
    DroppedComponent d;
    d.label = l;
    d.area_px = area;
    d.centroid_px = c;
    d.inside_px = inside_pixel(comp, roi, box);
    d.box = {box.x, box.y, box.width, box.height};
    d.reason = reason;
    if (area > max_area)  // the others are listed in `dropped` only: a desk at the border is no surprise
      det.warnings.push_back(fmt::format("component {} at ({:.0f}, {:.0f}) px, area {:.0f} px, is {}: dropped", l, c.x,
                                         c.y, area, reason));
    det.dropped.push_back(std::move(d));
    return;
  }
  DetectedObject o;
  o.label = l;
  o.area_px = area;
  o.centroid_px = c;
  o.box = {box.x, box.y, box.width, box.height};
  o.touches_border = at_border;
  o.inside_px = inside_pixel(comp, roi, box);
  // Touching objects merge into one component: a neck that an erosion cuts shows it ...
  bool merge_warned = false;
  {
    cv::Mat er = detail::view(s.tmp, sz, CV_8U);
    detail::fill_dilation(s.comp_gaps, er, kMergeErode, true);  // cv::erode by disk(kMergeErode)
    const std::vector<int> part_area = detail::component_areas(er);  // 8-connected, by row runs
    int big = 0;  // parts of comparable size (thin appendages such as straps do not count)
    for (const int a : part_area)
      if (a >= std::max({20.0, 0.25 * p.min_area_px, kMergePartFraction * area})) ++big;
    merge_warned = big >= 2;
    if (big >= 2) {
      det.warnings.push_back(fmt::format(
          "component {} at ({:.0f}, {:.0f}) px looks like {} touching objects merged into one (it splits when eroded "
          "by {} px); separate them",
          l, c.x, c.y, big, kMergeErode));
    }
  }
  clock.lap("merge checks");
  o.contour_px = p.subpixel ? subpixel_contour(bgr, comp, others, bg, roi, model, p.tracer, p.upsample, shadow_floor, s)
                            : pixel_contour(comp, roi);
  if (o.contour_px.size() < 3) o.contour_px = pixel_contour(comp, roi);
  // ... or a waist in the outline (shadows excluded: the sub-pixel outline).
  if (const double neck = neck_ratio(o.contour_px); neck < kNeckRatio && !merge_warned)
    det.warnings.push_back(fmt::format(
        "component {} at ({:.0f}, {:.0f}) px looks like 2 touching objects merged into one (a waist {:.2f} times "
        "as wide as it is deep); separate them",
        l, c.x, c.y, neck));
  clock.lap("contours");
  if (cal) {
    o.polygon_mm = to_polygon_mm(o.contour_px, *cal, p.simplify_mm);
    if (o.polygon_mm.empty() && p.subpixel) o.polygon_mm = to_polygon_mm(pixel_contour(comp, roi), *cal, p.simplify_mm);
    if (o.polygon_mm.empty()) {
      det.warnings.push_back(fmt::format("component {} at ({:.0f}, {:.0f}) px: contour is not a simple polygon; skipped", l, c.x, c.y));
      return;
    }
    o.area_mm2 = std::abs(loop_area(o.polygon_mm));
    o.centroid_mm = centroid_of(o.polygon_mm);
  }
  clock.lap("polygons");
  {  // Normals on the component's ROI only (the mask gradient needs a few pixels around it).
    const Vec2d off{static_cast<double>(roi.x), static_cast<double>(roi.y)};
    std::vector<Vec2d> local;
    local.reserve(o.contour_px.size());
    for (const auto& q : o.contour_px) local.push_back(q - off);
    o.normals_px = contour_normals(local, p.normals == NormalSource::mask_gradient ? comp : cv::Mat(), p.normals);
  }
  clock.lap("normals");
  det.objects.push_back(std::move(o));
}

Detector::Detector(const BackgroundModel& model, const calib::Calibration* calib, const DetectParams& params)
    : impl_(std::make_unique<Impl>(model, calib, params, true)) {}
Detector::~Detector() = default;
Detector::Detector(Detector&&) noexcept = default;
Detector& Detector::operator=(Detector&&) noexcept = default;
Detection Detector::detect(const cv::Mat& bgr) { return impl_->run(bgr); }

Detection detect(const cv::Mat& bgr, const BackgroundModel& model, const calib::Calibration* calib, const DetectParams& p) {
  Detector::Impl d(model, calib, p, false);
  return d.run(bgr);
}

cv::Mat draw_overlay(const cv::Mat& bgr_in, const Detection& det, const calib::Calibration* calib, double scale,
                     const OverlayMarks* marks) {
  const cv::Mat bgr = to_bgr(bgr_in, "image");
  cv::Mat out = bgr.clone();
  if (!det.region.empty() && det.region.size() == bgr.size()) {  // outside the mask: dimmed
    cv::Mat dim;
    cv::addWeighted(bgr, 0.35, cv::Mat::zeros(bgr.size(), bgr.type()), 0.65, 0, dim);
    dim.copyTo(out, det.region == 0);
  }
  if (!det.foreground.empty()) {
    cv::Mat tint(bgr.size(), CV_8UC3, cv::Scalar(255, 0, 255));
    cv::Mat blend;
    cv::addWeighted(bgr, 0.55, tint, 0.45, 0, blend);
    blend.copyTo(out, det.foreground);
  }
  if (scale != 1.0) cv::resize(out, out, {}, scale, scale, scale < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  constexpr int kShift = 4;
  auto P = [&](Vec2d q) {
    return cv::Point(static_cast<int>(std::lround((q.x + 0.5) * scale * (1 << kShift) - 0.5 * (1 << kShift))),
                     static_cast<int>(std::lround((q.y + 0.5) * scale * (1 << kShift) - 0.5 * (1 << kShift))));
  };
  auto Pi = [&](Vec2d q) {  // whole pixels of the scaled picture
    return cv::Point(static_cast<int>(std::lround((q.x + 0.5) * scale - 0.5)), static_cast<int>(std::lround((q.y + 0.5) * scale - 0.5)));
  };
  const int thick = std::max(1, static_cast<int>(std::lround(1.2 * scale)));
  const int dot = std::max(1 << kShift, static_cast<int>(std::lround(2.0 * scale * (1 << kShift))));
  auto label = [&](const std::string& text, cv::Point at, double size, cv::Scalar colour) {
    int base = 0;
    const cv::Size ts = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, size, 2, &base);
    at.x = std::clamp(at.x, 2, std::max(2, out.cols - ts.width - 2));
    at.y = std::clamp(at.y, ts.height + 2, std::max(ts.height + 2, out.rows - base - 2));
    cv::putText(out, text, at, cv::FONT_HERSHEY_SIMPLEX, size, cv::Scalar(0, 0, 0), 4, cv::LINE_AA);
    cv::putText(out, text, at, cv::FONT_HERSHEY_SIMPLEX, size, colour, 2, cv::LINE_AA);
  };
  // Dropped components: grey outline (whole pixels) and why.
  for (const auto& d : det.dropped) {
    const cv::Rect box(d.box.x, d.box.y, d.box.width, d.box.height);
    std::vector<std::vector<cv::Point>> cs;
    cv::findContours(cv::Mat(det.labels(box) == d.label), cs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE, box.tl());
    for (auto& c : cs)
      for (auto& q : c) q = P({static_cast<double>(q.x), static_cast<double>(q.y)});
    cv::polylines(out, cs, true, cv::Scalar(160, 160, 160), thick, cv::LINE_AA, kShift);
    const std::string why = d.reason.substr(0, d.reason.find(" ("));
    label(fmt::format("{} dropped: {}", d.label, why), Pi(d.inside_px), 0.45, cv::Scalar(200, 200, 200));
  }
  for (std::size_t i = 0; i < det.objects.size(); ++i) {
    const auto& o = det.objects[i];
    std::vector<cv::Point> c;
    for (const auto& q : o.contour_px) c.push_back(P(q));
    cv::polylines(out, std::vector<std::vector<cv::Point>>{c}, true, cv::Scalar(0, 255, 255), thick, cv::LINE_AA, kShift);
    if (calib && !o.polygon_mm.empty()) {
      std::vector<cv::Point> poly;
      for (const auto& m : o.polygon_mm) poly.push_back(P(calib->to_pixel(m)));
      cv::polylines(out, std::vector<std::vector<cv::Point>>{poly}, true, cv::Scalar(0, 0, 255), thick, cv::LINE_AA, kShift);
      for (const auto& q : poly) cv::circle(out, q, dot, cv::Scalar(255, 255, 255), cv::FILLED, cv::LINE_AA, kShift);
    }
    const std::string name = marks && i < marks->names.size() && !marks->names[i].empty()
                                 ? fmt::format("{} ({})", marks->names[i], o.label)
                                 : std::to_string(o.label);
    const cv::Point at = Pi(o.inside_px);
    cv::drawMarker(out, at, cv::Scalar(255, 255, 255), cv::MARKER_CROSS, 9, 1, cv::LINE_AA);
    label(name, at + cv::Point(6, 6), 0.7, cv::Scalar(255, 255, 255));
  }
  if (marks) {
    for (const auto& [role, q] : marks->clicks) {
      cv::drawMarker(out, Pi(q), cv::Scalar(0, 255, 0), cv::MARKER_TILTED_CROSS, 16, 2, cv::LINE_AA);
      label(fmt::format("click {}", role), Pi(q) + cv::Point(8, -8), 0.5, cv::Scalar(0, 255, 0));
    }
    const cv::Scalar pair_colour[2] = {cv::Scalar(255, 128, 0), cv::Scalar(0, 128, 255)};
    for (std::size_t k = 0; k < marks->point_pairs_px.size(); ++k) {
      const auto& pp = marks->point_pairs_px[k];
      const cv::Scalar col = pair_colour[k % 2];
      cv::line(out, P(pp[0]), P(pp[1]), col, 1, cv::LINE_AA, kShift);
      for (int j = 0; j < 2; ++j) {
        cv::circle(out, P(pp[static_cast<std::size_t>(j)]), 4 * (1 << kShift), col, 2, cv::LINE_AA, kShift);
        label(fmt::format("p{}{}", k + 1, j == 0 ? "a" : "b"), Pi(pp[static_cast<std::size_t>(j)]) + cv::Point(6, 14), 0.45, col);
      }
    }
  }
  return out;
}

}  // namespace jig::vision
