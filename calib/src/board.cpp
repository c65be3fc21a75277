#include "jig/calib/board.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include "jig/core/opencv_io.hpp"
#include <opencv2/imgproc.hpp>

#include "jig/core/assert.hpp"
#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"
#include "jig/core/image_file.hpp"

namespace jig::calib {
namespace {

double cross(Vec2d a, Vec2d b) { return a.x * b.y - a.y * b.x; }

// Mean grey level of a disc of radius r [px] around p; nullopt when it leaves the image.
std::optional<double> disc_mean(const cv::Mat& img, Vec2d p, double r) {
  const int x0 = static_cast<int>(std::floor(p.x - r)), x1 = static_cast<int>(std::ceil(p.x + r));
  const int y0 = static_cast<int>(std::floor(p.y - r)), y1 = static_cast<int>(std::ceil(p.y + r));
  if (x0 < 0 || y0 < 0 || x1 >= img.cols || y1 >= img.rows) return std::nullopt;
  double sum = 0;
  int n = 0;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if ((x - p.x) * (x - p.x) + (y - p.y) * (y - p.y) <= r * r) {
        sum += img.at<std::uint8_t>(y, x);
        ++n;
      }
  if (n == 0) return std::nullopt;
  return sum / n;
}

// One of the 8 symmetries of the corner grid: grid index (i, j) -> board index (bx, by).
struct GridMap {
  bool swap = false, flip_x = false, flip_y = false;
  int nx = 0, ny = 0;  // board corners along x_B, y_B
  std::array<int, 2> operator()(int i, int j, int nc, int nr) const {
    int a = swap ? j : i, b = swap ? i : j;
    const int na = swap ? nr : nc, nb = swap ? nc : nr;
    if (flip_x) a = na - 1 - a;
    if (flip_y) b = nb - 1 - b;
    return {a, b};
  }
};

Vec2d to_table(const Board& b, Vec2d p_B) {
  const double c = std::cos(b.angle_rad), s = std::sin(b.angle_rad);
  return {b.origin_W.x + c * p_B.x - s * p_B.y, b.origin_W.y + s * p_B.x + c * p_B.y};
}

cv::Mat decode_grey(const std::filesystem::path& path) {
  const std::string bytes = read_image_file(path, "board image");
  cv::Mat img;
  try {
    img = jig::cvio::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data())),
                       cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    throw InputError(fmt::format("{}: cannot decode board image ({})", display_name(path), e.err));
  }
  if (img.empty()) throw InputError(fmt::format("{}: cannot decode board image (corrupt or not an image)", display_name(path)));
  return img;
}

// cv::aruco's predefined dictionaries by the name after DICT_.
struct DictName {
  const char* name;
  cv::aruco::PREDEFINED_DICTIONARY_NAME id;
  int size;
};
constexpr DictName kDictionaries[] = {
    {"4X4_50", cv::aruco::DICT_4X4_50, 50},       {"4X4_100", cv::aruco::DICT_4X4_100, 100},
    {"4X4_250", cv::aruco::DICT_4X4_250, 250},    {"4X4_1000", cv::aruco::DICT_4X4_1000, 1000},
    {"5X5_50", cv::aruco::DICT_5X5_50, 50},       {"5X5_100", cv::aruco::DICT_5X5_100, 100},
    {"5X5_250", cv::aruco::DICT_5X5_250, 250},    {"5X5_1000", cv::aruco::DICT_5X5_1000, 1000},
    {"6X6_50", cv::aruco::DICT_6X6_50, 50},       {"6X6_100", cv::aruco::DICT_6X6_100, 100},
    {"6X6_250", cv::aruco::DICT_6X6_250, 250},    {"6X6_1000", cv::aruco::DICT_6X6_1000, 1000},
    {"7X7_50", cv::aruco::DICT_7X7_50, 50},       {"7X7_100", cv::aruco::DICT_7X7_100, 100},
    {"7X7_250", cv::aruco::DICT_7X7_250, 250},    {"7X7_1000", cv::aruco::DICT_7X7_1000, 1000},
};

