// `jig calib fit POINTS.json -o CALIB [--model homography|bilinear]`,
// `jig calib map CALIB U V` (calib/calibration.hpp) and
// `jig calib arm POINTS.json -o ARM.json` (arm/base_calibration.hpp),
// `jig calib board IMAGE... --squares WxH --size MM -o CALIB` (calib/board.hpp) and
// `jig calib pick IMAGE --table X,Y... -o CALIB` (vision/mark_picker.hpp).
#include <fmt/core.h>

#include <charconv>
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <optional>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "arg_checks.hpp"
#include "command.hpp"
#include "jig/arm/base_calibration.hpp"
#include "jig/arm/config.hpp"
#include "jig/core/file_io.hpp"
#include "jig/calib/board.hpp"
#include "jig/calib/calibration.hpp"
#include "jig/core/error.hpp"
#include "jig/core/json_fields.hpp"
#include "jig/vision/image_io.hpp"
#include "jig/vision/mark_picker.hpp"

namespace {
// A pixel coordinate of `calib map` (finite, within +-kMaxPixelCoordinate), else an InputError quoting it.
double pixel_coordinate(const char* name, const std::string& text) {
  double x = 0;
  const char* b = text.data();
  const char* e = b + text.size();
  const auto [ptr, ec] = std::from_chars(b, e, x);
  if (text.empty() || ec != std::errc() || ptr != e || !std::isfinite(x) ||
      std::abs(x) > jig::calib::kMaxPixelCoordinate)
    throw jig::InputError(fmt::format("calib map: {} = '{}' is not a pixel coordinate (a finite number within +-{:g})",
                                      name, text.substr(0, 40), jig::calib::kMaxPixelCoordinate));
  return x;
}
// "X,Y" [mm] of `flag`: two finite numbers within +-1e6, else an InputError quoting the text.
jig::Vec2d table_point(const char* flag, const std::string& text) {
  const auto comma = text.find(',');
  double v[2] = {0, 0};
  bool ok = comma != std::string::npos;
  for (int i = 0; i < 2 && ok; ++i) {
    const char* b = text.data() + (i == 0 ? 0 : comma + 1);
    const char* e = i == 0 ? text.data() + comma : text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(b, e, v[i]);
    ok = b != e && ec == std::errc() && ptr == e && std::isfinite(v[i]) && std::abs(v[i]) <= 1e6;
  }
  if (!ok)
    throw jig::InputError(fmt::format("{} '{}': expected X,Y in mm (two finite numbers within +-1e6, e.g. 20,45)", flag,
                                      text.substr(0, 40)));
  return {v[0], v[1]};
}

// Table points of marks: `{"marks": [[x, y], ...]}`.
std::vector<jig::Vec2d> read_marks(const std::string& path) {
  const jig::json::Json doc = jig::json::parse(jig::read_file(path), path);
  const jig::json::Field root(doc, path);
  root.require_object();
  const jig::json::Field arr = root["marks"];
  if (arr.array_size() > jig::calib::kMaxCalibrationPairs)
    arr.fail(fmt::format("{} marks, more than the {} jig fits", arr.array_size(), jig::calib::kMaxCalibrationPairs));
  std::vector<jig::Vec2d> out;
  for (std::size_t i = 0; i < arr.array_size(); ++i) out.push_back(arr[i].vec2());
  return out;
}

// Per-pair residual lines and the summary of a fit, as `calib fit` prints them.
void print_fit(const jig::calib::FitReport& r, const std::vector<jig::calib::PointPair>& pairs, const std::string& what,
               const std::string& out) {
  for (std::size_t i = 0; i < pairs.size(); ++i)
    fmt::print(stderr, "pair {}: pixel ({:.2f}, {:.2f}) -> residual {:.4f} mm{}\n", i, pairs[i].pixel.x, pairs[i].pixel.y,
               r.residual_mm[i], r.loo_mm.empty() ? std::string() : fmt::format(", leave-one-out {:.4f} mm", r.loo_mm[i]));
  fmt::print(stderr, "{} from {} pairs: rms {:.4f} mm, max {:.4f} mm, leave-one-out rms {} -> {}\n", what, pairs.size(),
             r.rms_mm, r.max_mm, r.loo_rms_mm ? fmt::format("{:.4f} mm", *r.loo_rms_mm) : std::string("n/a"), out);
}

struct CalibOptions {
  std::string points, out, model = "homography", calib;
  std::vector<std::string> boards;
  std::string board_size = "9x6";
  double square = 25.0;
  std::string u, v;  // parsed here, so that a message quotes the value as typed
  bool json = false;
  std::string arm;   // calib arm: the arm file whose base_pose is fitted
  // calib board
  std::string squares, origin = "0,0", points_out, marks, overlay;
  double size = 0, angle_deg = 0, scale = 1.0, marker = 0, px_per_mm = 11.811;
  bool distortion = false, charuco = false;
  std::string dictionary = "5X5_100";
  std::vector<std::string> table;  // calib pick: X,Y per mark
};

jig::calib::Board board_of(const CalibOptions& o) {
  using namespace jig::calib;
  Board b;
  b.pattern = o.charuco ? Pattern::charuco : Pattern::chessboard;
  std::tie(b.squares_w, b.squares_h) = parse_squares(o.squares);
  b.square_mm = o.size;
  b.origin_W = table_point("--origin", o.origin);
  if (!std::isfinite(o.angle_deg) || std::abs(o.angle_deg) > 360)
    throw jig::InputError(fmt::format("--angle {}: expected a finite angle in [-360, 360] deg", o.angle_deg));
  b.angle_rad = o.angle_deg * std::numbers::pi / 180;
  b.marker_mm = o.marker;
  b.dictionary = o.dictionary;
  check_board(b);
  return b;
}

// `jig calib print`: the board as a PNG to print.
int calib_print(const CalibOptions& o) {
  const jig::calib::Board b = board_of(o);
  const jig::calib::GreyImage g = jig::calib::draw_board(b, o.px_per_mm);
  const cv::Mat img(g.height, g.width, CV_8U, const_cast<std::uint8_t*>(g.pixels.data()));
  cv::Mat bgr;
  cv::cvtColor(img, bgr, cv::COLOR_GRAY2BGR);
  jig::vision::write_image(o.out, bgr);
  fmt::print(stderr, "{}, squares of {:g} mm: {}x{} px at {:g} px/mm ({:.0f} dpi; print at 100%) -> {}\n",
             jig::calib::describe(b), b.square_mm, g.width, g.height, o.px_per_mm, o.px_per_mm * 25.4, o.out);
  return 0;
}

int calib_board(const CalibOptions& o) {
  using namespace jig::calib;
  const Board b = board_of(o);
  std::vector<std::filesystem::path> files(o.boards.begin(), o.boards.end());
  if (files.size() > 1 && !o.distortion)
    fmt::print(stderr, "warning: {} images without --distortion: only the first ({}) is used, the table pose\n",
               files.size(), o.boards[0]);
  if (o.distortion && files.size() < 3)
    fmt::print(stderr,
               "warning: --distortion from {} view{}: the principal point is fixed at the image centre and the fit is poor "
               "(measured: worse than none without distortion); give 3 or more views at different tilts\n",
               files.size(), files.size() == 1 ? "" : "s");
  const BoardCalibration bc = calibrate_from_board(o.distortion ? files : std::vector{files[0]}, b, o.distortion);
  if (!o.overlay.empty()) {
    // The corners found and the table frame's axes (50 mm) as the fit sees them, on the first image.
    cv::Mat pic = jig::vision::read_image(o.boards[0]);
    for (const auto& p : bc.views[0].pixel)
      cv::circle(pic, cv::Point2d(p.x, p.y), 3, cv::Scalar(0, 200, 255), 1, cv::LINE_AA);
    const auto at = [&](jig::Vec2d t) {
      const jig::Vec2d p = bc.calib.to_pixel(t);
      return cv::Point2d(p.x, p.y);
    };
    const double c = std::cos(b.angle_rad), sn = std::sin(b.angle_rad), L = 2 * b.square_mm;
    const jig::Vec2d o0 = b.origin_W, ox = o0 + jig::Vec2d{c * L, sn * L}, oy = o0 + jig::Vec2d{-sn * L, c * L};
    cv::arrowedLine(pic, at(o0), at(ox), cv::Scalar(0, 0, 255), 2, cv::LINE_AA, 0, 0.15);
    cv::arrowedLine(pic, at(o0), at(oy), cv::Scalar(0, 180, 0), 2, cv::LINE_AA, 0, 0.15);
    cv::putText(pic, "x", at(ox) + cv::Point2d(4, 4), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 255), 2, cv::LINE_AA);
    cv::putText(pic, "y", at(oy) + cv::Point2d(4, 4), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 180, 0), 2, cv::LINE_AA);
    cv::putText(pic, fmt::format("({:g}, {:g}) mm", o0.x, o0.y), at(o0) + cv::Point2d(6, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(255, 0, 0), 1, cv::LINE_AA);
    jig::vision::write_image(o.overlay, pic);
  }
  save(o.out, bc.calib);
  if (bc.lens) {
    const auto& l = *bc.lens;
    fmt::print(stderr, "lens from {} views: reprojection rms {:.3f} px, f ({:.1f}, {:.1f}) px, centre ({:.1f}, {:.1f}) px, k1 {:.4f}, k2 {:.4f}\n",
               bc.views.size(), l.rms_px, l.camera_matrix[0], l.camera_matrix[4], l.camera_matrix[2], l.camera_matrix[5],
               l.coefficients.at(0), l.coefficients.at(1));
  }
  const double scale = bc.calib.mm_per_px(bc.views[0].pixel[bc.views[0].pixel.size() / 2]);
  fmt::print(stderr,
             "{}, squares of {:g} mm, in {}: {} corners, homography{} rms {:.4f} mm, max {:.4f} mm ({:.2f} px/mm) -> {}\n",
             describe(b), b.square_mm, o.boards[0], bc.views[0].pixel.size(), bc.lens ? " on undistorted pixels" : "",
             bc.fit.rms_mm, bc.fit.max_mm, 1.0 / scale, o.out);
  if (o.json) {
    nlohmann::json j{{"board", {b.squares_w, b.squares_h}}, {"square_mm", b.square_mm}, {"views", bc.views.size()},
                     {"corners", bc.views[0].pixel.size()}, {"rms_mm", bc.fit.rms_mm}, {"max_mm", bc.fit.max_mm}};
    if (bc.lens) j["lens"] = {{"rms_px", bc.lens->rms_px}, {"coefficients", bc.lens->coefficients}, {"camera_matrix", bc.lens->camera_matrix}};
    fmt::print("{}\n", j.dump());
  }
  return 0;
}

