// detect()'s fast steps against their brute-force references (the old path of each) on
// seeded random inputs: labels and statistics (union-find over row runs against OpenCV's
// BBDT, also on frame-sized masks with 1 and 2 threads), the farthest inside pixel, the
// masked median, the per-bin foreground table (and the table the model keeps), the distance
// field, the disk dilations/erosions and the opening/closing on row runs against cv::dilate /
// cv::erode, the merge check's part areas, marching squares skipping cells against visiting
// every cell; and a Detector kept between frames against detect() on each frame.
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <random>

#include "detect_steps.hpp"  // vision/src
#include "jig/core/error.hpp"
#include "jig/vision/background.hpp"
#include "jig/vision/detect.hpp"
#include "jig/vision/iso_contour.hpp"
#include "jig/vision/render.hpp"
#include "synthetic_cases.hpp"  // vision/tools

using namespace jig;
using namespace jig::vision;

namespace {

// A random binary image: ellipses, rectangles and salt noise, some cut holes.
cv::Mat random_mask(std::mt19937& rng, int max_side) {
  std::uniform_real_distribution<double> u(0, 1);
  const int w = 1 + static_cast<int>(u(rng) * max_side), h = 1 + static_cast<int>(u(rng) * max_side);
  cv::Mat m(h, w, CV_8U, cv::Scalar(0));
  const int shapes = static_cast<int>(u(rng) * 6);
  for (int k = 0; k < shapes; ++k) {
    const cv::Point c(static_cast<int>(u(rng) * w), static_cast<int>(u(rng) * h));
    const cv::Size ax(1 + static_cast<int>(u(rng) * w / 2), 1 + static_cast<int>(u(rng) * h / 2));
    const uchar val = u(rng) < 0.8 ? 255 : 0;
    if (u(rng) < 0.5)
      cv::ellipse(m, c, ax, u(rng) * 180, 0, 360, cv::Scalar(val), cv::FILLED);
    else
      cv::rectangle(m, cv::Rect(c, ax), cv::Scalar(val), cv::FILLED);
  }
  const double salt = u(rng) < 0.5 ? 0.0 : 0.1 * u(rng);
  for (int i = 0; i < w * h; ++i)
    if (u(rng) < salt) m.at<uchar>(i / w, i % w) = u(rng) < 0.5 ? 255 : 0;
  if (u(rng) < 0.2) m.setTo(255);  // all inside: ties everywhere along the middle
  return m;
}

bool same_mat(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int y = 0; y < a.rows; ++y)
    if (std::memcmp(a.ptr(y), b.ptr(y), a.cols * a.elemSize()) != 0) return false;
  return true;
}

// BackgroundModel::distance as it was (per pixel, before the two-pixel version): the reference.
cv::Mat distance_reference(const BackgroundModel& m, const cv::Mat& bgr, const cv::Rect& roi, double shadow_floor) {
  cv::Mat out(roi.size(), CV_32F);
  const cv::Matx33d A = m.covariance().inv(cv::DECOMP_CHOLESKY);
  const cv::Vec3d mean = m.mean();
  const cv::Vec3d Amu = A * mean;
  const double mAm = mean.dot(Amu);
  for (int y = 0; y < roi.height; ++y) {
    const auto* p = bgr.ptr<cv::Vec3b>(roi.y + y) + roi.x;
    auto* o = out.ptr<float>(y);
    for (int x = 0; x < roi.width; ++x) {
      const double a = shadow_floor >= 1 || !(mAm > 0)
                           ? 1.0
                           : std::clamp((p[x][0] * Amu[0] + p[x][1] * Amu[1] + p[x][2] * Amu[2]) / mAm, shadow_floor, 1.0);
      const double v0 = p[x][0] - a * mean[0], v1 = p[x][1] - a * mean[1], v2 = p[x][2] - a * mean[2];
      const double d2 = A(0, 0) * v0 * v0 + A(1, 1) * v1 * v1 + A(2, 2) * v2 * v2 +
                        2 * (A(0, 1) * v0 * v1 + A(0, 2) * v0 * v2 + A(1, 2) * v1 * v2);
      o[x] = static_cast<float>(std::sqrt(std::max(0.0, d2)));
    }
  }
  return out;
}

