// Calibration from a printed chessboard (calib/board.hpp) on boards rendered
// through a known camera (board_render.hpp: perspective, radial distortion k1,
// blur, noise): the corners land in the board frame the header defines, and
// table points across the whole sheet (not board corners) map back within the
// error measured here, against a homography fitted to 4 or 8 hand-clicked marks.
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include "jig/core/opencv_io.hpp"
#include <nlohmann/json.hpp>
#include <random>

#include "../common/test_support.hpp"
#include "board_render.hpp"
#include "jig/calib/board.hpp"
#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"

using jig::Vec2d;
using namespace jig::calib;
using jig::test::SheetScene;
using jig::test::SimCamera;
namespace fs = std::filesystem;

namespace {

SheetScene default_scene(double angle = 0.0) {
  SheetScene s;
  s.board.squares_w = 9;  // odd side along x_B
  s.board.squares_h = 6;
  s.board.square_mm = 22.0;
  s.board.origin_W = {60.0, 50.0};
  s.board.angle_rad = angle;
  return s;
}

// A camera above the sheet: height h [mm], tilted by `tilt` [rad] towards azimuth az, image x along yaw.
SimCamera camera_over(const SheetScene& s, std::mt19937& rng, double h_lo, double h_hi, double tilt_max, double k1) {
  std::uniform_real_distribution<double> U(0, 1);
  const Vec2d T{s.sheet.x / 2 + (U(rng) - 0.5) * 30, s.sheet.y / 2 + (U(rng) - 0.5) * 30};
  const double h = h_lo + (h_hi - h_lo) * U(rng), tilt = tilt_max * U(rng), az = 2 * std::numbers::pi * U(rng);
  const double yaw = 2 * std::numbers::pi * U(rng);
  const double d = h * std::tan(tilt);
  SimCamera c = SimCamera::looking_at({T.x + d * std::cos(az), T.y + d * std::sin(az), h}, T, yaw);
  c.k1 = k1;
  c.cx = c.width / 2.0 + (U(rng) - 0.5) * 16;
  c.cy = c.height / 2.0 + (U(rng) - 0.5) * 16;
  return c;
}

BoardCorners find(const cv::Mat& img, const Board& b) {
  auto c = find_board({img.data, img.cols, img.rows, img.step}, b, "render");
  if (!c) throw std::runtime_error("board not found in a render");
  return *c;
}

bool inside(const SimCamera& c, Vec2d px, double margin) {
  return px.x > margin && px.y > margin && px.x < c.width - margin && px.y < c.height - margin;
}

// Held-out error [mm] of `calib` over table points spread over the whole sheet
// that the camera sees: |to_table(project(p)) - p|. Appends to `errors`.
void held_out(const Calibration& calib, const SimCamera& cam, const SheetScene& s, std::mt19937& rng,
              std::vector<double>& errors) {
  std::uniform_real_distribution<double> ux(0, s.sheet.x), uy(0, s.sheet.y);
  for (int k = 0; k < 300; ++k) {
    const Vec2d p{ux(rng), uy(rng)};
    const Vec2d px = cam.project(p);
    if (!inside(cam, px, 2)) continue;
    errors.push_back((calib.to_table(px) - p).norm());
  }
}

// A homography fitted to n marks clicked with `sd` px of noise per axis: the 4
// sheet corners inset 10 mm, then the 4 edge midpoints.
Calibration hand_marked(const SimCamera& cam, const SheetScene& s, int n, double sd, std::mt19937& rng) {
  const double X = s.sheet.x, Y = s.sheet.y;
  const std::vector<Vec2d> marks{{10, 10}, {X - 10, 10}, {X - 10, Y - 10}, {10, Y - 10},
                                 {X / 2, 10}, {X - 10, Y / 2}, {X / 2, Y - 10}, {10, Y / 2}};
  std::normal_distribution<double> noise(0, sd);
  std::vector<PointPair> pairs;
  for (int i = 0; i < n; ++i) {
    const Vec2d px = cam.project(marks[static_cast<std::size_t>(i)]);
    pairs.push_back({px + Vec2d{noise(rng), noise(rng)}, marks[static_cast<std::size_t>(i)]});
  }
  return Calibration::fit(pairs);
}

struct Stat {
  double rms = 0, max = 0;
  std::size_t n = 0;
};
Stat stat(const std::vector<double>& e) {
  Stat s;
  double ss = 0;
  for (double x : e) {
    ss += x * x;
    s.max = std::max(s.max, x);
  }
  s.n = e.size();
  s.rms = e.empty() ? 0 : std::sqrt(ss / static_cast<double>(e.size()));
  return s;
}

}  // namespace