const DictName* find_dictionary(const std::string& name) {
  for (const auto& d : kDictionaries)
    if (name == d.name) return &d;
  return nullptr;
}

double marker_of(const Board& b) { return b.marker_mm > 0 ? b.marker_mm : 0.7 * b.square_mm; }

cv::Ptr<cv::aruco::CharucoBoard> charuco_board(const Board& b) {
  const auto dict = cv::aruco::getPredefinedDictionary(find_dictionary(b.dictionary)->id);
  return cv::aruco::CharucoBoard::create(b.squares_w, b.squares_h, static_cast<float>(b.square_mm),
                                         static_cast<float>(marker_of(b)), dict);
}

std::optional<BoardCorners> find_charuco(const cv::Mat& img, const Board& b) {
  const auto board = charuco_board(b);
  std::vector<int> ids;
  std::vector<std::vector<cv::Point2f>> markers;
  cv::aruco::detectMarkers(img, board->dictionary, markers, ids);
  if (ids.empty()) return std::nullopt;
  std::vector<cv::Point2f> corners;
  std::vector<int> corner_ids;
  // Corners from the local homography of the markers around each, refined by cv::cornerSubPix.
  cv::aruco::interpolateCornersCharuco(markers, ids, img, board, corners, corner_ids);
  if (corners.size() < 4) return std::nullopt;
  // Refined again by cv::cornerSubPix in a window reaching at most 0.7 of the way
  // to the nearest marker's edge (the gap (s - marker) / 2 at the local scale of
  // the corners' homography): on rendered boards the interpolated corners were
  // 0.8-1.1 px off, as they come from the markers' corners.
  {
    std::vector<cv::Point2f> B;
    for (int id : corner_ids) {
      const cv::Point3f q = board->chessboardCorners[static_cast<std::size_t>(id)];
      B.emplace_back(q.x, q.y);
    }
    const cv::Mat H = cv::findHomography(B, corners, 0);
    if (!H.empty()) {
      double scale = 1e300;  // [px/mm], smallest over the corners
      for (const auto& q : B) {
        std::vector<cv::Point2f> in{q, q + cv::Point2f(1, 0), q + cv::Point2f(0, 1)}, o;
        cv::perspectiveTransform(in, o, H);
        scale = std::min({scale, cv::norm(o[1] - o[0]), cv::norm(o[2] - o[0])});
      }
      const double gap_px = 0.5 * (b.square_mm - marker_of(b)) * scale;
      const int w = std::clamp(static_cast<int>(0.7 * gap_px), 2, 10);
      cv::cornerSubPix(img, corners, {w, w}, {-1, -1}, cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
    }
  }
  BoardCorners out;
  out.width = img.cols;
  out.height = img.rows;
  const double s = b.square_mm;
  for (std::size_t k = 0; k < corners.size(); ++k) {
    const cv::Point3f q = board->chessboardCorners[static_cast<std::size_t>(corner_ids[k])];
    out.pixel.push_back({corners[k].x, corners[k].y});
    out.B.push_back({q.x - s, (b.squares_h - 1) * s - q.y});
  }
  return out;
}

}  // namespace

