#include "jig/calib/calibration.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include "jig/core/opencv_io.hpp"
#include <opencv2/imgproc.hpp>

#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"
#include "jig/core/image_file.hpp"
#include "jig/core/json_fields.hpp"

namespace jig::calib {
namespace {

constexpr const char* kFormat = "jig-calib/1";

std::string pt(Vec2d p) { return fmt::format("({:.6g}, {:.6g})", p.x, p.y); }

double cross(Vec2d a, Vec2d b) { return a.x * b.y - a.y * b.x; }

// Height of triangle abc over its longest side, relative to that side: 0 when collinear.
double collinearity(Vec2d a, Vec2d b, Vec2d c) {
  const double l = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
  if (l == 0.0) return 0.0;
  return std::abs(cross(b - a, c - a)) / (l * l);
}

std::array<double, 9> mat_to_array(const cv::Mat& m) {
  std::array<double, 9> a{};
  for (int i = 0; i < 9; ++i) a[static_cast<std::size_t>(i)] = m.at<double>(i / 3, i % 3);
  return a;
}

Vec2d apply_h(const std::array<double, 9>& H, Vec2d p) {
  const double w = H[6] * p.x + H[7] * p.y + H[8];
  return {(H[0] * p.x + H[1] * p.y + H[2]) / w, (H[3] * p.x + H[4] * p.y + H[5]) / w};
}

// Checks values are finite and no point repeats; throws InputError naming the pairs.
void check_basic(const std::vector<PointPair>& pairs) {
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto& p = pairs[i];
    if (!std::isfinite(p.pixel.x) || !std::isfinite(p.pixel.y) || !std::isfinite(p.table.x) ||
        !std::isfinite(p.table.y))
      throw InputError(fmt::format("calibration pair {}: value not finite", i));
  }
  for (std::size_t i = 0; i < pairs.size(); ++i)
    for (std::size_t j = i + 1; j < pairs.size(); ++j) {
      if ((pairs[i].pixel - pairs[j].pixel).norm() < kRepeatedPixelTol)
        throw InputError(fmt::format("calibration pairs {} and {}: repeated pixel {} (need distinct points)",
                                     i, j, pt(pairs[i].pixel)));
      if ((pairs[i].table - pairs[j].table).norm() < kRepeatedTableTol)
        throw InputError(fmt::format("calibration pairs {} and {}: repeated table point {} mm", i, j,
                                     pt(pairs[i].table)));
    }
}

// The first collinear triple among 4 pairs (pixel or table), as a message, or "".
std::string collinear_triple(const std::vector<PointPair>& pairs, const std::array<std::size_t, 4>& q) {
  static constexpr std::array<std::array<int, 3>, 4> triples{{{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}}};
  for (const auto& t : triples) {
    const auto& a = pairs[q[t[0]]];
    const auto& b = pairs[q[t[1]]];
    const auto& c = pairs[q[t[2]]];
    const bool px = collinearity(a.pixel, b.pixel, c.pixel) < kCollinearRelTol;
    const bool mm = collinearity(a.table, b.table, c.table) < kCollinearRelTol;
    if (px || mm)
      return fmt::format("pairs {}, {}, {} are collinear in the {} ({} {} {})", q[t[0]], q[t[1]], q[t[2]],
                         px ? "image" : "table", pt(px ? a.pixel : a.table), pt(px ? b.pixel : b.table),
                         pt(px ? c.pixel : c.table));
  }
  return "";
}

void check_general_position(const std::vector<PointPair>& pairs) {
  const std::size_t n = pairs.size();
  if (n == 4) {
    const std::string msg = collinear_triple(pairs, {0, 1, 2, 3});
    if (!msg.empty()) throw InputError("calibration: " + msg + "; need 4 points with no 3 collinear");
    return;
  }
  if (n > 40) return;  // O(n^4) search below; large sets are never all degenerate in practice
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
      for (std::size_t c = b + 1; c < n; ++c)
        for (std::size_t d = c + 1; d < n; ++d)
          if (collinear_triple(pairs, {a, b, c, d}).empty()) return;
  throw InputError(fmt::format("calibration: no 4 of the {} pairs are in general position (3 of every 4 are collinear)", n));
}

// Orders 4 pairs around the pixel centroid; checks both quads convex and consistent.
std::vector<PointPair> order_quad(const std::vector<PointPair>& in) {
  Vec2d c{};
  for (const auto& p : in) c = c + p.pixel * 0.25;
  std::vector<std::size_t> idx{0, 1, 2, 3};
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
    return std::atan2(in[a].pixel.y - c.y, in[a].pixel.x - c.x) < std::atan2(in[b].pixel.y - c.y, in[b].pixel.x - c.x);
  });
  std::vector<PointPair> q;
  for (auto i : idx) q.push_back(in[i]);
  auto convex_sign = [&](bool table) {
    int sign = 0;
    for (int i = 0; i < 4; ++i) {
      const Vec2d a = table ? q[i].table : q[i].pixel;
      const Vec2d b = table ? q[(i + 1) % 4].table : q[(i + 1) % 4].pixel;
      const Vec2d d = table ? q[(i + 2) % 4].table : q[(i + 2) % 4].pixel;
      const double cr = cross(b - a, d - b);
      const int s = cr > 0 ? 1 : (cr < 0 ? -1 : 0);
      if (s == 0 || (sign != 0 && s != sign)) return 0;
      sign = s;
    }
    return sign;
  };
  if (convex_sign(false) == 0)
    throw InputError(fmt::format("calibration (bilinear): the 4 pixels {} {} {} {} do not form a convex quad",
                                 pt(q[0].pixel), pt(q[1].pixel), pt(q[2].pixel), pt(q[3].pixel)));
  if (convex_sign(true) == 0)
    throw InputError(fmt::format(
        "calibration (bilinear): taken in the image's order, the table points {} {} {} {} do not form a convex quad "
        "(pairs do not correspond?)",
        pt(q[0].table), pt(q[1].table), pt(q[2].table), pt(q[3].table)));
  return q;
}

