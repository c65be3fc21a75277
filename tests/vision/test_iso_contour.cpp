// Marching squares (iso_loops) against its brute-force reference (iso_loops_raster:
// the bilinear field sampled on an 8x finer grid, traced by cv::findContours) on
// seeded random fields and masks, with closed forms for a disk, a half-plane cut by
// the image border and a saddle; and detect() with both tracers on a synthetic render.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "jig/vision/background.hpp"
#include "jig/vision/detect.hpp"
#include "jig/vision/iso_contour.hpp"
#include "jig/vision/metrics.hpp"
#include "synthetic_cases.hpp"  // vision/tools

using namespace jig;
using namespace jig::vision;

namespace {

constexpr int kU = 8;  // the reference's refinement

double seg_dist(Vec2d p, Vec2d a, Vec2d b) {
  const Vec2d ab = b - a;
  const double l2 = ab.dot(ab);
  const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + ab * t)).norm();
}

double to_loop(Vec2d p, const Loop& l) {
  double d = 1e300;
  for (std::size_t i = 0; i < l.size(); ++i) d = std::min(d, seg_dist(p, l[i], l[(i + 1) % l.size()]));
  return d;
}

double hausdorff(const Loop& a, const Loop& b) {
  double h = 0;
  for (const auto& p : a) h = std::max(h, to_loop(p, b));
  for (const auto& p : b) h = std::max(h, to_loop(p, a));
  return h;
}

double perimeter(const Loop& l) {
  double s = 0;
  for (std::size_t i = 0; i < l.size(); ++i) s += (l[(i + 1) % l.size()] - l[i]).norm();
  return s;
}

// A case is left out when the two tracers may rightly disagree: a sample within
// `margin` / 4 of the level between two on the other side (a sliver thinner than
// the fine grid), a saddle whose
// bilinear saddle value is within `margin` of it (the raster joins or splits it by
// a fine pixel), or (compare()) a loop so small the fine grid may miss it.
bool near_degenerate(const cv::Mat& f, float level, const cv::Mat& allowed, double margin) {
  auto g = [&](int x, int y) { return f.at<float>(std::clamp(y, 0, f.rows - 1), std::clamp(x, 0, f.cols - 1)) - level; };
  for (int y = 0; y < f.rows; ++y)
    for (int x = 0; x < f.cols; ++x) {
      const double v = g(x, y);
      const bool thin = ((g(x - 1, y) > 0) != (v > 0) && (g(x + 1, y) > 0) != (v > 0)) ||
                        ((g(x, y - 1) > 0) != (v > 0) && (g(x, y + 1) > 0) != (v > 0));
      if (thin && std::abs(v) < 0.25 * margin) return true;
    }
  for (int y = 0; y + 1 < f.rows; ++y)
    for (int x = 0; x + 1 < f.cols; ++x) {
      const double a = f.at<float>(y, x) - level, b = f.at<float>(y, x + 1) - level, c = f.at<float>(y + 1, x + 1) - level,
                   d = f.at<float>(y + 1, x) - level;
      const bool all_allowed = allowed.empty() || (allowed.at<uchar>(y, x) && allowed.at<uchar>(y, x + 1) &&
                                                   allowed.at<uchar>(y + 1, x) && allowed.at<uchar>(y + 1, x + 1));
      auto in = [&](double val, int dx, int dy) { return val > 0 && (allowed.empty() || allowed.at<uchar>(y + dy, x + dx)); };
      const bool ia = in(a, 0, 0), ib = in(b, 1, 0), ic = in(c, 1, 1), id = in(d, 0, 1);
      const bool saddle = ia == ic && ib == id && ia != ib;
      if (!saddle) continue;
      if (!all_allowed) return true;  // inside quadrants that touch at the cell centre only
      const double s = (a * c - b * d) / (a + c - b - d);
      if (std::abs(s) < margin) return true;
    }
  return false;
}

struct Stats {
  int outers = 0, holes = 0;
};
Stats count(const std::vector<Loop>& ls, double min_area) {
  Stats s;
  for (const auto& l : ls) {
    const double a = loop_area(l);
    if (std::abs(a) < min_area) continue;
    (a > 0 ? s.outers : s.holes)++;
  }
  return s;
}

