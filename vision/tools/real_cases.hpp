#pragma once
// The real images of issue 7, read in place (never copied into datasets/):
// where the background is (for learning), where to look, and what a person
// sees in the image (count, rough area per object). Shared by the tests
// and by the tool that writes the committed overlays.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "jig/vision/background.hpp"
#include "jig/vision/detect.hpp"
#include "jig/vision/image_io.hpp"

namespace jig::vision::cases {

using Poly = std::vector<cv::Point>;

struct RealCase {
  std::string name;                          // overlay file stem
  std::filesystem::path image;
  std::vector<std::filesystem::path> learn;  // background images (empty: the image itself)
  std::vector<Poly> background;              // background region for learning [px]
  std::vector<Poly> region;                  // where to look (empty: whole image) [px]
  double threshold_sigma = 4.0;
  double min_area_px = 150;
  int open_radius = 1;
  int close_radius = 1;
  bool fill_holes = false;
  double shadow_floor = -1;  // DetectParams::shadow_floor (negative: the model's default)
  bool robust = false;       // robust learning (LearnOptions::robust): the image itself, objects and all
  // Verified by looking at the image (objects touching the image border or the
  // region's edge are dropped: only whole objects count):
  int count = 0;                 // objects found
  double min_area = 0, max_area = 0;  // each object's area in this range [px^2] (0, 0: not checked)
  // Cornell: human-labelled good grasp rectangles (cpos.txt); the test measures the
  // object's area independently inside them (tests/vision/test_real.cpp) and expects
  // the detected area in [min_fraction, max_fraction] of that.
  std::filesystem::path grasps;
  double min_fraction = 0, max_fraction = 0;
  std::optional<bool> merged_warning = false;  // a merge warning is expected (nullopt: not checked)
};

inline cv::Mat poly_mask(cv::Size size, const std::vector<Poly>& polys, int erode_px = 0) {
  cv::Mat m = cv::Mat::zeros(size, CV_8U);
  cv::fillPoly(m, polys, cv::Scalar(255));
  if (erode_px > 0) cv::erode(m, m, cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * erode_px + 1, 2 * erode_px + 1}));
  return m;
}