void check_board(const Board& b) {
  const int lo = 3, hi = kMaxBoardCorners + 1;
  if (b.squares_w < lo || b.squares_h < lo || b.squares_w > hi || b.squares_h > hi)
    throw InputError(fmt::format("board of {}x{} squares: need {} to {} squares per side", b.squares_w, b.squares_h, lo, hi));
  if (b.pattern == Pattern::chessboard && (b.squares_w + b.squares_h) % 2 == 0)
    throw InputError(fmt::format(
        "board of {}x{} squares looks the same after a half turn, so its corners cannot be named: use a board with an "
        "odd number of squares on one side and an even number on the other (e.g. 10x7)",
        b.squares_w, b.squares_h));
  if (!std::isfinite(b.square_mm) || !(b.square_mm > 0) || b.square_mm > 1000)
    throw InputError(fmt::format("board square size {} mm: expected a finite size in (0, 1000] mm", b.square_mm));
  if (!std::isfinite(b.origin_W.x) || !std::isfinite(b.origin_W.y) || std::abs(b.origin_W.x) > 1e6 ||
      std::abs(b.origin_W.y) > 1e6)
    throw InputError(fmt::format("board origin ({}, {}) mm: expected finite coordinates within +-1e6 mm", b.origin_W.x,
                                 b.origin_W.y));
  if (!std::isfinite(b.angle_rad) || std::abs(b.angle_rad) > 1e3)
    throw InputError(fmt::format("board angle {} rad: expected a finite angle", b.angle_rad));
  if (b.pattern == Pattern::charuco) {
    if (!std::isfinite(b.marker_mm) || b.marker_mm < 0 || !(marker_of(b) < b.square_mm))
      throw InputError(fmt::format("ChArUco marker size {} mm: expected a finite size in (0, {}) mm (smaller than a square)",
                                   b.marker_mm, b.square_mm));
    const DictName* d = find_dictionary(b.dictionary);
    if (!d) {
      std::string names;
      for (const auto& k : kDictionaries) names += std::string(names.empty() ? "" : ", ") + k.name;
      throw InputError(fmt::format("ArUco dictionary '{}': expected one of {}", b.dictionary.substr(0, 40), names));
    }
    const int markers = b.squares_w * b.squares_h / 2;
    if (markers > d->size)
      throw InputError(fmt::format("ChArUco board of {}x{} squares has {} markers, more than the {} of DICT_{}",
                                   b.squares_w, b.squares_h, markers, d->size, b.dictionary));
  }
}

std::string describe(const Board& b) {
  if (b.pattern == Pattern::charuco)
    return fmt::format("ChArUco board of {}x{} squares (DICT_{})", b.squares_w, b.squares_h, b.dictionary);
  return fmt::format("chessboard of {}x{} squares ({}x{} inner corners)", b.squares_w, b.squares_h, b.squares_w - 1,
                     b.squares_h - 1);
}

std::pair<int, int> parse_squares(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X'))
    throw InputError(fmt::format("--squares '{}': expected WxH, the squares along the board's two sides (e.g. 10x7)",
                                 text.substr(0, 40)));
  return {w, h};
}

