#pragma once
// Calibration from a printed chessboard (`jig calib board`): the corners found
// in the image (OpenCV, sub-pixel) give the point pairs of the same
// homography `jig calib fit` fits; several views of the board add the lens
// distortion (cv::calibrateCamera). No OpenCV in this header.
//
// The board and its frame B [mm]:
//  - A chessboard of W x H squares with one of W, H odd and the other even
//    (e.g. 10 x 7, OpenCV's usual 9 x 6 inner corners). Only then is the print
//    not the same after a half turn: of the two sides with an odd number of
//    squares, one has black squares at both ends, the other white ones.
//    (OpenCV counts inner corners: a board of W x H squares has
//    (W-1) x (H-1) inner corners, its patternSize.)
//  - Lay the board printed side up with the odd side whose two corner squares
//    are black nearest you. The origin of B is the inner corner of the black
//    square at your left (the first inner corner of the nearest row); x_B runs
//    to your right along that row, y_B away from you; z_B is up, so B is
//    right-handed seen from above. Inner corners are at (i s, j s), s the
//    square size, i in [0, odd - 2], j in [0, even - 2].
//  - The camera sees the printed side (an image not mirrored): that fixes
//    left from right, which the colours of a chessboard cannot.
//  - The table frame W: p_W = origin_W + R(angle) p_B (where the board lies
//    on the table; by default the table frame is the board's).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "jig/calib/calibration.hpp"
#include "jig/core/types.hpp"

namespace jig::calib {

//
// ChArUco boards (pattern charuco; cv::aruco, OpenCV's CharucoBoard of
// W x H squares, ArUco markers in the white squares): each corner is named by
// the markers around it, so any parity is fine and a partial view is enough
// (at least 4 corners, not all on one line). B is that board as OpenCV draws
// it (CharucoBoard::draw, marker 0 at the top left): origin at the bottom-left
// inner corner, x_B to the right, y_B up, i.e. OpenCV's board frame with y
// flipped so that B is right-handed seen from above: p_B = (x_cv - s, (H-1) s - y_cv).
enum class Pattern { chessboard, charuco };

struct Board {
  Pattern pattern = Pattern::chessboard;
  int squares_w = 0, squares_h = 0;  // squares along the two sides (chessboard: either order, one odd, one even;
                                     // charuco: W along x_B, H along y_B)
  double square_mm = 0.0;            // side of a square [mm]
  Vec2d origin_W{0.0, 0.0};          // table point of B's origin [mm]
  double angle_rad = 0.0;            // direction of x_B in the table frame [rad]
  double marker_mm = 0.0;            // charuco: side of a marker [mm] (0: 0.7 square_mm)
  std::string dictionary = "5X5_100";  // charuco: the ArUco dictionary (cv::aruco::DICT_<name>)
};

// Checks a board description: 3..kMaxBoardCorners+1 squares per side, one side
// odd and one even (chessboard), a finite square size in (0, 1000] mm, finite
// origin and angle; charuco: a marker in (0, square) and a dictionary of
// cv::aruco's with a marker for each white square. Throws InputError naming the value.
void check_board(const Board& b);
// "chessboard of 10x7 squares (9x6 inner corners)", "ChArUco board of 7x5 squares (DICT_5X5_100)".
std::string describe(const Board& b);
// Parses "WxH" (squares); throws InputError quoting the text.
std::pair<int, int> parse_squares(const std::string& text);

// An 8-bit grey image (row-major, `step` bytes per row), borrowed.
struct GreyView {
  const std::uint8_t* data = nullptr;
  int width = 0, height = 0;
  std::size_t step = 0;
};

// The board's inner corners found in one image.
struct BoardCorners {
  std::vector<Vec2d> pixel;  // [px], sub-pixel (cv::findChessboardCornersSB + cv::cornerSubPix)
  std::vector<Vec2d> B;      // the same corners in the board frame [mm]
  int width = 0, height = 0;  // image size [px]
};

// Finds the board in `image`; nullopt when the pattern is not there (charuco:
// fewer than 4 corners). Throws InputError (prefixed with `source`) when a
// chessboard is found but which of its odd sides has the black corner squares
// cannot be told.
std::optional<BoardCorners> find_board(const GreyView& image, const Board& b, const std::string& source);

struct BoardCalibration {
  Calibration calib;                  // table-from-pixel of the first view (the table pose)
  std::vector<BoardCorners> views;    // one per image, in order
  FitReport fit;                      // residuals of the first view's corners [mm]
  std::optional<LensDistortion> lens; // with distortion
};

// Fits the calibration from views of the board (views[0] lies on the table
// where the table frame says). Without `distortion`: the homography of
// views[0]'s corners (other views unused). With it: intrinsics and k1, k2 by
// cv::calibrateCamera over all views (no tangential terms, no k3; with fewer
// than 3 views also the principal point at the image centre and square pixels),
// then the homography of views[0] with the pixels undistorted.
// Preconditions: views non-empty, all of one image size. Throws InputError.
BoardCalibration calibrate_from_views(std::vector<BoardCorners> views, const Board& b, bool distortion);

// Reads the images (any format OpenCV decodes), finds the board in each and
// calibrates. Throws InputError naming the file: unreadable, a size other
// than the first image's, or "<file>: chessboard of 10x7 squares (9x6 inner
// corners) not found".
BoardCalibration calibrate_from_board(const std::vector<std::filesystem::path>& images, const Board& b, bool distortion);

// The board as an 8-bit grey image at `px_per_mm` (to print at that scale:
// 11.811 px/mm is 300 dpi), with a white margin of one square; B's origin is
// then at pixel ((margin + s) px_per_mm, height - (margin + s) px_per_mm).
// Throws InputError for a bad board, px_per_mm not in (0, 100], squares under
// 4 px, or an image over kMaxImagePixels.
struct GreyImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // row-major, width bytes per row
};
GreyImage draw_board(const Board& b, double px_per_mm);

}  // namespace jig::calib