TEST(BoardRender, ProjectionInvertsInClosedForm) {
  std::mt19937 rng(1);
  const SheetScene s = default_scene();
  for (double k1 : {0.0, -0.2, 0.1}) {
    const SimCamera c = camera_over(s, rng, 500, 600, 0.4, k1);
    std::uniform_real_distribution<double> ux(0, 300), uy(0, 220);
    for (int k = 0; k < 1000; ++k) {
      const Vec2d p{ux(rng), uy(rng)};
      ASSERT_LT((c.back_project(c.project(p)) - p).norm(), 1e-9) << k1;
    }
  }
}

// Corners found in every rotation of the board on the image, in the board frame of
// board.hpp: each within 0.25 px of where the camera puts that board point (a wrong
// corner is a square, tens of px, away).
TEST(Board, CornersLandInTheBoardFrameAtAnyRotation) {
  std::mt19937 rng(2);
  const int n = jig::test::cases(4);
  double worst = 0;
  for (int k = 0; k < n; ++k) {
    const SheetScene s = default_scene(k % 2 ? 0.3 : 0.0);
    const SimCamera cam = camera_over(s, rng, 480, 560, 0.35, k % 3 == 0 ? -0.15 : 0.0);
    const cv::Mat img = jig::test::render(cam, s, 0.7, 2.0, 100 + k);
    const BoardCorners c = find(img, s.board);
    const auto truth = s.corners_W();
    ASSERT_EQ(c.pixel.size(), truth.size());
    for (std::size_t i = 0; i < truth.size(); ++i) {
      // Board frame -> table, as the header says.
      const double ca = std::cos(s.board.angle_rad), sa = std::sin(s.board.angle_rad);
      const Vec2d w = s.board.origin_W + Vec2d{ca * c.B[i].x - sa * c.B[i].y, sa * c.B[i].x + ca * c.B[i].y};
      ASSERT_LT((cam.project(w) - c.pixel[i]).norm(), 0.25)
          << "pose " << k << " corner " << i << " board (" << c.B[i].x << ", " << c.B[i].y << ")";
      worst = std::max(worst, (cam.project(w) - c.pixel[i]).norm());
    }
  }
  std::printf("corner error over %d poses: max %.3f px\n", n, worst);
}