int calib_pick(const CalibOptions& o) {
  using namespace jig::calib;
  if (o.out.empty() && o.points_out.empty()) throw jig::InputError("calib pick: give -o CALIB, --points POINTS.json or both");
  if (!o.table.empty() && !o.marks.empty()) throw jig::InputError("calib pick: give --table X,Y... or --marks MARKS.json, not both");
  std::vector<jig::Vec2d> marks;
  for (const auto& t : o.table) marks.push_back(table_point("--table", t));
  if (!o.marks.empty()) marks = read_marks(o.marks);
  if (marks.empty()) throw jig::InputError("calib pick: no marks (give their table points: --table X,Y per mark, in click order)");
  const Model model = model_from_string(o.model);
  if (marks.size() < 4 || (model == Model::bilinear && marks.size() != 4))
    throw jig::InputError(fmt::format("calib pick: {} marks, {} needs {}4", marks.size(), o.model,
                                      model == Model::bilinear ? "exactly " : "at least "));
  for (const std::string* p : {&o.out, &o.points_out})
    if (!p->empty()) jig::check_writable(*p);
  const cv::Mat img = jig::vision::read_image(o.points);
  const auto pairs = jig::vision::pick_marks_interactively(img, marks, o.scale);
  if (!pairs) throw jig::InputError("calib pick: cancelled (Esc); nothing written");
  std::optional<Calibration> c;
  if (!o.out.empty()) {
    try {
      c = Calibration::fit(*pairs, model);
    } catch (const jig::InputError& e) {
      throw jig::InputError(fmt::format("the marks clicked: {}", e.what()));
    }
  }
  // All outputs or none: the fit above threw before anything was written.
  if (!o.points_out.empty()) jig::write_file_atomic(o.points_out, point_pairs_to_json(*pairs));
  if (c) {
    save(o.out, *c);
    print_fit(evaluate(*c, *pairs), *pairs, o.model, o.out);
  } else {
    fmt::print(stderr, "{} marks -> {}\n", pairs->size(), o.points_out);
  }
  if (o.json) fmt::print("{}\n", nlohmann::json::parse(point_pairs_to_json(*pairs)).dump());
  return 0;
}