// Inverse bilinear: p = a + s e + t f + s t g; returns (s, t) or nullopt.
std::optional<std::array<double, 2>> inverse_bilinear(Vec2d p, const std::array<Vec2d, 4>& q) {
  const Vec2d e = q[1] - q[0], f = q[3] - q[0], g = q[0] - q[1] + q[2] - q[3], h = p - q[0];
  const double k2 = cross(g, f), k1 = cross(e, f) + cross(h, g), k0 = cross(h, e);
  std::vector<double> roots;
  const double scale = std::abs(k1) + 1e-300;
  if (std::abs(k2) * std::abs(k0) < 1e-14 * scale * scale) {  // (nearly) a parallelogram: linear
    if (k1 != 0.0) roots.push_back(-k0 / k1);
  } else {
    const double disc = k1 * k1 - 4.0 * k0 * k2;
    if (disc < 0.0) return std::nullopt;
    const double qq = -0.5 * (k1 + std::copysign(std::sqrt(disc), k1));  // stable roots
    if (qq != 0.0) roots.push_back(k0 / qq);
    roots.push_back(qq / k2);
  }
  std::optional<std::array<double, 2>> best;
  double best_out = 1e300;
  for (double t : roots) {
    const Vec2d den = e + g * t;
    const double s = std::abs(den.x) >= std::abs(den.y) ? (h.x - f.x * t) / den.x : (h.y - f.y * t) / den.y;
    if (!std::isfinite(s)) continue;
    const double out = std::max({-s, s - 1.0, -t, t - 1.0, 0.0});
    if (out < best_out) {
      best_out = out;
      best = std::array<double, 2>{s, t};
    }
  }
  return best;
}

Vec2d bilinear(const std::array<Vec2d, 4>& q, double s, double t) {
  return q[0] * ((1 - s) * (1 - t)) + q[1] * (s * (1 - t)) + q[2] * (s * t) + q[3] * ((1 - s) * t);
}

}  // namespace

std::string to_string(Model m) { return m == Model::homography ? "homography" : "bilinear"; }

Model model_from_string(const std::string& s) {
  if (s == "homography") return Model::homography;
  if (s == "bilinear") return Model::bilinear;
  throw InputError(fmt::format("calibration model '{}': expected homography or bilinear", s));
}