// The "Must show": held-out point error [mm] over the whole sheet, board vs hand marks,
// under perspective and under radial distortion (k1 = -0.2).
TEST(Board, HeldOutErrorAgainstHandMarkedHomography) {
  const int poses = jig::test::cases(5);
  const double click_sd = 0.75;  // [px] per axis
  struct Row {
    std::vector<double> board1, board1_lens, boardN_lens, hand4, hand8;
  };
  std::array<Row, 2> rows;
  const std::array<double, 2> k1s{0.0, -0.2};
  for (std::size_t r = 0; r < 2; ++r) {
    std::mt19937 rng(40 + static_cast<unsigned>(r));
    for (int k = 0; k < poses; ++k) {
      const SheetScene s = default_scene();
      const SimCamera cam = camera_over(s, rng, 520, 600, 0.35, k1s[r]);
      std::vector<BoardCorners> views{find(jig::test::render(cam, s, 0.7, 2.0, 1000 + k), s.board)};
      const BoardCalibration one = calibrate_from_views(views, s.board, false);
      held_out(one.calib, cam, s, rng, rows[r].board1);
      held_out(calibrate_from_views(views, s.board, true).calib, cam, s, rng, rows[r].board1_lens);
      // 4 more views of the board, the camera closer and tilted more (the same lens).
      if (k < 2) {
        for (int v = 0; v < 4; ++v) {
          SimCamera c2 = camera_over(s, rng, 330, 420, 0.6, k1s[r]);
          c2.cx = cam.cx;
          c2.cy = cam.cy;
          views.push_back(find(jig::test::render(c2, s, 0.7, 2.0, 2000 + 10 * k + v), s.board));
        }
        held_out(calibrate_from_views(views, s.board, true).calib, cam, s, rng, rows[r].boardN_lens);
      }
      held_out(hand_marked(cam, s, 4, click_sd, rng), cam, s, rng, rows[r].hand4);
      held_out(hand_marked(cam, s, 8, click_sd, rng), cam, s, rng, rows[r].hand8);
    }
  }
  std::printf("held-out table points over a 300x220 mm sheet, %d poses (rms / max mm):\n", poses);
  std::printf("%-22s %-18s %-18s %-18s %-18s %-18s\n", "camera", "board 1 view", "board 1 view+dist", "board 5 views+dist",
              "hand 4 marks", "hand 8 marks");
  for (std::size_t r = 0; r < 2; ++r) {
    const auto f = [](const std::vector<double>& e) {
      const Stat s = stat(e);
      return fmt::format("{:.3f} / {:.3f}", s.rms, s.max);
    };
    std::printf("%-22s %-18s %-18s %-18s %-18s %-18s\n", r == 0 ? "perspective" : "perspective + k1 -0.2",
                f(rows[r].board1).c_str(), f(rows[r].board1_lens).c_str(), f(rows[r].boardN_lens).c_str(),
                f(rows[r].hand4).c_str(), f(rows[r].hand8).c_str());
    RecordProperty(fmt::format("row{}_board1_rms_mm", r), fmt::format("{:.4f}", stat(rows[r].board1).rms));
    RecordProperty(fmt::format("row{}_boardN_lens_rms_mm", r), fmt::format("{:.4f}", stat(rows[r].boardN_lens).rms));
    RecordProperty(fmt::format("row{}_hand8_rms_mm", r), fmt::format("{:.4f}", stat(rows[r].hand8).rms));
  }
  // The table as data (copied to bench/calib/results/board_heldout.json).
  nlohmann::json out{{"test", "Board.HeldOutErrorAgainstHandMarkedHomography"}, {"poses", poses}, {"click_sd_px", click_sd},
                     {"sheet_mm", {300, 220}}, {"image_px", {640, 480}}, {"rows", nlohmann::json::array()}};
  for (std::size_t r = 0; r < 2; ++r) {
    nlohmann::json row{{"k1", k1s[r]}};
    for (const auto& [name, e] : std::vector<std::pair<std::string, const std::vector<double>*>>{
             {"board_1_view", &rows[r].board1}, {"board_1_view_distortion", &rows[r].board1_lens},
             {"board_5_views_distortion", &rows[r].boardN_lens}, {"hand_4_marks", &rows[r].hand4}, {"hand_8_marks", &rows[r].hand8}}) {
      const Stat st = stat(*e);
      row[name] = {{"rms_mm", st.rms}, {"max_mm", st.max}, {"points", st.n}};
    }
    out["rows"].push_back(row);
  }
  jig::write_file_atomic(fs::path(JIG_TEST_TMP) / "board_heldout.json", out.dump(2) + "\n");
  for (const auto& row : rows) ASSERT_GT(row.board1.size(), 100u);
  // Perspective only: the board beats hand marks and is well under 0.2 mm.
  EXPECT_LT(stat(rows[0].board1).rms, 0.1);
  EXPECT_LT(stat(rows[0].board1).max, 0.3);
  EXPECT_LT(stat(rows[0].board1).rms, stat(rows[0].hand8).rms);
  EXPECT_LT(stat(rows[0].boardN_lens).rms, 0.15);  // a lens fitted where there is none costs little
  // Radial distortion: a homography alone (board or marks) is off by millimetres
  // beyond the board; with the lens from 5 views it is back under 0.3 mm.
  EXPECT_GT(stat(rows[1].board1).max, 1.0);
  EXPECT_GT(stat(rows[1].hand8).max, 1.0);
  EXPECT_LT(stat(rows[1].boardN_lens).rms, 0.3);
  EXPECT_LT(stat(rows[1].boardN_lens).rms, stat(rows[1].board1).rms / 3);
}