void expect_same_detection(const Detection& a, const Detection& b, const std::string& what) {
  EXPECT_TRUE(same_mat(a.foreground, b.foreground)) << what;
  EXPECT_TRUE(same_mat(a.labels, b.labels)) << what;
  EXPECT_EQ(a.warnings, b.warnings) << what;
  ASSERT_EQ(a.objects.size(), b.objects.size()) << what;
  ASSERT_EQ(a.dropped.size(), b.dropped.size()) << what;
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    const auto &p = a.objects[i], &q = b.objects[i];
    EXPECT_EQ(p.label, q.label) << what;
    EXPECT_EQ(p.inside_px, q.inside_px) << what;
    EXPECT_EQ(p.centroid_px, q.centroid_px) << what;
    EXPECT_EQ(p.area_px, q.area_px) << what;
    EXPECT_EQ(p.contour_px, q.contour_px) << what;
    EXPECT_EQ(p.normals_px, q.normals_px) << what;
    EXPECT_EQ(p.polygon_mm, q.polygon_mm) << what;
  }
  for (std::size_t i = 0; i < a.dropped.size(); ++i) {
    EXPECT_EQ(a.dropped[i].label, b.dropped[i].label) << what;
    EXPECT_EQ(a.dropped[i].inside_px, b.dropped[i].inside_px) << what;
    EXPECT_EQ(a.dropped[i].reason, b.dropped[i].reason) << what;
  }
}

}  // namespace

TEST(DetectSteps, LabelsAndStatisticsMatchConnectedComponentsWithStats) {
  std::mt19937 rng(201);
  int components = 0;
  for (int k = 0; k < 1500; ++k) {
    const cv::Mat fg = random_mask(rng, k < 1400 ? 90 : 700);
    cv::Mat edge;
    if (k % 3 == 0) edge = cv::Mat(fg.size(), CV_8U, cv::Scalar(0)), cv::line(edge, {0, 0}, {fg.cols, fg.rows}, cv::Scalar(255), 2);
    cv::Mat fast, ref;
    std::vector<char> at_edge;
    const auto a = vision::detail::label_components(fg, fast, edge, &at_edge);
    const auto b = vision::detail::label_components_reference(fg, ref);
    ASSERT_TRUE(same_mat(fast, ref)) << "case " << k;
    ASSERT_EQ(a.size(), b.size()) << "case " << k;
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].left, b[i].left);
      EXPECT_EQ(a[i].top, b[i].top);
      EXPECT_EQ(a[i].width, b[i].width);
      EXPECT_EQ(a[i].height, b[i].height);
      EXPECT_EQ(a[i].area, b[i].area);
      EXPECT_EQ(a[i].centroid, b[i].centroid) << "case " << k;  // exactly: the same sums
    }
    // The edge flags by brute force.
    std::vector<char> want(a.size() + 1, 0);
    if (!edge.empty())
      for (int y = 0; y < fg.rows; ++y)
        for (int x = 0; x < fg.cols; ++x)
          if (ref.at<int>(y, x) > 0 && edge.at<uchar>(y, x)) want[static_cast<std::size_t>(ref.at<int>(y, x))] = 1;
    for (std::size_t l = 1; l <= a.size(); ++l) EXPECT_EQ(at_edge[l], want[l]) << "case " << k << " label " << l;
    components += static_cast<int>(a.size());
  }
  EXPECT_GT(components, 3000);
}

TEST(DetectSteps, FarthestInsideMatchesTheDistanceTransform) {
  std::mt19937 rng(202);
  int empty = 0;
  for (int k = 0; k < 3000; ++k) {
    const cv::Mat m = random_mask(rng, k < 2900 ? 60 : 300);
    const cv::Point a = vision::detail::farthest_inside(m), b = vision::detail::farthest_inside_reference(m);
    ASSERT_EQ(a, b) << "case " << k << " " << m.cols << "x" << m.rows;
    empty += a.x < 0;
  }
  EXPECT_LT(empty, 600);
  // Closed forms: in a 7 x 5 rectangle the middle row's pixels 2, 3 and 4 are 3 px from the
  // outside (above and below): the first, (2, 2); in a 7 x 7 square the centre; a single pixel.
  EXPECT_EQ(vision::detail::farthest_inside(cv::Mat(5, 7, CV_8U, cv::Scalar(255))), cv::Point(2, 2));
  EXPECT_EQ(vision::detail::farthest_inside(cv::Mat(7, 7, CV_8U, cv::Scalar(255))), cv::Point(3, 3));
  cv::Mat one(4, 4, CV_8U, cv::Scalar(0));
  one.at<uchar>(2, 1) = 255;
  EXPECT_EQ(vision::detail::farthest_inside(one), cv::Point(1, 2));
}