Calibration Calibration::fit(const std::vector<PointPair>& pairs_in, Model model, std::optional<LensDistortion> lens) {
  Calibration c;
  c.lens_ = std::move(lens);
  std::vector<PointPair> pairs = pairs_in;
  for (auto& p : pairs)
    if (std::isfinite(p.pixel.x) && std::isfinite(p.pixel.y)) p.pixel = c.undistort(p.pixel);
  if (pairs.size() < 4)
    throw InputError(fmt::format("calibration: {} point pairs, need at least 4", pairs.size()));
  if (pairs.size() > kMaxCalibrationPairs)
    throw InputError(fmt::format("calibration: {} point pairs, more than the {} jig fits (kMaxCalibrationPairs)",
                                 pairs.size(), kMaxCalibrationPairs));
  if (model == Model::bilinear && pairs.size() != 4)
    throw InputError(fmt::format("calibration (bilinear): {} point pairs, need exactly 4", pairs.size()));
  check_basic(pairs);
  check_general_position(pairs);
  c.model_ = model;
  if (model == Model::bilinear) {
    const auto q = order_quad(pairs);
    for (std::size_t i = 0; i < 4; ++i) {
      c.quad_px_[i] = q[i].pixel;
      c.quad_mm_[i] = q[i].table;
      for (const auto& p : pairs_in)  // keep the user's (distorted) pixel in pairs()
        if (p.table == q[i].table) c.pairs_.push_back(p);
    }
    return c;
  }
  c.pairs_ = pairs_in;
  std::vector<cv::Point2d> src, dst;
  for (const auto& p : pairs) {
    src.emplace_back(p.pixel.x, p.pixel.y);
    dst.emplace_back(p.table.x, p.table.y);
  }
  const cv::Mat H = cv::findHomography(src, dst, 0);
  if (H.empty() || !cv::checkRange(H) || std::abs(cv::determinant(H)) < 1e-300)
    throw InputError(fmt::format("calibration: no homography fits the {} pairs (degenerate configuration)", pairs.size()));
  c.H_ = mat_to_array(H);
  c.Hinv_ = mat_to_array(H.inv());
  return c;
}

Vec2d Calibration::undistort(Vec2d p) const {
  if (!lens_) return p;
  const cv::Mat K(3, 3, CV_64F, const_cast<double*>(lens_->camera_matrix.data()));
  const cv::Mat D(1, static_cast<int>(lens_->coefficients.size()), CV_64F, const_cast<double*>(lens_->coefficients.data()));
  std::vector<cv::Point2d> in{{p.x, p.y}}, out;
  cv::undistortPoints(in, out, K, D, cv::noArray(), K);
  return {out[0].x, out[0].y};
}

Vec2d Calibration::distort(Vec2d p) const {
  if (!lens_) return p;
  const auto& k = lens_->camera_matrix;
  const cv::Mat K(3, 3, CV_64F, const_cast<double*>(k.data()));
  const cv::Mat D(1, static_cast<int>(lens_->coefficients.size()), CV_64F, const_cast<double*>(lens_->coefficients.data()));
  // Normalised ray of the undistorted pixel, then projected with distortion.
  const double y = (p.y - k[5]) / k[4];
  const double x = (p.x - k[2] - k[1] * y) / k[0];
  std::vector<cv::Point3d> obj{{x, y, 1.0}};
  std::vector<cv::Point2d> img;
  cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, img);
  return {img[0].x, img[0].y};
}

Vec2d Calibration::to_table(Vec2d pixel) const {
  if (!std::isfinite(pixel.x) || !std::isfinite(pixel.y) || std::abs(pixel.x) > kMaxPixelCoordinate ||
      std::abs(pixel.y) > kMaxPixelCoordinate)
    throw InputError(fmt::format("calibration: pixel {} is not a pixel (coordinates must be finite, within +-{:g})",
                                 pt(pixel), kMaxPixelCoordinate));
  const Vec2d u = undistort(pixel);
  if (model_ == Model::homography) {
    const Vec2d x = apply_h(H_, u);
    if (!std::isfinite(x.x) || !std::isfinite(x.y))
      throw InputError(fmt::format("calibration: pixel {} maps to no table point (on the horizon of the homography)",
                                   pt(pixel)));
    return x;
  }
  const auto& qp = quad_px_;
  const auto& qt = quad_mm_;
  const auto st = inverse_bilinear(u, qp);
  if (!st || (*st)[0] < -kBilinearOutsideTol || (*st)[0] > 1 + kBilinearOutsideTol || (*st)[1] < -kBilinearOutsideTol ||
      (*st)[1] > 1 + kBilinearOutsideTol)
    throw InputError(fmt::format(
        "calibration (bilinear): pixel {} is outside the quad of the 4 calibration points; bilinear does not "
        "extrapolate (use --model homography, or calibration points around the work area)",
        pt(pixel)));
  return bilinear(qt, (*st)[0], (*st)[1]);
}

Vec2d Calibration::to_pixel(Vec2d table) const {
  if (model_ == Model::homography) return distort(apply_h(Hinv_, table));
  const auto& qp = quad_px_;
  const auto& qt = quad_mm_;
  const auto st = inverse_bilinear(table, qt);
  if (!st || (*st)[0] < -kBilinearOutsideTol || (*st)[0] > 1 + kBilinearOutsideTol || (*st)[1] < -kBilinearOutsideTol ||
      (*st)[1] > 1 + kBilinearOutsideTol)
    throw InputError(fmt::format("calibration (bilinear): table point {} mm is outside the calibration quad", pt(table)));
  return distort(bilinear(qp, (*st)[0], (*st)[1]));
}