// Compares the loops of both tracers: left out when a loop's area is near
// `kMinArea`, where the counts may rightly differ; else whether they agree (same
// outer and hole counts, each loop within `max_h` px and `max_area` px^2 per px of
// perimeter of its nearest match), the worst figures kept in `worst`.
enum class Verdict { left_out, agree, disagree };
struct Worst {
  double hausdorff = 0, area = 0;  // [px], [px^2 per px of perimeter]
};
Verdict compare(const cv::Mat& f, float level, const cv::Mat& allowed, double max_h, double max_area, Worst* worst) {
  const auto fast = iso_loops(f, level, allowed);
  const auto ref = iso_loops_raster(f, level, allowed, kU);
  constexpr double kMinArea = 1.0, kBand = 0.5;  // [px^2]
  for (const auto* ls : {&fast, &ref})
    for (const auto& l : *ls)
      if (std::abs(std::abs(loop_area(l)) - kMinArea) < kBand) return Verdict::left_out;
  const Stats a = count(fast, kMinArea), b = count(ref, kMinArea);
  bool ok = a.outers == b.outers && a.holes == b.holes;
  for (const auto& l : fast) {
    const double al = loop_area(l);
    if (std::abs(al) < kMinArea) continue;
    double best = 1e300;
    const Loop* match = nullptr;
    for (const auto& r : ref)
      if ((loop_area(r) > 0) == (al > 0) && std::abs(loop_area(r)) >= kMinArea)
        if (const double h = hausdorff(l, r); h < best) best = h, match = &r;
    if (!match) continue;  // counted above
    // The reference's points are fine-cell centres, half a fine cell inside the region: add that back.
    const double ar = std::abs(loop_area(*match)) + (al > 0 ? 1 : -1) * perimeter(*match) * 0.5 / kU;
    const double rel = std::abs(std::abs(al) - ar) / perimeter(*match);
    worst->hausdorff = std::max(worst->hausdorff, best);
    worst->area = std::max(worst->area, rel);
    ok = ok && best <= max_h && rel <= max_area;
  }
  return ok ? Verdict::agree : Verdict::disagree;
}