TEST(Board, Errors) {
  Board b;
  b.squares_w = 8;
  b.squares_h = 8;
  b.square_mm = 20;
  auto m = jig::test::error_of<jig::InputError>([&] { check_board(b); });
  EXPECT_NE(m.find("8x8 squares looks the same after a half turn"), std::string::npos) << m;
  b.squares_h = 2;
  m = jig::test::error_of<jig::InputError>([&] { check_board(b); });
  EXPECT_NE(m.find("need 3 to"), std::string::npos) << m;
  b.squares_h = 7;
  b.square_mm = std::nan("");
  m = jig::test::error_of<jig::InputError>([&] { check_board(b); });
  EXPECT_NE(m.find("square size nan mm"), std::string::npos) << m;
  m = jig::test::error_of<jig::InputError>([&] { parse_squares("10by7"); });
  EXPECT_NE(m.find("--squares '10by7': expected WxH"), std::string::npos) << m;
  EXPECT_EQ(parse_squares("10x7"), std::make_pair(10, 7));

  // No board in the image: the file and the pattern named.
  const fs::path dir = fs::path(JIG_TEST_TMP) / "board_errors";
  fs::create_directories(dir);
  jig::cvio::imwrite((dir / "blank.png").string(), cv::Mat(300, 400, CV_8U, cv::Scalar(200)));
  const SheetScene s = default_scene();
  m = jig::test::error_of<jig::InputError>([&] { calibrate_from_board({dir / "blank.png"}, s.board, false); });
  EXPECT_EQ(m, (dir / "blank.png").string() + ": chessboard of 9x6 squares (8x5 inner corners) not found");
  // A board of another size than said: not found either.
  std::mt19937 rng(5);
  const SimCamera cam = camera_over(s, rng, 520, 540, 0.1, 0.0);
  jig::cvio::imwrite((dir / "board.png").string(), jig::test::render(cam, s, 0.7, 2.0, 9));
  Board other = s.board;
  other.squares_w = 7;
  m = jig::test::error_of<jig::InputError>([&] { calibrate_from_board({dir / "board.png"}, other, false); });
  EXPECT_NE(m.find("board.png: chessboard of 7x6 squares (6x5 inner corners) not found"), std::string::npos) << m;
  // Images of different sizes.
  m = jig::test::error_of<jig::InputError>([&] { calibrate_from_board({dir / "board.png", dir / "blank.png"}, s.board, true); });
  EXPECT_NE(m.find("blank.png: image is 400x300, the first board image is 640x480"), std::string::npos) << m;
  m = jig::test::error_of<jig::InputError>([&] { calibrate_from_board({dir / "missing.png"}, s.board, false); });
  EXPECT_NE(m.find("missing.png"), std::string::npos) << m;
  // The squares given in the other order find the same corners.
  Board swapped = s.board;
  std::swap(swapped.squares_w, swapped.squares_h);
  const auto a = calibrate_from_board({dir / "board.png"}, s.board, false);
  const auto c = calibrate_from_board({dir / "board.png"}, swapped, false);
  ASSERT_EQ(a.views[0].B.size(), c.views[0].B.size());
  for (std::size_t i = 0; i < a.views[0].B.size(); ++i)  // the same board point at the same pixel (in another order)
    for (std::size_t k = 0; k < c.views[0].B.size(); ++k)
      if ((a.views[0].pixel[i] - c.views[0].pixel[k]).norm() < 1.0) {
        EXPECT_EQ(a.views[0].B[i].x, c.views[0].B[k].x);
        EXPECT_EQ(a.views[0].B[i].y, c.views[0].B[k].y);
      }
  // The CALIB file round-trips with the board's pairs.
  save(dir / "calib.json", a.calib);
  const Calibration back = load(dir / "calib.json");
  EXPECT_LT((back.to_table({320, 240}) - a.calib.to_table({320, 240})).norm(), 1e-9);
  EXPECT_EQ(back.pairs().size(), 40u);
}