double Calibration::mm_per_px(Vec2d p) const {
  constexpr double h = 0.5;
  const Vec2d dx = to_table({p.x + h, p.y}) - to_table({p.x - h, p.y});
  const Vec2d dy = to_table({p.x, p.y + h}) - to_table({p.x, p.y - h});
  return std::sqrt(std::abs(cross(dx, dy))) / (2 * h);
}

FitReport evaluate(const Calibration& c, const std::vector<PointPair>& pairs) {
  FitReport r;
  double ss = 0.0;
  for (const auto& p : pairs) {
    const double e = (c.to_table(p.pixel) - p.table).norm();
    r.residual_mm.push_back(e);
    ss += e * e;
    r.max_mm = std::max(r.max_mm, e);
  }
  r.rms_mm = pairs.empty() ? 0.0 : std::sqrt(ss / static_cast<double>(pairs.size()));
  if (c.model() == Model::homography && pairs.size() >= 5) {
    double sl = 0.0;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      std::vector<PointPair> rest;
      for (std::size_t j = 0; j < pairs.size(); ++j)
        if (j != i) rest.push_back(pairs[j]);
      double e = std::numeric_limits<double>::infinity();
      try {
        const Calibration ci = Calibration::fit(rest, Model::homography, c.lens());
        e = (ci.to_table(pairs[i].pixel) - pairs[i].table).norm();
      } catch (const InputError&) {
        // The rest is degenerate: this pair is essential; its LOO error is infinite.
      }
      r.loo_mm.push_back(e);
      sl += e * e;
    }
    r.loo_rms_mm = std::sqrt(sl / static_cast<double>(pairs.size()));
  }
  return r;
}

std::vector<PointPair> read_point_pairs(const std::filesystem::path& path) {
  const std::string src = path.string();
  const json::Json doc = json::parse(read_file(path), src);
  const json::Field root(doc, src);
  root.require_object();
  const json::Field arr = root["pairs"];
  if (arr.array_size() > kMaxCalibrationPairs)
    arr.fail(fmt::format("{} pairs, more than the {} jig fits", arr.array_size(), kMaxCalibrationPairs));
  std::vector<PointPair> out;
  for (std::size_t i = 0; i < arr.array_size(); ++i) {
    const json::Field p = arr[i];
    if (p.array_size() != 2) p.fail(fmt::format("expected [[u, v], [x, y]], got {}", json::brief(p.value())));
    out.push_back({p[std::size_t{0}].vec2(), p[std::size_t{1}].vec2()});
  }
  return out;
}

std::string point_pairs_to_json(const std::vector<PointPair>& pairs) {
  json::Json a = json::Json::array();
  for (const auto& p : pairs) a.push_back(json::Json::array({json::to_json(p.pixel), json::to_json(p.table)}));
  return json::Json{{"pairs", a}}.dump(2) + "\n";
}

std::string to_json(const Calibration& c) {
  json::Json j;
  j["format"] = kFormat;
  j["model"] = to_string(c.model());
  json::Json a = json::Json::array();
  for (const auto& p : c.pairs()) a.push_back(json::Json::array({json::to_json(p.pixel), json::to_json(p.table)}));
  j["pairs"] = a;
  if (c.model() == Model::homography) j["homography_table_from_pixel"] = c.homography();
  if (c.lens()) {
    const auto& l = *c.lens();
    j["lens"] = {{"camera_matrix", l.camera_matrix},
                 {"coefficients", l.coefficients},
                 {"image_size", {l.image_width, l.image_height}},
                 {"rms_px", l.rms_px}};
  }
  return j.dump(2) + "\n";
}

void save(const std::filesystem::path& path, const Calibration& c) { write_file_atomic(path, to_json(c)); }