TEST(DetectSteps, MaskedMedianMatchesNthElement) {
  std::mt19937 rng(203);
  std::uniform_real_distribution<double> u(0, 1);
  for (int k = 0; k < 3000; ++k) {
    const int w = 1 + static_cast<int>(u(rng) * 80), h = 1 + static_cast<int>(u(rng) * 80);
    cv::Mat f(h, w, CV_32F), mask(h, w, CV_8U);
    const int kind = k % 6;
    for (int i = 0; i < w * h; ++i) {
      float v = static_cast<float>(u(rng) * 30);
      if (kind == 1) v = static_cast<float>(std::floor(u(rng) * 5));  // many ties
      if (kind == 2) v = static_cast<float>((u(rng) - 0.5) * 1e6);    // negative values
      if (kind == 3) v = static_cast<float>(u(rng) * 1e-30);          // tiny
      if (kind == 4) v = static_cast<float>(10 + u(rng) * 1e-3);      // a long common prefix of bits
      if (kind == 5) v = u(rng) < 0.5 ? 7.0f : std::nextafter(7.0f, 8.0f);  // two neighbouring floats
      f.at<float>(i / w, i % w) = v;
      mask.at<uchar>(i / w, i % w) = u(rng) < 0.7 ? 255 : 0;
    }
    EXPECT_EQ(vision::detail::masked_median(f, mask), vision::detail::masked_median_reference(f, mask)) << "case " << k;
  }
  EXPECT_EQ(vision::detail::masked_median(cv::Mat(3, 3, CV_32F, cv::Scalar(1)), cv::Mat(3, 3, CV_8U, cv::Scalar(0))), 0.0f);
}

TEST(DetectSteps, ForegroundTableAndDistanceAsTheReference) {
  // Models of random colours; the table's decision per bin against colour_distance at the
  // bin centre (the old per-bin path); distance() to the bit against the old per-pixel loop.
  std::mt19937 rng(204);
  std::uniform_int_distribution<int> U(0, 255);
  std::normal_distribution<double> N(0, 1);
  for (int k = 0; k < 12; ++k) {
    cv::Mat bg(60, 80, CV_8UC3);
    const cv::Vec3d mean(40 + U(rng) % 170, 40 + U(rng) % 170, 40 + U(rng) % 170);
    for (int i = 0; i < bg.rows * bg.cols; ++i)
      for (int c = 0; c < 3; ++c) bg.at<cv::Vec3b>(i / bg.cols, i % bg.cols)[c] = cv::saturate_cast<uchar>(mean[c] + (3 + k) * N(rng));
    const int bins = k % 3 == 0 ? 32 : k % 3 == 1 ? 24 : 16;
    const BackgroundModel m = BackgroundModel::learn({bg}, {}, bins);
    cv::Mat img(37, 53, CV_8UC3);
    for (int i = 0; i < img.rows * img.cols; ++i) {
      cv::Vec3b& p = img.at<cv::Vec3b>(i / img.cols, i % img.cols);
      const double a = 0.2 + 0.8 * (U(rng) / 255.0);
      for (int c = 0; c < 3; ++c) p[c] = i % 2 ? static_cast<uchar>(U(rng)) : cv::saturate_cast<uchar>(a * mean[c] + 4 * N(rng));
    }
    for (double floor : {1.0, 0.6, 0.35})
      for (double sigma : {2.0, 4.0, 9.0}) {
        const std::vector<unsigned char> t = m.foreground_table(sigma, floor);
        ASSERT_EQ(t.size(), static_cast<std::size_t>(bins * bins * bins));
        const double w = 256.0 / bins, thr = BackgroundModel::value_threshold(sigma);
        int differ = 0;
        for (int b = 0; b < bins; ++b)
          for (int g = 0; g < bins; ++g)
            for (int r = 0; r < bins; ++r) {
              const cv::Vec3d c((b + 0.5) * w - 0.5, (g + 0.5) * w - 0.5, (r + 0.5) * w - 0.5);
              const bool want = m.bin_value(b, g, r) < thr && (floor >= 1 || m.colour_distance(c, floor) > sigma);
              differ += want != (t[static_cast<std::size_t>((b * bins + g) * bins + r)] != 0);
            }
        EXPECT_EQ(differ, 0) << "model " << k << " floor " << floor << " sigma " << sigma;
        cv::Mat out;
        m.foreground(img, t, out);
        EXPECT_TRUE(same_mat(out, m.foreground(img, sigma, floor)));
      }
    for (double floor : {1.0, 0.6, 0.35}) {
      const cv::Rect roi(U(rng) % 20, U(rng) % 10, 1 + U(rng) % 33, 1 + U(rng) % 27);
      const cv::Mat ref = distance_reference(m, img, roi, floor);
      EXPECT_TRUE(same_mat(m.distance(img, roi, floor), ref)) << "model " << k << " floor " << floor;
      // Only where asked: the rows' spans to the bit, 0 outside them.
      cv::Mat where(roi.size(), CV_8U, cv::Scalar(0)), out;
      cv::circle(where, {roi.width / 2, roi.height / 2}, roi.width / 3, cv::Scalar(255), cv::FILLED);
      m.distance(img, roi, floor, out, where);
      for (int y = 0; y < roi.height; ++y) {
        int x0 = 0, x1 = roi.width;
        while (x0 < x1 && !where.at<uchar>(y, x0)) ++x0;
        while (x1 > x0 && !where.at<uchar>(y, x1 - 1)) --x1;
        for (int x = 0; x < roi.width; ++x)
          EXPECT_EQ(out.at<float>(y, x), x >= x0 && x < x1 ? ref.at<float>(y, x) : 0.0f) << x << ", " << y;
      }
    }
  }
}