#ifdef JIG_EXE
// `jig calib board`: the CALIB it writes maps a held-out pixel as the library does;
// a board not found is one line naming the file and the pattern, exit 2.
TEST(CalibBoardCli, WritesTheCalibAndRefusesClearly) {
  if (!fs::exists(JIG_EXE)) GTEST_SKIP() << JIG_EXE << " not built";
  const fs::path dir = fs::path(JIG_TEST_TMP) / "board_cli";
  fs::create_directories(dir);
  SheetScene s = default_scene(0.2);
  std::mt19937 rng(8);
  const SimCamera cam = camera_over(s, rng, 520, 560, 0.3, 0.0);
  jig::cvio::imwrite((dir / "board.png").string(), jig::test::render(cam, s, 0.7, 2.0, 3));
  jig::cvio::imwrite((dir / "blank.png").string(), cv::Mat(300, 400, CV_8U, cv::Scalar(200)));
  const std::string exe = JIG_EXE, d = dir.string();
  ASSERT_EQ(std::system(fmt::format("{} calib board {}/board.png --squares 9x6 --size 22 --origin 60,50 --angle {} -o {}/c.json "
                                    "--overlay {}/overlay.png --json > {}/out.json 2> {}/err.txt",
                                    exe, d, 0.2 * 180 / std::numbers::pi, d, d, d, d)
                            .c_str()),
            0)
      << jig::read_file(dir / "err.txt");
  EXPECT_NE(jig::read_file(dir / "out.json").find("\"corners\":40"), std::string::npos) << jig::read_file(dir / "out.json");
  EXPECT_EQ(jig::cvio::imread((dir / "overlay.png").string()).size(), cv::Size(cam.width, cam.height));
  const Vec2d p{250, 190};  // a sheet point off the board
  const Vec2d px = cam.project(p);
  ASSERT_EQ(std::system(fmt::format("{} calib map {}/c.json {:.4f} {:.4f} > {}/map.txt", exe, d, px.x, px.y, d).c_str()), 0);
  double x = 0, y = 0;
  ASSERT_EQ(std::sscanf(jig::read_file(dir / "map.txt").c_str(), "%lf %lf", &x, &y), 2);
  EXPECT_LT((Vec2d{x, y} - p).norm(), 0.3);
  const int rc = std::system(fmt::format("{} calib board {}/blank.png --squares 9x6 --size 22 -o {}/c2.json 2> {}/err.txt", exe, d, d, d).c_str());
  EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 2);
  EXPECT_EQ(jig::read_file(dir / "err.txt"), fmt::format("jig: {}/blank.png: chessboard of 9x6 squares (8x5 inner corners) not found\n", d));
  EXPECT_FALSE(fs::exists(dir / "c2.json"));
  const int rc2 = std::system(fmt::format("{} calib board {}/board.png --squares 8x6 --size 22 -o {}/c2.json 2> {}/err.txt", exe, d, d, d).c_str());
  EXPECT_TRUE(WIFEXITED(rc2) && WEXITSTATUS(rc2) == 2);
  EXPECT_NE(jig::read_file(dir / "err.txt").find("8x6 squares looks the same after a half turn"), std::string::npos);
}
#endif

// The printable picture (calib::draw_board) is the board of the frame the
// detector names: a rendered print of it gives corners where B says.
TEST(Board, PrintedPictureHasTheFrameOfTheHeader) {
  SheetScene s = default_scene(0.15);
  const GreyImage pic = draw_board(s.board, 8.0);
  EXPECT_EQ(pic.width, (9 + 2) * 22 * 8);
  EXPECT_EQ(pic.height, (6 + 2) * 22 * 8);
  s.picture = &pic;
  s.picture_px_per_mm = 8.0;
  std::mt19937 rng(12);
  const SimCamera cam = camera_over(s, rng, 500, 540, 0.3, 0.0);
  const BoardCorners c = find(jig::test::render(cam, s, 0.7, 2.0, 4), s.board);
  ASSERT_EQ(c.pixel.size(), 40u);
  const BoardCalibration bc = calibrate_from_views({c}, s.board, false);
  std::vector<double> e;
  held_out(bc.calib, cam, s, rng, e);
  EXPECT_LT(stat(e).max, 0.4);
}