Calibration parse(const std::string& text, const std::string& source) {
  const json::Json doc = json::parse(text, source);
  const json::Field root(doc, source);
  root.require_object();
  const std::string fmt_s = root["format"].string();
  if (fmt_s != kFormat)
    root["format"].fail(fmt::format("unsupported calibration format '{}', expected '{}'", fmt_s, kFormat));
  Model m = Model::homography;
  try {
    m = model_from_string(root["model"].string());
  } catch (const InputError& e) {
    root["model"].fail(e.what());
  }
  const json::Field arr = root["pairs"];
  std::vector<PointPair> pairs;
  for (std::size_t i = 0; i < arr.array_size(); ++i) {
    const json::Field p = arr[i];
    if (p.array_size() != 2) p.fail(fmt::format("expected [[u, v], [x, y]], got {}", json::brief(p.value())));
    pairs.push_back({p[std::size_t{0}].vec2(), p[std::size_t{1}].vec2()});
  }
  std::optional<LensDistortion> lens_opt;
  if (root.has("lens")) {
    const json::Field l = root["lens"];
    LensDistortion lens;
    const json::Field k = l["camera_matrix"];
    if (k.array_size() != 9) k.fail("expected 9 numbers (row-major 3x3)");
    for (std::size_t i = 0; i < 9; ++i) lens.camera_matrix[i] = k[i].number();
    const json::Field d = l["coefficients"];
    const std::size_t nd = d.array_size();
    if (nd != 4 && nd != 5 && nd != 8 && nd != 12 && nd != 14)
      d.fail(fmt::format("expected 4, 5, 8, 12 or 14 distortion coefficients, got {}", nd));
    for (std::size_t i = 0; i < nd; ++i) lens.coefficients.push_back(d[i].number());
    const json::Field sz = l["image_size"];
    if (sz.array_size() != 2) sz.fail("expected [width, height]");
    lens.image_width = static_cast<int>(sz[std::size_t{0}].positive_number());
    lens.image_height = static_cast<int>(sz[std::size_t{1}].positive_number());
    if (l.has("rms_px")) lens.rms_px = l["rms_px"].nonnegative_number();
    if (lens.camera_matrix[0] <= 0 || lens.camera_matrix[4] <= 0) k.fail("focal lengths must be > 0");
    lens_opt = lens;
  }
  try {
    return Calibration::fit(pairs, m, lens_opt);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", source, e.what()));
  }
}

Calibration load(const std::filesystem::path& path) { return parse(read_file(path), path.string()); }

LensDistortion calibrate_lens(const std::vector<std::filesystem::path>& images, int cols, int rows, double square_mm,
                              std::vector<std::string>* warnings) {
  if (cols < 2 || rows < 2 || cols > kMaxBoardCorners || rows > kMaxBoardCorners || !(square_mm > 0) ||
      !std::isfinite(square_mm))
    throw InputError(fmt::format("checkerboard: {}x{} inner corners, square {} mm: need 2x2 to {}x{} and a finite square > 0", cols,
                                 rows, square_mm, kMaxBoardCorners, kMaxBoardCorners));
  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> image_points;
  std::vector<cv::Point3f> board;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      board.emplace_back(static_cast<float>(c * square_mm), static_cast<float>(r * square_mm), 0.0f);
  cv::Size size;
  for (const auto& path : images) {
    // The bytes checked first (folder, permission, empty, truncated, absurd size: jig/core/image_file.hpp).
    const std::string bytes = read_image_file(path, "checkerboard image");
    cv::Mat img;
    try {
      img = jig::cvio::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data())),
                         cv::IMREAD_GRAYSCALE);
    } catch (const cv::Exception& e) {
      throw InputError(fmt::format("{}: cannot decode checkerboard image ({})", path.string(), e.err));
    }
    if (img.empty()) throw InputError(fmt::format("{}: cannot decode checkerboard image (corrupt or not an image)", path.string()));
    if (size.area() == 0) size = img.size();
    if (img.size() != size)
      throw InputError(fmt::format("{}: image is {}x{}, the first checkerboard image is {}x{}", path.string(), img.cols,
                                   img.rows, size.width, size.height));
    std::vector<cv::Point2f> corners;
    if (!cv::findChessboardCorners(img, {cols, rows}, corners,
                                   cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
      if (warnings) warnings->push_back(fmt::format("{}: checkerboard {}x{} not found, image skipped", path.string(), cols, rows));
      continue;
    }
    cv::cornerSubPix(img, corners, {5, 5}, {-1, -1},
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-3));
    image_points.push_back(corners);
    object_points.push_back(board);
  }
  if (image_points.size() < 3)
    throw InputError(fmt::format("checkerboard: board {}x{} found in {} of {} images, need at least 3", cols, rows,
                                 image_points.size(), images.size()));
  cv::Mat K, D;
  std::vector<cv::Mat> rv, tv;
  LensDistortion out;
  out.rms_px = cv::calibrateCamera(object_points, image_points, size, K, D, rv, tv);
  out.camera_matrix = mat_to_array(K);
  for (int i = 0; i < static_cast<int>(D.total()); ++i) out.coefficients.push_back(D.at<double>(i));
  out.image_width = size.width;
  out.image_height = size.height;
  return out;
}

}  // namespace jig::calib