inline std::vector<RealCase> real_cases(const std::filesystem::path& shared) {
  std::vector<RealCase> out;
  const std::filesystem::path opencv = "/usr/share/doc/opencv-doc/examples/data";
  const std::filesystem::path skimage = "/usr/lib/python3/dist-packages/skimage/data";
  // Cornell: one camera, white foam board; learn from the board region of the first 5
  // photos (objects cover ~1% of it; 5 keep the tests fast, 20 give the same counts).
  const Poly board{{0, 205}, {75, 112}, {430, 127}, {440, 100}, {528, 99}, {583, 479}, {0, 479}};
  std::vector<std::filesystem::path> cornell;
  for (int i = 100; i < 120; ++i) cornell.push_back(shared / "cornell" / ("pcd0" + std::to_string(i) + "r.png"));
  for (int i = 0; i < 20; ++i) {
    RealCase c;
    c.name = "cornell_pcd0" + std::to_string(100 + i);
    c.image = cornell[static_cast<std::size_t>(i)];
    c.grasps = shared / "cornell" / ("pcd0" + std::to_string(100 + i) + "cpos.txt");
    c.learn.assign(cornell.begin(), cornell.begin() + 5);
    c.background = {board};
    c.region = {board};
    c.threshold_sigma = 5.0;
    c.min_area_px = 250;
    c.count = 1;  // one object on the board in each photo (looked at)
    // Against the independent area (Otsu inside the grasp rectangles): the detector's
    // area is 0.91 to 1.22 of it (its rim takes the blurred edge, Otsu splits it
    // half-way); the bounds leave ~7% either side. The shoes (pcd0114 to 0117, looked
    // at: white soles and laces on the white board, which the colour model does not
    // separate) are found at 0.59 to 0.85 of it.
    c.min_fraction = i >= 14 && i <= 17 ? 0.5 : 0.85;
    c.max_fraction = 1.3;
    // pcd0105 is a clip with two thin legs joined at one end: geometrically two bars
    // touching, so the merge heuristic may fire (depending on the learnt model); not checked.
    if (i == 5) c.merged_warning = std::nullopt;
    out.push_back(c);
  }
  {
    RealCase c;
    c.name = "pca_test1";
    c.image = opencv / "pca_test1.jpg";
    // Object-free strips of the backlit panel: left, bottom, top.
    c.background = {{{122, 30}, {150, 30}, {150, 520}, {122, 520}},
                    {{130, 478}, {640, 472}, {645, 522}, {128, 528}},
                    {{125, 25}, {630, 18}, {630, 36}, {125, 42}}};
    c.region = {{{118, 24}, {640, 12}, {660, 532}, {112, 538}}};
    c.threshold_sigma = 12.0;  // the panel is brighter at its rim than in the middle
    c.count = 6;
    c.min_area = 12000, c.max_area = 19000;  // blades about 350 x 45 px
    out.push_back(c);
  }
  {
    RealCase c;
    c.name = "smarties";
    c.image = opencv / "smarties.png";
    c.background = {{{0, 0}, {230, 0}, {230, 170}, {0, 170}}};
    c.threshold_sigma = 25.0;  // soft grey shadows on the white card are not objects
    // The card is white, so the shadow test is off by default (a dark grey object would pass
    // for a shadow); these candies are all coloured, so it is on here: it separates the
    // candies their shadows joined.
    c.shadow_floor = kDefaultShadowFloor;
    // 14 candies (looked at, datasets/vision/real/smarties.png): 4 touch the image border
    // (dropped); of the 10 left, two touching pairs make one component each (red + blue at
    // the right: warned as merged; red + brown at the left: not warned): 8 objects.
    c.count = 8;
    c.min_area = 1800, c.max_area = 3200;  // single candies (~2300 px); the merged pair is above
    c.merged_warning = true;
    out.push_back(c);
  }
  {
    RealCase c;
    c.name = "coins";
    c.image = skimage / "coins.png";
    // The dark cloth between the rows of coins.
    c.background = {{{0, 80}, {383, 80}, {383, 90}, {0, 90}}, {{0, 153}, {383, 153}, {383, 161}, {0, 161}},
                    {{0, 222}, {383, 222}, {383, 228}, {0, 228}}};
    c.close_radius = 5;  // coins are textured: join their bright parts (gaps between coins > 10 px)
    c.open_radius = 2;
    c.region = {{{0, 16}, {383, 16}, {383, 302}, {0, 302}}};  // the top rows are a bright band, not cloth
    c.threshold_sigma = 2.5;
    c.min_area_px = 300;
    // 24 coins: 3 touch the image border or the region's edge (top right, and two at the
    // right edge: dropped); of the 21 left, one dim coin (bottom left) is in 2 pieces and two
    // close coins (bottom) are one component: 21 objects.
    c.count = 21;
    c.min_area = 300, c.max_area = 3700;
    c.merged_warning = true;  // the two close coins at the bottom are reported as merged
    out.push_back(c);
  }
  // As a user without an empty-table shot runs them (issue 17): robust learning from the
  // photo itself, default threshold; the model's mask where the user painted the sheet.
  {
    RealCase c;
    c.name = "pca_test1_robust";
    c.image = opencv / "pca_test1.jpg";
    c.background = {{{118, 24}, {640, 12}, {660, 532}, {112, 538}}};  // the panel, painted roughly
    c.region = c.background;
    c.robust = true;
    c.count = 6;  // the 6 blades; 3 specks in the panel's corners touch the mask's edge (dropped)
    c.min_area = 12000, c.max_area = 19000;
    out.push_back(c);
  }
  {
    RealCase c;
    c.name = "cornell_pcd0100_robust";
    c.image = shared / "cornell" / "pcd0100r.png";
    c.robust = true;  // the whole photo: board, the box behind it, the carpet around
    c.count = 1;      // the object; the box and the carpet touch the image border (dropped)
    c.grasps = shared / "cornell" / "pcd0100cpos.txt";
    c.min_fraction = 0.85, c.max_fraction = 1.3;
    out.push_back(c);
  }
  return out;
}

// The cache key of a case's background model: cases learning from the same images share one.
inline std::string model_key(const RealCase& c) {
  return (c.learn.empty() ? c.image.string() : c.learn.front().string() + "+" + std::to_string(c.learn.size())) +
         (c.robust ? "+robust" : "");
}

// The case's background model: learnt from its background images (none: from img itself)
// inside its background region.
inline BackgroundModel learn_model(const RealCase& c, const cv::Mat& img) {
  std::vector<cv::Mat> bgs;
  for (const auto& p : c.learn) bgs.push_back(read_image(p));
  if (bgs.empty()) bgs.push_back(img);
  LearnOptions o;
  o.robust = c.robust;
  if (c.background.empty()) return BackgroundModel::learn(bgs, {}, o);
  return BackgroundModel::learn(bgs, {poly_mask(img.size(), c.background)}, o);
}

// The detector's parameters for the case on an image of the given size.
inline DetectParams detect_params(const RealCase& c, cv::Size image_size) {
  DetectParams dp;
  dp.threshold_sigma = c.threshold_sigma;
  dp.min_area_px = c.min_area_px;
  dp.open_radius = c.open_radius;
  dp.close_radius = c.close_radius;
  dp.fill_holes = c.fill_holes;
  dp.shadow_floor = c.shadow_floor;
  dp.use_model_mask = false;  // the case says where to look (its learning region is where the background is)
  if (!c.region.empty()) dp.region = poly_mask(image_size, c.region, 4);
  return dp;
}

}  // namespace jig::vision::cases