int calib_arm(const CalibOptions& o) {
  namespace ja = jig::arm;
  const std::filesystem::path arm_path = o.arm.empty() ? ja::default_arm_config_path() : std::filesystem::path(o.arm);
  std::vector<std::string> warnings;
  const std::string arm_text = jig::read_file(arm_path);
  const ja::ArmConfig arm = ja::parse_arm_config(arm_text, jig::display_name(arm_path), &warnings);
  std::optional<jig::calib::Calibration> camera;
  std::function<jig::Vec2d(jig::Vec2d)> to_table;
  if (!o.calib.empty()) {
    camera = jig::calib::load(o.calib);
    to_table = [&](jig::Vec2d px) { return camera->to_table(px); };
  }
  const auto points = ja::read_touch_points(o.points, arm, camera ? &to_table : nullptr, &warnings);
  for (const auto& w : warnings) fmt::print(stderr, "warning: {}\n", w);
  ja::BaseFit f;
  try {
    f = ja::fit_base_pose(points);
  } catch (const jig::InputError& e) {
    throw jig::InputError(fmt::format("{}: {}", jig::display_name(o.points), e.what()));
  }
  jig::write_file_atomic(o.out, ja::with_base_pose(arm_text, jig::display_name(arm_path), f.X_WB));
  for (std::size_t i = 0; i < points.size(); ++i)
    fmt::print(stderr, "point {}: table ({:.2f}, {:.2f}) -> residual {:.3f} mm{}\n", i, points[i].p_W.x, points[i].p_W.y,
               f.residual_mm[i], f.loo_mm.empty() ? std::string() : fmt::format(", leave-one-out {:.3f} mm", f.loo_mm[i]));
  fmt::print(stderr, "base pose ({:.3f}, {:.3f}) mm, {:.3f} deg from {} points: rms {:.3f} mm, max {:.3f} mm -> {}\n",
             f.X_WB.tx, f.X_WB.ty, f.X_WB.theta * 180 / std::numbers::pi, points.size(), f.rms_mm, f.max_mm, o.out);
  if (o.json) {
    nlohmann::json j{{"base_pose", {f.X_WB.tx, f.X_WB.ty, f.X_WB.theta}}, {"points", points.size()},
                     {"residual_mm", f.residual_mm}, {"rms_mm", f.rms_mm}, {"max_mm", f.max_mm}};
    if (!f.loo_mm.empty()) j["loo_mm"] = f.loo_mm;
    fmt::print("{}\n", j.dump());
  }
  return 0;
}