TEST(DetectSteps, DetectorKeptBetweenFramesGivesDetectsResults) {
  // Frames of the parts moved about (seeded), through one Detector and through detect():
  // the same, also when the caller keeps every earlier Detection (its buffers are then not reused).
  using namespace jig::vision::testing;
  const SyntheticCase c0{"parts", RenderParams{}, parts()};
  const BackgroundModel model = learn_case_background(c0);
  const calib::Calibration cal = calib::Calibration::fit(calibration_pairs(c0.params.camera, 3, 0, 500, 0, 320));
  for (const bool keep : {false, true}) {
    Detector det(model, &cal);
    std::vector<Detection> kept, want;
    for (int k = 0; k < 4; ++k) {
      RenderParams rp = k % 2 ? harsh() : RenderParams{};
      rp.seed = 300 + static_cast<std::uint64_t>(k);
      auto objs = parts();
      for (auto& o : objs)
        for (auto& q : o.polygon_mm) q = q + Vec2d{k * 7.0 - 10, k * 3.0 - 5};
      const cv::Mat img = render(objs, rp);
      const Detection a = det.detect(img), b = detect(img, model, &cal);
      expect_same_detection(a, b, fmt::format("frame {} keep {}", k, keep));
      EXPECT_EQ(a.objects.size(), 4u);
      if (keep) kept.push_back(a), want.push_back(b);
    }
    for (std::size_t k = 0; k < kept.size(); ++k) expect_same_detection(kept[k], want[k], fmt::format("kept frame {}", k));
  }
}

// The row-run dilation and erosion by OpenCV's elliptic disks against cv::dilate / cv::erode,
// on random masks (blobs, noise, all-inside, one-pixel rows and columns), radii 0..9 and one large.
TEST(DetectSteps, DiskMorphologyMatchesOpenCV) {
  std::mt19937 rng(20261224);
  int checked = 0;
  for (int i = 0; i < 3000; ++i) {
    const cv::Mat m = random_mask(rng, i % 10 == 0 ? 6 : 90);
    const int r = i % 50 == 0 ? 40 : i % 10;
    cv::Mat fast(m.size(), CV_8U), ref;
    vision::detail::dilate_disk(m, fast, r);
    vision::detail::dilate_disk_reference(m, ref, r);
    ASSERT_TRUE(same_mat(fast, ref)) << "dilate case " << i << " r " << r << " " << m.cols << "x" << m.rows;
    vision::detail::erode_disk(m, fast, r);
    vision::detail::erode_disk_reference(m, ref, r);
    ASSERT_TRUE(same_mat(fast, ref)) << "erode case " << i << " r " << r << " " << m.cols << "x" << m.rows;
    ++checked;
  }
  EXPECT_EQ(checked, 3000);
}