// ChArUco (cv::aruco): corners named by the markers, so a board with a side cut
// off by the image edge still calibrates; B as board.hpp says.
TEST(Charuco, FullAndPartialViewsInTheHeadersFrame) {
  SheetScene s = default_scene(0.25);
  s.board.pattern = Pattern::charuco;
  s.board.squares_w = 7;
  s.board.squares_h = 5;
  s.board.square_mm = 30;
  s.board.dictionary = "4X4_50";
  s.board.origin_W = {60, 45};
  const GreyImage pic = draw_board(s.board, 8.0);
  s.picture = &pic;
  s.picture_px_per_mm = 8.0;
  std::mt19937 rng(21);
  for (int partial = 0; partial < 2; ++partial) {
    // Partial: the camera looks at the board's right end, so its left part is out of the image.
    SimCamera cam = camera_over(s, rng, 360, 380, 0.2, 0.0);
    if (partial) cam = SimCamera::looking_at({250, 120, 330}, {250, 110}, 0.25);
    const cv::Mat img = jig::test::render(cam, s, 0.7, 2.0, 30 + partial);
    auto c = find_board({img.data, img.cols, img.rows, img.step}, s.board, "render");
    ASSERT_TRUE(c.has_value()) << partial;
    if (partial) {
      EXPECT_LT(c->pixel.size(), 24u);
    } else {
      EXPECT_EQ(c->pixel.size(), 24u);
    }
    EXPECT_GE(c->pixel.size(), 8u);
    double worst = 0;
    for (std::size_t i = 0; i < c->pixel.size(); ++i) {
      const double ca = std::cos(s.board.angle_rad), sa = std::sin(s.board.angle_rad);
      const Vec2d w = s.board.origin_W + Vec2d{ca * c->B[i].x - sa * c->B[i].y, sa * c->B[i].x + ca * c->B[i].y};
      worst = std::max(worst, (cam.project(w) - c->pixel[i]).norm());
    }
    EXPECT_LT(worst, 0.5) << partial;  // a corner named wrongly would be a square (50 px) off
    std::vector<double> e;
    held_out(calibrate_from_views({*c}, s.board, false).calib, cam, s, rng, e);
    std::printf("ChArUco %s view: %zu corners, max corner error %.3f px, held-out rms %.3f mm max %.3f mm\n",
                partial ? "partial" : "full", c->pixel.size(), worst, stat(e).rms, stat(e).max);
    EXPECT_LT(stat(e).rms, partial ? 0.5 : 0.15) << partial;
  }
  const cv::Mat blank(240, 320, CV_8U, cv::Scalar(200));
  EXPECT_FALSE(find_board({blank.data, blank.cols, blank.rows, blank.step}, s.board, "blank").has_value());
  Board big = s.board;
  big.squares_w = 12;
  big.squares_h = 10;
  auto m = jig::test::error_of<jig::InputError>([&] { check_board(big); });
  EXPECT_NE(m.find("12x10 squares has 60 markers, more than the 50 of DICT_4X4_50"), std::string::npos) << m;
  big.dictionary = "9X9_1";
  m = jig::test::error_of<jig::InputError>([&] { check_board(big); });
  EXPECT_NE(m.find("ArUco dictionary '9X9_1': expected one of 4X4_50"), std::string::npos) << m;
  Board marker = s.board;
  marker.marker_mm = 30;
  m = jig::test::error_of<jig::InputError>([&] { check_board(marker); });
  EXPECT_NE(m.find("ChArUco marker size 30 mm"), std::string::npos) << m;
}