const bool registered = jig::app::add_command(
    "calib",
    "Calibration: `jig calib fit POINTS.json -o CALIB`, `jig calib board IMAGE... --squares WxH --size MM -o CALIB`, "
    "`jig calib pick IMAGE --table X,Y... -o CALIB`, `jig calib map CALIB U V`, `jig calib arm POINTS.json -o ARM.json`",
    [](CLI::App& sub) -> jig::app::Runner {
      auto o = std::make_shared<CalibOptions>();
      sub.require_subcommand(1);
      CLI::App* fit = sub.add_subcommand("fit", "Fit the mapping from point pairs {\"pairs\": [[[u,v],[x,y]], ...]}");
      fit->add_option("points", o->points, "POINTS.json")->required();
      fit->add_option("-o,--out", o->out, "Output CALIB file")->required();
      fit->add_option("--model", o->model, "homography (>= 4 pairs, default) or bilinear (exactly 4)")
          ->check(CLI::IsMember({"homography", "bilinear"}));
      fit->add_option("--checkerboard", o->boards, "Checkerboard images for lens distortion (optional, >= 3)");
      fit->add_option("--board", o->board_size, "Checkerboard inner corners COLSxROWS");
      fit->add_option("--square", o->square, "Checkerboard square size [mm]");
      fit->add_flag("--json", o->json, "Print residuals as one JSON object on stdout");
      CLI::App* map = sub.add_subcommand("map", "Print the table point x y [mm] of pixel (U, V)");
      map->add_option("calib", o->calib, "CALIB file")->required();
      map->add_option("U", o->u, "pixel column")->required();
      map->add_option("V", o->v, "pixel row")->required();
      CLI::App* arm = sub.add_subcommand(
          "arm", "Fit the arm base pose in the table frame from touch points; writes ARM.json with that base_pose");
      arm->add_option("points", o->points,
                      "POINTS.json: {\"points\": [{\"table\": [x, y] or \"pixel\": [u, v], and \"servo\": [4 positions], "
                      "\"joints_deg\": [4 angles] or \"base\": [x, y]}, ...]} (>= 3)")
          ->required();
      arm->add_option("-o,--out", o->out, "Output arm file (the --arm file with the fitted base_pose)")->required();
      arm->add_option("--arm", o->arm, "Arm description to start from (default datasets/arm/arm.json)");
      arm->add_option("--calib", o->calib, "Camera calibration, for touch points given in pixels");
      arm->add_flag("--json", o->json, "Print the fit as one JSON object on stdout");
      CLI::App* board = sub.add_subcommand(
          "board",
          "Fit the mapping from a printed chessboard lying on the table (first IMAGE); with --distortion also the lens from "
          "all IMAGEs");
      board->add_option("images", o->boards, "IMAGE...: the board on the table first, then (--distortion) other views")
          ->required();
      board->add_option("--squares", o->squares,
                        "WxH: squares along the board's sides (not inner corners); chessboard: either order, one odd and one even, e.g. 10x7; ChArUco: W along x, H along y")
          ->required();
      board->add_option("--size", o->size, "Side of a square [mm]")->required();
      board->add_option("--origin", o->origin,
                        "X,Y: table point [mm] of the board's origin (the inner corner of the black corner square on the "
                        "left of the odd side with black ends, seen from that side); default 0,0");
      board->add_option("--angle", o->angle_deg, "Direction of the board's x axis in the table frame [deg]; default 0");
      board->add_flag("--distortion", o->distortion,
                      "Also fit the lens (cv::calibrateCamera, k1 k2) from all the images; pixels are undistorted first");
      board->add_option("-o,--out", o->out, "Output CALIB file")->required();
      board->add_option("--overlay", o->overlay, "PNG: the corners found and the table axes on the first image");
      board->add_flag("--charuco", o->charuco, "A ChArUco board (cv::aruco; partial views work) instead of a chessboard");
      board->add_option("--marker", o->marker, "ChArUco: side of a marker [mm] (default 0.7 of a square)");
      board->add_option("--dictionary", o->dictionary, "ChArUco: ArUco dictionary, e.g. 5X5_100 (default), 4X4_50, 6X6_250");
      CLI::App* print = sub.add_subcommand("print", "Write a board to print (PNG) for `jig calib board`, with its frame as board.hpp says");
      print->add_option("--squares", o->squares, "WxH: squares along x and y (chessboard: one odd, one even)")->required();
      print->add_option("--size", o->size, "Side of a square [mm]")->required();
      print->add_flag("--charuco", o->charuco, "A ChArUco board instead of a chessboard");
      print->add_option("--marker", o->marker, "ChArUco: side of a marker [mm] (default 0.7 of a square)");
      print->add_option("--dictionary", o->dictionary, "ChArUco: ArUco dictionary (default 5X5_100)");
      print->add_option("--px-per-mm", o->px_per_mm, "Resolution (default 11.811: 300 dpi)");
      print->add_option("-o,--out", o->out, "Output PNG")->required();
      board->add_flag("--json", o->json, "Print the fit as one JSON object on stdout");
      CLI::App* pick = sub.add_subcommand("pick", "Click the calibration marks in IMAGE (HighGUI window), in the order of their table points");
      pick->add_option("image", o->points, "IMAGE of the table with the marks")->required();
      pick->add_option("--table", o->table, "X,Y [mm]: a mark's table point; once per mark, in click order");
      pick->add_option("--marks", o->marks, "MARKS.json {\"marks\": [[x, y], ...]} instead of --table");
      pick->add_option("-o,--out", o->out, "Output CALIB file (fitted to the clicks)");
      pick->add_option("--points", o->points_out, "Output POINTS.json of the clicks, for `jig calib fit`");
      pick->add_option("--model", o->model, "homography (>= 4 marks, default) or bilinear (exactly 4)")
          ->check(CLI::IsMember({"homography", "bilinear"}));
      pick->add_option("--scale", o->scale, "Window scale of the image (clicks are mapped back)")
          ->check(jig::app::finite_in(0.1, 4.0));
      pick->add_flag("--json", o->json, "Print the clicked pairs as JSON on stdout");
      return [o, fit, map, arm, board, pick, print]() {
        using namespace jig::calib;
        if (fit->parsed() || arm->parsed() || board->parsed() || print->parsed()) jig::check_writable(o->out);  // before the fit
        if (print->parsed()) return calib_print(*o);
        if (board->parsed() && !o->overlay.empty()) {
          if (jig::is_stdio(o->boards[0])) throw jig::InputError("--overlay draws on the first IMAGE: give it as a file, not -");
          jig::check_writable(o->overlay);
        }
        if (arm->parsed()) return calib_arm(*o);
        if (board->parsed()) return calib_board(*o);
        if (pick->parsed()) return calib_pick(*o);
        if (map->parsed()) {
          const double u = pixel_coordinate("U", o->u), v = pixel_coordinate("V", o->v);
          const Calibration c = load(o->calib);
          jig::Vec2d x;
          try {
            x = c.to_table({u, v});
          } catch (const jig::InputError& e) {
            throw jig::InputError(fmt::format("{}: {}", o->calib, e.what()));
          }
          fmt::print("{:.4f} {:.4f}\n", x.x, x.y);
          return 0;
        }
        if (!fit->parsed()) return 2;
        const auto pairs = read_point_pairs(o->points);
        std::optional<LensDistortion> lens;
        if (!o->boards.empty()) {
          if (!(o->square > 0) || !std::isfinite(o->square))
            throw jig::InputError(fmt::format("--square {}: expected a finite checkerboard square size > 0 mm", o->square));
          int cols = 0, rows = 0;
          if (std::sscanf(o->board_size.c_str(), "%dx%d", &cols, &rows) != 2)
            throw jig::InputError(fmt::format("--board '{}': expected COLSxROWS, e.g. 9x6", o->board_size));
          std::vector<std::filesystem::path> files(o->boards.begin(), o->boards.end());
          std::vector<std::string> warnings;
          lens = calibrate_lens(files, cols, rows, o->square, &warnings);
          for (const auto& w : warnings) fmt::print(stderr, "warning: {}\n", w);
          fmt::print(stderr, "lens: reprojection rms {:.3f} px, k1 {:.4f}\n", lens->rms_px, lens->coefficients.at(0));
        }
        Calibration c;
        try {
          c = Calibration::fit(pairs, model_from_string(o->model), lens);
        } catch (const jig::InputError& e) {
          throw jig::InputError(fmt::format("{}: {}", o->points, e.what()));
        }
        const FitReport r = evaluate(c, pairs);
        save(o->out, c);
        if (o->json) {
          nlohmann::json j{{"model", o->model}, {"pairs", pairs.size()}, {"residual_mm", r.residual_mm},
                           {"rms_mm", r.rms_mm}, {"max_mm", r.max_mm}};
          if (r.loo_rms_mm) j["loo_rms_mm"] = *r.loo_rms_mm;
          fmt::print("{}\n", j.dump());
        }
        for (std::size_t i = 0; i < pairs.size(); ++i)
          fmt::print(stderr, "pair {}: pixel ({:.2f}, {:.2f}) -> residual {:.4f} mm{}\n", i, pairs[i].pixel.x,
                     pairs[i].pixel.y, r.residual_mm[i],
                     r.loo_mm.empty() ? std::string() : fmt::format(", leave-one-out {:.4f} mm", r.loo_mm[i]));
        fmt::print(stderr, "{} from {} pairs: rms {:.4f} mm, max {:.4f} mm, leave-one-out rms {} -> {}\n", o->model,
                   pairs.size(), r.rms_mm, r.max_mm,
                   r.loo_rms_mm ? fmt::format("{:.4f} mm", *r.loo_rms_mm)
                                : std::string(o->model == "bilinear" ? "n/a (bilinear uses exactly 4 pairs)"
                                                                     : "n/a (needs >= 5 pairs)"),
                   o->out);
        return 0;
      };
    });
}  // namespace