std::optional<BoardCorners> find_board(const GreyView& view, const Board& b, const std::string& source) {
  check_board(b);
  JIG_ASSERT(view.data != nullptr && view.width > 0 && view.height > 0, "find_board: empty image");
  const cv::Mat img(view.height, view.width, CV_8U, const_cast<std::uint8_t*>(view.data), view.step);
  if (b.pattern == Pattern::charuco) return find_charuco(img, b);
  const int nc = b.squares_w - 1, nr = b.squares_h - 1;  // OpenCV's patternSize
  std::vector<cv::Point2f> found;
  // The sector-based detector, then cv::cornerSubPix in a window of 0.4 of the
  // smallest corner spacing (so it never reaches the next corner). On rendered
  // boards (tests/calib/test_board.cpp) that gave 0.04 px rms against the
  // detector's own 0.05-0.07 px (its CALIB_CB_ACCURACY: 0.045 px at 4x the
  // time). The older quad-based cv::findChessboardCorners is not used: given a
  // pattern size other than the board's it searched for 12 s on an 800x600
  // image where this detector gives up in 0.4 s.
  const cv::Size pattern(nc, nr);
  if (!cv::findChessboardCornersSB(img, pattern, found, cv::CALIB_CB_NORMALIZE_IMAGE)) return std::nullopt;
  JIG_ASSERT(static_cast<int>(found.size()) == nc * nr, "findChessboardCornersSB: corner count");
  double spacing = 1e300;
  for (int j = 0; j < nr; ++j)
    for (int i = 0; i < nc; ++i) {
      const cv::Point2f p = found[static_cast<std::size_t>(j * nc + i)];
      if (i + 1 < nc) spacing = std::min(spacing, cv::norm(found[static_cast<std::size_t>(j * nc + i + 1)] - p));
      if (j + 1 < nr) spacing = std::min(spacing, cv::norm(found[static_cast<std::size_t>((j + 1) * nc + i)] - p));
    }
  const int w = std::clamp(static_cast<int>(0.4 * spacing), 2, 15);
  cv::cornerSubPix(img, found, {w, w}, {-1, -1}, cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
  auto px = [&](int i, int j) { return Vec2d{found[static_cast<std::size_t>(j * nc + i)].x, found[static_cast<std::size_t>(j * nc + i)].y}; };
  // Colour of the 4 outer corner squares, each against its neighbour along
  // the board's edge (of the other colour): dark when darker than that one.
  // The centres are extrapolated from the grid corner c and its neighbours
  // ci, cj along the two grid directions (local, so distortion does not matter):
  // the outer square at c - (ci - c)/2 - (cj - c)/2, its neighbour at c + (ci - c)/2 - (cj - c)/2.
  const std::array<std::array<int, 4>, 4> corners{{{0, 0, 1, 1}, {nc - 1, 0, -1, 1}, {0, nr - 1, 1, -1}, {nc - 1, nr - 1, -1, -1}}};
  std::array<int, 4> dark{};  // 1 dark, 0 light, -1 unknown (off the image)
  for (std::size_t k = 0; k < 4; ++k) {
    const auto [i, j, di, dj] = corners[k];
    const Vec2d c = px(i, j), ei = (px(i + di, j) - c) * 0.5, ej = (px(i, j + dj) - c) * 0.5;
    const Vec2d outer = c - ei - ej, beside = c + ei - ej;
    const double r = std::max(1.0, 0.4 * std::min(ei.norm(), ej.norm()));
    const auto mo = disc_mean(img, outer, r), mb = disc_mean(img, beside, r);
    dark[k] = (mo && mb) ? (*mo < *mb ? 1 : 0) : -1;
  }
  // The dark pair must share a side of the grid: {0,1} j = 0, {2,3} j = nr-1, {0,2} i = 0, {1,3} i = nc-1.
  const std::array<std::array<int, 2>, 4> sides{{{0, 1}, {2, 3}, {0, 2}, {1, 3}}};
  int side = -1;
  for (int s = 0; s < 4; ++s) {
    const auto [p, q] = sides[static_cast<std::size_t>(s)];
    bool ok = dark[static_cast<std::size_t>(p)] == 1 && dark[static_cast<std::size_t>(q)] == 1;
    for (int k = 0; k < 4; ++k)
      if (k != p && k != q && dark[static_cast<std::size_t>(k)] != 0) ok = false;
    if (ok) side = s;
  }
  if (side < 0)
    throw InputError(fmt::format(
        "{}: {} found, but not which side has the black corner squares (corner squares dark: {} {} {} {}; "
        "is the whole board, with its outer squares, in the image?)",
        source, describe(b), dark[0], dark[1], dark[2], dark[3]));
  // The symmetry putting the dark side at y_B = 0 with B right-handed seen from
  // above: in the image (v down) x_B cross y_B < 0.
  std::optional<GridMap> chosen;
  for (int m = 0; m < 8; ++m) {
    GridMap g{(m & 4) != 0, (m & 1) != 0, (m & 2) != 0, 0, 0};
    g.nx = g.swap ? nr : nc;
    g.ny = g.swap ? nc : nr;
    const auto [p, q] = sides[static_cast<std::size_t>(side)];
    if (g(corners[static_cast<std::size_t>(p)][0], corners[static_cast<std::size_t>(p)][1], nc, nr)[1] != 0 ||
        g(corners[static_cast<std::size_t>(q)][0], corners[static_cast<std::size_t>(q)][1], nc, nr)[1] != 0)
      continue;
    // Pixels of board corners (0,0), (1,0), (0,1): invert g by search (small grids).
    std::array<Vec2d, 3> at{};
    for (int j = 0; j < nr; ++j)
      for (int i = 0; i < nc; ++i) {
        const auto bxy = g(i, j, nc, nr);
        if (bxy[0] == 0 && bxy[1] == 0) at[0] = px(i, j);
        if (bxy[0] == 1 && bxy[1] == 0) at[1] = px(i, j);
        if (bxy[0] == 0 && bxy[1] == 1) at[2] = px(i, j);
      }
    if (cross(at[1] - at[0], at[2] - at[0]) < 0) chosen = g;
  }
  JIG_ASSERT(chosen.has_value(), "exactly one of the two maps along the dark side is right-handed");
  BoardCorners out;
  out.width = view.width;
  out.height = view.height;
  for (int j = 0; j < nr; ++j)
    for (int i = 0; i < nc; ++i) {
      const auto bxy = chosen.value()(i, j, nc, nr);
      out.pixel.push_back(px(i, j));
      out.B.push_back({bxy[0] * b.square_mm, bxy[1] * b.square_mm});
    }
  return out;
}

BoardCalibration calibrate_from_views(std::vector<BoardCorners> views, const Board& b, bool distortion) {
  JIG_ASSERT(!views.empty(), "calibrate_from_views: no view");
  check_board(b);
  BoardCalibration out;
  if (distortion) {
    std::vector<std::vector<cv::Point3f>> object;
    std::vector<std::vector<cv::Point2f>> image;
    for (const auto& v : views) {
      JIG_ASSERT(v.width == views[0].width && v.height == views[0].height, "views of one size");
      std::vector<cv::Point3f> o;
      std::vector<cv::Point2f> p;
      for (std::size_t k = 0; k < v.pixel.size(); ++k) {
        o.emplace_back(static_cast<float>(v.B[k].x), static_cast<float>(v.B[k].y), 0.0f);
        p.emplace_back(static_cast<float>(v.pixel[k].x), static_cast<float>(v.pixel[k].y));
      }
      object.push_back(std::move(o));
      image.push_back(std::move(p));
    }
    // A webcam's lens: radial k1, k2; tangential terms and k3 are not
    // determined by a few views of one board and only add noise.
    int flags = cv::CALIB_ZERO_TANGENT_DIST | cv::CALIB_FIX_K3;
    const cv::Size size(views[0].width, views[0].height);
    cv::Mat K = cv::Mat::eye(3, 3, CV_64F), D;
    if (views.size() < 3) {
      // One or two planar views cannot fix the principal point too.
      flags |= cv::CALIB_FIX_PRINCIPAL_POINT | cv::CALIB_FIX_ASPECT_RATIO;
    }
    std::vector<cv::Mat> rv, tv;
    LensDistortion lens;
    try {
      lens.rms_px = cv::calibrateCamera(object, image, size, K, D, rv, tv, flags);
    } catch (const cv::Exception& e) {
      throw InputError(fmt::format("lens distortion from {} board views: OpenCV's calibration failed ({})", views.size(),
                                   e.err));
    }
    if (!cv::checkRange(K) || !cv::checkRange(D) || !(K.at<double>(0, 0) > 0) || !(K.at<double>(1, 1) > 0))
      throw InputError(fmt::format("lens distortion from {} board views: no finite camera fits (views too alike?)",
                                   views.size()));
    for (int i = 0; i < 9; ++i) lens.camera_matrix[static_cast<std::size_t>(i)] = K.at<double>(i / 3, i % 3);
    for (int i = 0; i < static_cast<int>(D.total()); ++i) lens.coefficients.push_back(D.at<double>(i));
    lens.image_width = size.width;
    lens.image_height = size.height;
    out.lens = lens;
  }
  std::vector<PointPair> pairs;
  for (std::size_t k = 0; k < views[0].pixel.size(); ++k) pairs.push_back({views[0].pixel[k], to_table(b, views[0].B[k])});
  out.calib = Calibration::fit(pairs, Model::homography, out.lens);
  out.fit = evaluate(out.calib, pairs);
  out.views = std::move(views);
  return out;
}

BoardCalibration calibrate_from_board(const std::vector<std::filesystem::path>& images, const Board& b, bool distortion) {
  check_board(b);
  if (images.empty()) throw InputError("calib board: no image given");
  std::vector<BoardCorners> views;
  cv::Size size;
  for (const auto& path : images) {
    const cv::Mat img = decode_grey(path);
    if (size.area() == 0) size = img.size();
    if (img.size() != size)
      throw InputError(fmt::format("{}: image is {}x{}, the first board image is {}x{} (one camera, one size)",
                                   display_name(path), img.cols, img.rows, size.width, size.height));
    auto found = find_board({img.data, img.cols, img.rows, img.step}, b, display_name(path));
    if (!found)
      throw InputError(fmt::format("{}: {} not found{}", display_name(path), describe(b),
                                   b.pattern == Pattern::charuco ? " (fewer than 4 corners)" : ""));
    views.push_back(std::move(*found));
  }
  return calibrate_from_views(std::move(views), b, distortion);
}

GreyImage draw_board(const Board& b, double px_per_mm) {
  check_board(b);
  if (!std::isfinite(px_per_mm) || !(px_per_mm > 0) || px_per_mm > 100)
    throw InputError(fmt::format("board picture at {} px/mm: expected (0, 100] px/mm", px_per_mm));
  // A square under kMinSquarePx pixels prints as mush (and a 0-pixel board is no image at all).
  constexpr double kMinSquarePx = 4;
  if (b.square_mm * px_per_mm < kMinSquarePx)
    throw InputError(fmt::format("board picture at {} px/mm: squares of {} mm would be {:.3g} px; need at least {} px",
                                 px_per_mm, b.square_mm, b.square_mm * px_per_mm, kMinSquarePx));
  // The chessboard with its odd side along x_B; either board with a margin of one square.
  const bool charuco = b.pattern == Pattern::charuco;
  const int nx = charuco || b.squares_w % 2 == 1 ? b.squares_w : b.squares_h;
  const int ny = charuco || b.squares_w % 2 == 1 ? b.squares_h : b.squares_w;
  const double w_mm = (nx + 2) * b.square_mm, h_mm = (ny + 2) * b.square_mm;
  if (w_mm * px_per_mm * h_mm * px_per_mm > static_cast<double>(kMaxImagePixels))
    throw InputError(fmt::format("board picture of {:.0f}x{:.0f} mm at {} px/mm: more than {} pixels", w_mm, h_mm,
                                 px_per_mm, kMaxImagePixels));
  const int W = static_cast<int>(std::lround(w_mm * px_per_mm)), H = static_cast<int>(std::lround(h_mm * px_per_mm));
  cv::Mat img(H, W, CV_8U, cv::Scalar(255));
  const int m = static_cast<int>(std::lround(b.square_mm * px_per_mm));  // margin [px]
  if (charuco) {
    cv::Mat inner;
    charuco_board(b)->draw(cv::Size(W - 2 * m, H - 2 * m), inner, 0, 1);
    inner.copyTo(img(cv::Rect(m, m, inner.cols, inner.rows)));
  } else {
    // Square (ix, iy) of B (ix, iy from -1; (-1, -1) at the bottom left, black) is black when ix + iy is even.
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const double xb = (x + 0.5) / px_per_mm - 2 * b.square_mm, yb = (H - y - 0.5) / px_per_mm - 2 * b.square_mm;
        const int ix = static_cast<int>(std::floor(xb / b.square_mm)), iy = static_cast<int>(std::floor(yb / b.square_mm));
        if (ix >= -1 && iy >= -1 && ix <= nx - 2 && iy <= ny - 2 && (ix + iy) % 2 == 0) img.at<std::uint8_t>(y, x) = 0;
      }
  }
  GreyImage out;
  out.width = W;
  out.height = H;
  out.pixels.assign(img.datastart, img.dataend);
  return out;
}

}  // namespace jig::calib