// The runs made once and filled several times (as detect() does) against cv::dilate / cv::erode;
// masks with values other than 255 count as inside too (row_runs' byte-by-byte path).
TEST(DetectSteps, RowRunsFilledMatchOpenCV) {
  std::mt19937 rng(77);
  for (int i = 0; i < 1000; ++i) {
    cv::Mat m = random_mask(rng, 70);
    if (i % 3 == 0)  // some inside pixels 1..254
      for (auto it = m.begin<uchar>(); it != m.end<uchar>(); ++it)
        if (*it && rng() % 3 == 0) *it = static_cast<uchar>(1 + rng() % 254);
    vision::detail::RowRuns runs, gaps;
    vision::detail::row_runs(m, runs);
    vision::detail::complement_runs(runs, gaps);
    const cv::Mat bin = m != 0;  // OpenCV's reference on the 0/255 mask
    for (const int r : {1, 2, 3, 4, 6}) {
      cv::Mat fast(m.size(), CV_8U), ref;
      vision::detail::fill_dilation(runs, fast, r, false);
      vision::detail::dilate_disk_reference(bin, ref, r);
      ASSERT_TRUE(same_mat(fast, ref)) << "dilate case " << i << " r " << r;
      vision::detail::fill_dilation(gaps, fast, r, true);
      vision::detail::erode_disk_reference(bin, ref, r);
      ASSERT_TRUE(same_mat(fast, ref)) << "erode case " << i << " r " << r;
    }
  }
}

// Frame-sized masks (where OpenCV's BBDT runs in parallel stripes with its default threads):
// the run labels against cv::connectedComponents with 1 thread and with the default.
TEST(DetectSteps, RunLabelsMatchBbdtOnFrameSizedMasks) {
  std::mt19937 rng(1280800);
  const int saved = cv::getNumThreads();
  for (int k = 0; k < 60; ++k) {
    cv::Mat fg = random_mask(rng, 1300);
    for (int i = 0; i < 2000; ++i)  // specks everywhere: many components, many first blocks
      fg.at<uchar>(static_cast<int>(rng() % static_cast<unsigned>(fg.rows)), static_cast<int>(rng() % static_cast<unsigned>(fg.cols))) = 255;
    cv::Mat fast, ref;
    std::vector<char> at_edge;
    const auto stats = vision::detail::label_components(fg, fast, cv::Mat(), &at_edge);
    for (const int threads : {1, saved}) {
      cv::setNumThreads(threads);
      const int n = cv::connectedComponents(fg, ref, 8, CV_32S, cv::CCL_BBDT);
      EXPECT_EQ(static_cast<int>(stats.size()), n - 1) << "case " << k;
      ASSERT_TRUE(same_mat(fast, ref)) << "case " << k << " threads " << threads << " " << fg.cols << "x" << fg.rows;
    }
    cv::setNumThreads(saved);
  }
}

// Marching squares skipping 8 cells at a time where all corners agree, against visiting
// every cell: the same loops, point for point, on random fields (blurred masks: wide
// all-inside and all-outside areas, and noise), levels and allowed masks.
TEST(DetectSteps, IsoLoopsSkippingCellsAsEveryCell) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(0, 1);
  int loops = 0;
  for (int k = 0; k < 1500; ++k) {
    const cv::Mat m = random_mask(rng, k % 10 == 0 ? 12 : 120);
    cv::Mat f;
    m.convertTo(f, CV_32F, 1.0 / 255.0);
    if (u(rng) < 0.7) cv::GaussianBlur(f, f, {0, 0}, 0.5 + 2 * u(rng));
    if (u(rng) < 0.3) {
      cv::Mat noise(f.size(), CV_32F);
      cv::randu(noise, -0.2, 0.2);
      f += noise;
    }
    cv::Mat allowed;
    if (u(rng) < 0.5) {
      cv::resize(random_mask(rng, 120), allowed, f.size(), 0, 0, cv::INTER_NEAREST);
    }
    const float level = static_cast<float>(u(rng) < 0.2 ? 0.5 : u(rng));
    const auto fast = iso_loops(f, level, allowed);
    const auto ref = vision::detail::iso_loops_every_cell(f, level, allowed);
    ASSERT_EQ(fast.size(), ref.size()) << "case " << k;
    for (std::size_t i = 0; i < fast.size(); ++i) {
      ASSERT_EQ(fast[i].size(), ref[i].size()) << "case " << k;
      for (std::size_t j = 0; j < fast[i].size(); ++j)
        ASSERT_TRUE(fast[i][j].x == ref[i][j].x && fast[i][j].y == ref[i][j].y) << "case " << k;
    }
    loops += static_cast<int>(fast.size());
  }
  EXPECT_GT(loops, 1500);
}

