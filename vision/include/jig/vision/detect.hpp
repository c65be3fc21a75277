#pragma once
// Image -> objects (paper IV-A, IV-B, IV-D): foreground by the background model,
// morphological clean-up, connected components filtered by area, sub-pixel
// contours, normals, and simple polygons in the table frame [mm].
//
// Sub-pixel edges: per component, the continuous Mahalanobis distance d(x) of
// each pixel to the background Gaussian is (nearly) linear in the coverage of a
// pixel by the object, so the edge is its iso-line at the level halfway between
// the object's level (median inside) and the background's (median of a ring
// outside). The iso-line of the bilinearly interpolated d is traced by marching
// squares (iso_contour.hpp), O(perimeter) once the samples are classified; the
// brute-force reference (ContourTracer::raster, for tests and the bench) traces
// it on a grid upsampled `upsample` times and moves each point onto the iso-line.
#include <array>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <string>
#include <utility>
#include <vector>

#include "jig/calib/calibration.hpp"
#include "jig/core/types.hpp"
#include "jig/vision/background.hpp"

namespace jig::vision {

enum class NormalSource {
  mask_gradient,  // gradient of the (smoothed) foreground mask, as the paper
  polygon,        // bisector of the two adjacent edge normals of the polygon
};

// Limits of DetectParams (detect() throws InputError beyond them).
inline constexpr int kMaxMorphologyRadius = 100;     // [px] open_radius, close_radius
inline constexpr double kMaxSimplifyMm = 100.0;      // [mm] simplify_mm
inline constexpr double kMaxAreaPx = 1e12;           // [px^2] min_area_px, max_area_px

enum class ContourTracer {
  marching_squares,  // the bilinear iso-line, one point per crossed pixel edge (iso_loops)
  raster,            // reference: findContours on an `upsample`-times grid, points moved onto the iso-line
};

struct DetectParams {
  double threshold_sigma = 4.0;  // foreground when the bin value < exp(-t^2/2) [sigma]
  int open_radius = 1;           // [px] morphological opening, then closing
  int close_radius = 1;          // [px]
  bool fill_holes = false;       // fill holes inside components (textured objects; polygons have none)
  double min_area_px = 150.0;    // components smaller are dropped [px^2]
  double max_area_px = 0.0;      // larger are dropped (warning); 0 = a quarter of the image [px^2]
  bool subpixel = true;          // false: whole-pixel contours of the mask
  ContourTracer tracer = ContourTracer::marching_squares;
  int upsample = 4;              // ContourTracer::raster's grid refinement (1..8); points are then moved onto the iso-line
  double simplify_mm = 0.1;      // polygon simplification tolerance [mm]; 0 = none
  NormalSource normals = NormalSource::mask_gradient;
  cv::Mat region;                // optional CV_8U, image size: where to look (non-zero); empty: the model's mask
  bool use_model_mask = true;    // with no region, look only inside the mask the model was learnt with
  // A colour darkened to this fraction of the sheet's, its chromaticity kept, is background
  // (1: off); negative: the model's default_shadow_floor() (on for a coloured sheet).
  double shadow_floor = -1.0;
  bool keep_edge_components = false;  // keep components touching the image border or the region's edge
};

struct BoxPx {
  int x = 0, y = 0, width = 0, height = 0;  // [px]
};

struct DetectedObject {
  int label = 0;                     // component label in `Detection::labels` (1-based)
  Vec2d inside_px;                   // a pixel centre inside the component, farthest from its edge (what to click) [px]
  double area_px = 0.0;              // pixel count of the component [px^2]
  Vec2d centroid_px;                 // [px]
  BoxPx box;                         // [px]
  bool touches_border = false;       // component reaches the image border
  std::vector<Vec2d> contour_px;     // sub-pixel outer contour [px], image orientation
  std::vector<Vec2d> normals_px;     // outward unit normals at contour_px (image frame)
  std::vector<Vec2d> polygon_mm;     // simple polygon, CCW, table frame [mm] (empty without calibration)
  double area_mm2 = 0.0;             // of polygon_mm [mm^2]
  Vec2d centroid_mm;                 // of polygon_mm [mm]
};

// A component that is not an object, and why.
struct DroppedComponent {
  int label = 0;         // in `Detection::labels`
  double area_px = 0.0;  // [px^2]
  Vec2d centroid_px;     // [px]
  Vec2d inside_px;       // [px] a pixel inside it
  BoxPx box;             // [px]
  std::string reason;    // "touches the image border", "touches the edge of the mask", "larger than ..."
};

struct Detection {
  cv::Mat foreground;                  // CV_8U 255/0 after morphology
  cv::Mat labels;                      // CV_32S component labels (0 = background)
  cv::Mat region;                      // where it looked (CV_8U; empty: the whole image)
  double shadow_floor = 1.0;           // the shadow floor used (1: no shadow test)
  std::vector<DetectedObject> objects; // sorted by label
  std::vector<DroppedComponent> dropped;  // components above min_area_px that are not objects, sorted by label
  std::vector<std::string> warnings;   // merged components, no foreground, dropped components...
  // Wall time per phase [ms]: foreground, morphology, components, merge checks,
  // contours, polygons, normals (summed over objects).
  std::vector<std::pair<std::string, double>> timings_ms;
};

// Runs the pipeline on an 8-bit image (grey is converted). With `calib` (may be
// null) the polygons are mapped to the table frame and simplified to
// params.simplify_mm; without, polygon_mm stays empty. Objects whose iso-line
// breaks into pieces (textured, many-coloured) fall back to the mask's outline.
// Warnings: no foreground, only specks, oversized components, merged objects
// (a neck that an erosion cuts, or a waist in the outline), non-simple outlines.
// Components touching the image border, or the edge of the region (params.region, else
// the model's mask), are only partly seen: they are dropped, and listed with why.
// Throws InputError when params.region or the model's mask has the wrong size or
// params are out of range.
// An image without foreground gives no objects and a warning.
// The image-sized buffers are kept per thread between calls (as a Detector keeps its own;
// a Detection the caller still holds is never overwritten).
Detection detect(const cv::Mat& bgr, const BackgroundModel& model, const calib::Calibration* calib,
                 const DetectParams& params = {});

// detect() for a stream of images with one model, calibration and parameters: what does not
// depend on the image (the foreground decision of every colour bin, the region) is made once
// by the constructor, and the image-sized buffers are kept between calls (reused when the
// caller no longer holds the last Detection's foreground and labels; else new ones are made,
// so a kept Detection is never overwritten). detect(bgr) returns what
// vision::detect(bgr, model, calib, params) returns. One thread at a time per Detector.
// The constructor copies the model and the calibration, and throws InputError as detect()
// for params out of range.
class Detector {
 public:
  Detector(const BackgroundModel& model, const calib::Calibration* calib, const DetectParams& params = {});
  ~Detector();
  Detector(Detector&&) noexcept;
  Detector& operator=(Detector&&) noexcept;
  // Throws InputError as vision::detect() for a bad image or a region of another size.
  Detection detect(const cv::Mat& bgr);