// Random smooth field: Gaussian blobs of either sign; or a random mask (ellipses,
// rectangles) lightly blurred with noise; some with a random region not allowed.
void random_case(std::mt19937& rng, cv::Mat* f, float* level, cv::Mat* allowed) {
  std::uniform_int_distribution<int> size(6, 32);
  std::uniform_real_distribution<double> u(0, 1);
  const int w = size(rng), h = size(rng);
  *f = cv::Mat(h, w, CV_32F, cv::Scalar(0));
  if (u(rng) < 0.6) {
    const int blobs = 1 + static_cast<int>(u(rng) * 6);
    for (int k = 0; k < blobs; ++k) {
      const double cx = u(rng) * (w + 4) - 2, cy = u(rng) * (h + 4) - 2, s = 1.2 + u(rng) * 5,
                   amp = (u(rng) < 0.7 ? 1 : -1) * (0.5 + u(rng));
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          f->at<float>(y, x) += static_cast<float>(amp * std::exp(-((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (2 * s * s)));
    }
    *level = static_cast<float>(0.15 + 0.5 * u(rng));
  } else {
    cv::Mat m(h, w, CV_8U, cv::Scalar(0));
    const int shapes = 1 + static_cast<int>(u(rng) * 5);
    for (int k = 0; k < shapes; ++k) {
      const cv::Point c(static_cast<int>(u(rng) * w), static_cast<int>(u(rng) * h));
      const cv::Size ax(1 + static_cast<int>(u(rng) * w / 2), 1 + static_cast<int>(u(rng) * h / 2));
      const uchar val = u(rng) < 0.75 ? 255 : 0;  // some cut holes
      if (u(rng) < 0.5)
        cv::ellipse(m, c, ax, u(rng) * 180, 0, 360, cv::Scalar(val), cv::FILLED);
      else
        cv::rectangle(m, cv::Rect(c, ax), cv::Scalar(val), cv::FILLED);
    }
    m.convertTo(*f, CV_32F, 1.0 / 255);
    if (u(rng) < 0.5) cv::GaussianBlur(*f, *f, {0, 0}, 0.5 + u(rng));
    cv::Mat noise(h, w, CV_32F);
    cv::randn(noise, 0, 0.05);
    *f += noise;
    *level = 0.5f;
  }
  allowed->release();
  if (u(rng) < 0.3) {
    *allowed = cv::Mat(h, w, CV_8U, cv::Scalar(255));
    cv::circle(*allowed, {static_cast<int>(u(rng) * w), static_cast<int>(u(rng) * h)}, 1 + static_cast<int>(u(rng) * w / 3),
               cv::Scalar(0), cv::FILLED);
  }
}

}  // namespace

TEST(IsoContour, MatchesRasterReferenceOnRandomFieldsAndMasks) {
  // All samples allowed (the region cut by the image border only): every case
  // compared must agree within 0.25 px and 0.03 px^2 per px of perimeter. With a
  // region not allowed, the outline inside a cell with a cut corner is only
  // approximated (the pixel edge and the iso-line joined by one point), and the
  // topology there can differ where a cut corner's quadrant decides it: at least
  // 95% of those cases agree within 1 px.
  std::mt19937 rng(20);
  int left_out = 0, agree[2] = {0, 0}, disagree[2] = {0, 0};
  Worst worst[2];
  for (int seed = 0; seed < 1000; ++seed) {
    cv::Mat f, allowed;
    float level = 0;
    random_case(rng, &f, &level, &allowed);
    const int k = allowed.empty() ? 0 : 1;
    if (near_degenerate(f, level, allowed, 0.02)) {
      ++left_out;
      continue;
    }
    const Verdict v = compare(f, level, allowed, k == 0 ? 0.25 : 1.0, k == 0 ? 0.03 : 0.1, &worst[k]);
    if (v == Verdict::left_out) ++left_out;
    if (v == Verdict::agree) ++agree[k];
    if (v == Verdict::disagree) ++disagree[k];
    if (k == 0) {
      EXPECT_NE(v, Verdict::disagree) << "case " << seed;
    }
  }
  std::printf("all allowed: %d cases agree, %d disagree (worst Hausdorff %.3f px, area %.4f px^2 per px); with a region "
              "not allowed: %d agree, %d disagree; %d left out near a degenerate saddle or a tiny loop\n",
              agree[0], disagree[0], worst[0].hausdorff, worst[0].area, agree[1], disagree[1], left_out);
  EXPECT_GE(agree[0] + agree[1], 700);
  EXPECT_GE(agree[1], 0.95 * (agree[1] + disagree[1]));
}

TEST(IsoContour, DiskIsACircle) {
  // f = R - |p - c|: the iso-line at 0 is the circle of radius R; the bilinear
  // interpolation of a cone bends it by a few hundredths of a pixel.
  const double cx = 15.3, cy = 14.6, R = 9.2;
  cv::Mat f(30, 31, CV_32F);
  for (int y = 0; y < f.rows; ++y)
    for (int x = 0; x < f.cols; ++x) f.at<float>(y, x) = static_cast<float>(R - std::hypot(x - cx, y - cy));
  const auto loops = iso_loops(f, 0, {});
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_NEAR(loop_area(loops[0]), M_PI * R * R, 0.01 * M_PI * R * R);  // positive: an outer boundary
  for (const auto& p : loops[0]) EXPECT_NEAR(std::hypot(p.x - cx, p.y - cy), R, 0.03);
}

TEST(IsoContour, HalfPlaneIsCutAtTheImageBorder) {
  // f = x - 3.3 over 12 x 7 pixels: inside x > 3.3, up to the pixel edges at x = 11.5, y = -0.5 and 6.5.
  cv::Mat f(7, 12, CV_32F);
  for (int y = 0; y < f.rows; ++y)
    for (int x = 0; x < f.cols; ++x) f.at<float>(y, x) = static_cast<float>(x - 3.3);
  const auto loops = iso_loops(f, 0, {});
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_NEAR(loop_area(loops[0]), (11.5 - 3.3) * 7, 1e-5);
  for (const auto& p : loops[0]) {
    EXPECT_TRUE(std::abs(p.x - 3.3) < 1e-6 || std::abs(p.x - 11.5) < 1e-9 || std::abs(p.y + 0.5) < 1e-9 ||
                std::abs(p.y - 6.5) < 1e-9)
        << p.x << ", " << p.y;
  }
  // Not allowed columns 8.. cut it at the pixel edge x = 7.5.
  cv::Mat allowed(7, 12, CV_8U, cv::Scalar(255));
  allowed.colRange(8, 12).setTo(0);
  const auto cut = iso_loops(f, 0, allowed);
  ASSERT_EQ(cut.size(), 1u);
  EXPECT_NEAR(loop_area(cut[0]), (7.5 - 3.3) * 7, 1e-5);
}

TEST(IsoContour, HoleIsNegativeAndSaddleFollowsTheBilinearSaddleValue) {
  // A ring: one outer boundary (area > 0) and one hole (area < 0).
  cv::Mat ring(21, 21, CV_32F);
  for (int y = 0; y < 21; ++y)
    for (int x = 0; x < 21; ++x) ring.at<float>(y, x) = static_cast<float>(2.5 - std::abs(std::hypot(x - 10, y - 10) - 6));
  const auto rl = iso_loops(ring, 0, {});
  ASSERT_EQ(rl.size(), 2u);
  const Stats s = count(rl, 0);
  EXPECT_EQ(s.outers, 1);
  EXPECT_EQ(s.holes, 1);
  // One cell, inside corners on a diagonal: 1 and 1 against -0.5 and -0.5 (saddle
  // value (1 - 0.25) / 3 > 0: joined, one loop), then against -2 and -2 (split, two).
  for (const auto& [out, loops_expected] : {std::pair{-0.5f, 1u}, std::pair{-2.0f, 2u}}) {
    cv::Mat f = (cv::Mat_<float>(2, 2) << 1, out, out, 1);
    EXPECT_EQ(iso_loops(f, 0, {}).size(), loops_expected) << out;
    EXPECT_EQ(iso_loops_raster(f, 0, {}, 16).size(), loops_expected) << out;
  }
}

TEST(IsoContour, DetectAgreesWithTheRasterTracer) {
  using namespace jig::vision::testing;
  const SyntheticCase c{"parts", RenderParams{}, parts()};
  const BackgroundModel model = learn_case_background(c);
  const cv::Mat image = render(c.objects, c.params);
  DetectParams fast, ref;
  ref.tracer = ContourTracer::raster;
  const calib::Calibration cal = calib::Calibration::fit(calibration_pairs(c.params.camera, 3, 0, 500, 0, 320));
  const Detection a = detect(image, model, &cal, fast), b = detect(image, model, &cal, ref);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  ASSERT_EQ(a.objects.size(), c.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    const Loop& p = a.objects[i].contour_px;
    const Loop& q = b.objects[i].contour_px;
    EXPECT_EQ(loop_area(p) > 0, loop_area(q) > 0) << "orientation of object " << i;
    EXPECT_LE(hausdorff(p, q), 0.25) << "object " << i;
    EXPECT_NEAR(std::abs(loop_area(p)), std::abs(loop_area(q)), 0.005 * std::abs(loop_area(q))) << "object " << i;
    // The polygons in mm (simplified to 0.1 mm) from either outline.
    const double iou = polygon_iou(a.objects[i].polygon_mm, b.objects[i].polygon_mm);
    std::printf("object %zu: %zu / %zu outline points, %zu / %zu polygon vertices, polygon IoU %.5f\n", i, p.size(),
                q.size(), a.objects[i].polygon_mm.size(), b.objects[i].polygon_mm.size(), iou);
    EXPECT_GE(iou, 0.99) << "object " << i;
  }
}