// Component areas by runs (the merge check's) against cv::connectedComponents' labels counted.
TEST(DetectSteps, ComponentAreasMatchConnectedComponents) {
  std::mt19937 rng(31);
  int parts = 0;
  for (int k = 0; k < 2000; ++k) {
    const cv::Mat m = random_mask(rng, 120);
    std::vector<int> a = vision::detail::component_areas(m), b = vision::detail::component_areas_reference(m);
    std::sort(a.begin(), a.end());  // the merge check counts the large ones: order does not matter
    std::sort(b.begin(), b.end());
    ASSERT_EQ(a, b) << "case " << k;
    parts += static_cast<int>(a.size());
  }
  EXPECT_GT(parts, 3000);
}

// detect()'s opening then closing on runs (erode_runs, dilate_runs, written once) against
// cv::erode / cv::dilate in sequence, radii 1..3, on random masks.
TEST(DetectSteps, OpeningAndClosingOnRunsAsOpenCV) {
  std::mt19937 rng(99);
  for (int k = 0; k < 1500; ++k) {
    const cv::Mat m = random_mask(rng, k % 10 == 0 ? 8 : 150);
    const int ro = static_cast<int>(rng() % 4), rc = static_cast<int>(rng() % 4);
    vision::detail::RowRuns a, b;
    vision::detail::row_runs(m, a);
    if (ro > 0) vision::detail::erode_runs(a, ro, b), vision::detail::dilate_runs(b, ro, a);
    if (rc > 0) vision::detail::dilate_runs(a, rc, b), vision::detail::erode_runs(b, rc, a);
    cv::Mat fast(m.size(), CV_8U);
    vision::detail::fill_dilation(a, fast, 0, false);
    cv::Mat ref = m.clone(), t;
    if (ro > 0) vision::detail::erode_disk_reference(ref, t, ro), vision::detail::dilate_disk_reference(t, ref, ro);
    if (rc > 0) vision::detail::dilate_disk_reference(ref, t, rc), vision::detail::erode_disk_reference(t, ref, rc);
    ASSERT_TRUE(same_mat(fast, ref)) << "case " << k << " open " << ro << " close " << rc;
  }
}

// The model keeps its last foreground table: asked again (also through a copy, and after other
// parameters) it gives what a freshly learnt model computes; other parameters, another table.
TEST(DetectSteps, KeptForegroundTableAsFreshlyComputed) {
  RenderParams p;
  p.seed = 5;
  const cv::Mat bg = render({}, p);
  const BackgroundModel m = BackgroundModel::learn({bg}, {});
  const auto a = m.foreground_table(4.0, 0.35);
  const auto b = m.foreground_table(2.0, 1.0);
  EXPECT_NE(a, b);
  EXPECT_EQ(m.foreground_table(4.0, 0.35), a);
  const BackgroundModel copy = m;
  EXPECT_EQ(copy.foreground_table(2.0, 1.0), b);
  EXPECT_EQ(copy.foreground_table(4.0, 0.35), a);
  const BackgroundModel fresh = BackgroundModel::learn({bg}, {});
  EXPECT_EQ(fresh.foreground_table(2.0, 1.0), b);
  EXPECT_EQ(BackgroundModel::learn({bg}, {}).foreground_table(4.0, 0.35), a);
  EXPECT_THROW(m.foreground_table(0.0, 1.0), InputError);  // checked before the kept table is looked at
}