  struct Impl;  // (also runs vision::detect())

 private:
  std::unique_ptr<Impl> impl_;
};

// Outward unit normals of a closed contour [px]: from the gradient of the
// Gaussian-smoothed mask (CV_8U, same pixel frame as the contour) at each
// point, or from the contour polygon itself (then `mask` is unused).
std::vector<Vec2d> contour_normals(const std::vector<Vec2d>& contour_px, const cv::Mat& mask, NormalSource source);

// What the overlay names and marks, besides the components.
struct OverlayMarks {
  std::vector<std::string> names;                     // per det.objects index: its scene id ("": the component number)
  std::vector<std::pair<std::string, Vec2d>> clicks;  // a label ("support", "a", "b") and the clicked pixel [px]
  std::vector<std::array<Vec2d, 2>> point_pairs_px;   // each goal point pair: a-point, b-point [px]
};

// Overlay: foreground tinted, each object named (its scene id in marks, else its
// component number) with its pixel inside, contours/polygons drawn; dropped
// components outlined in grey with why; clicks and point pairs marked.
// `scale` resizes the picture (e.g. 0.5 to keep files small).
cv::Mat draw_overlay(const cv::Mat& bgr, const Detection& det, const calib::Calibration* calib, double scale = 1.0,
                     const OverlayMarks* marks = nullptr);

}  // namespace jig::vision
