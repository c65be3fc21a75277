#pragma once
// Background colour model of the paper (IV-A): a 3D colour histogram of the
// background pixels (B^3 bins over B, G, R), a Gaussian (mean, full covariance)
// fitted to it, and the Gaussian's values written into the bins. A pixel is
// foreground when its bin's value is below a threshold. Unlike OpenCV's
// adaptive subtractors the model is fixed once learnt, so a still object never
// fades into the background. Colours are 8-bit BGR; distances in units of the
// background's standard deviation ("sigma").
//
// Shadows: a background colour darkened by a shadow keeps its chromaticity
// (the brightness and chromaticity distortion of Horprasert, Harwood and
// Davis, "A statistical approach for real-time robust background subtraction
// and shadow detection", ICCV Frame-Rate Workshop 1999). With a shadow floor
// s < 1 the distance of a colour x is taken to the segment of darkened means
// {a * mean : a in [s, 1]} instead of to the mean alone, in the Mahalanobis
// metric of the background: min over a in [s, 1] of |x - a mean|_Sigma. So a
// pixel whose light is cut to 35% (s = 0.35, the default of `jig scene`) but
// whose chromaticity is the sheet's stays background; a brighter pixel is
// measured against the mean as before (s = 1: the plain model).
//
// The model keeps the mask it was learnt with (the sheet's region in the
// image): `jig scene` looks only there unless told otherwise.
#include <filesystem>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace jig::vision {

inline constexpr int kBackgroundFormatVersion = 2;  // bumped when the file layout changes (2: mask, warnings)
inline constexpr int kOldestBackgroundFormatVersion = 1;  // version 1 files (no mask) still load
inline constexpr double kMaxThresholdSigma = 35.0;  // exp(-sigma^2/2) still a normal double
inline constexpr double kVarianceFloor = 2.0;       // [grey level^2] added to the covariance diagonal
// A stored model's bounds (load): 8-bit colours have variances <= 127.5^2 (plus the floor).
inline constexpr double kMaxColourVariance = 127.5 * 127.5 + kVarianceFloor;  // [grey level^2]
inline constexpr double kMaxPixelCount = 1e15;                                // pixels a model was learnt from
inline constexpr double kDefaultShadowFloor = 0.35;  // a shadow may cut the light to 35% (20-60% darkening tested)
// The shadow test needs a coloured sheet: on a grey or white one a dark grey object
// has the sheet's chromaticity and would pass for a shadow. Saturation of the mean,
// (max - min) / max over B, G, R: the paper's green sheet 0.6, Cornell's white board 0.06.
inline constexpr double kShadowMinSaturation = 0.2;
inline constexpr int kMaxMaskSide = 20000;           // [px] a stored mask's width and height

// Thresholds of the learning diagnostics (warnings, not errors).
inline constexpr double kWideSpreadSd = 30.0;          // [grey level] a channel's sd beyond this: wide model
inline constexpr long long kFewPixels = 5000;          // fewer learning pixels: a noisy model
inline constexpr double kOutlierSigma = 4.0;           // [sigma] of the robust fit: "unlike the main colour"
inline constexpr double kMaxOutlierFraction = 0.01;    // more than this beyond kOutlierSigma: objects in the images?
inline constexpr double kBimodalCoefficient = 0.65;    // Sarle's coefficient above this: bimodal (a Gaussian 1/3, a uniform 5/9)
inline constexpr double kWideningFactor = 1.5;       // bimodal counts when the plain sd exceeds the robust one by this
inline constexpr double kRobustCutSigma = 3.5;         // [sigma] robust learning keeps colours within this

struct LearnOptions {
  int bins = 32;          // histogram bins per channel, in [4, 128]
  bool robust = false;    // iterative outlier rejection: learn the main colour of images that contain objects
  int border_px = 0;      // > 0: learn only from a strip this wide along the image border (and inside the masks)
};

class BackgroundModel {
 public:
  // Learns from 8-bit images (1 or 3 channels) and masks (8-bit, same size,
  // non-zero = background; an empty mask = the whole image). bins in [4, 128].
  // Throws InputError (naming image/mask by index and sizes) on empty images,
  // size mismatches, or fewer than 100 background pixels.
  // The model keeps the union of the masks (empty when none was given).
  static BackgroundModel learn(const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& masks, int bins = 32);
  // As above, with robust learning or a border strip. Robust learning starts at
  // the most frequent colour and alternates a fit with keeping the colours
  // within kRobustCutSigma (the covariance corrected for the truncation) until
  // the kept set no longer changes. Every model is diagnosed (warnings()).
  static BackgroundModel learn(const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& masks,
                               const LearnOptions& options);

  // cv::FileStorage (YAML/XML; a name ending in .gz compresses). Written atomically.
  // load throws InputError naming the file: unreadable, not a model, another
  // format version (versions 1 and 2 load), or inconsistent contents. `-` loads the YAML text from stdin.
  void save(const std::filesystem::path& path) const;
  static BackgroundModel load(const std::filesystem::path& path);

  int bins() const { return bins_; }
  const cv::Vec3d& mean() const { return mean_; }          // B, G, R [grey level]
  const cv::Matx33d& covariance() const { return cov_; }   // [grey level^2], floor included
  long long pixel_count() const { return count_; }
  // The sheet's region it was learnt on: CV_8U 255/0, the images' size; empty: the whole image.
  const cv::Mat& mask() const { return mask_; }
  // Why the model may not separate objects from the background (stored in the file):
  // a wide spread, few pixels, colours unlike the main one, a bimodal histogram.
  const std::vector<std::string>& warnings() const { return warnings_; }
  // Fraction of the learning pixels beyond kOutlierSigma of a robust fit, and Sarle's
  // bimodality coefficient of their projection on the main axis (1/3 for a Gaussian).
  double outlier_fraction() const { return outlier_fraction_; }
  // Saturation of the mean colour, (max - min) / max (0 for black).
  double saturation() const;
  // The shadow floor to use by default: kDefaultShadowFloor on a coloured sheet
  // (saturation >= kShadowMinSaturation), 1 (no shadow test) on a grey or white one.
  double default_shadow_floor() const { return saturation() >= kShadowMinSaturation ? kDefaultShadowFloor : 1.0; }
  double bimodality() const { return bimodality_; }

  // The bin's stored value: exp(-d^2 / 2) at the bin centre, d the Mahalanobis distance (1 at the mean).
  double bin_value(int b, int g, int r) const;
  // Threshold on the bin value for a distance of `sigma`: exp(-sigma^2 / 2).
  static double value_threshold(double sigma);

  // Foreground mask (CV_8U, 255 = foreground) by the bin lookup: a bin is foreground when its
  // centre is farther than `sigma` from the shadow segment [shadow_floor * mean, mean].
  // Precondition: 8-bit BGR. Throws InputError unless 0 < sigma <= kMaxThresholdSigma and
  // 0 < shadow_floor <= 1 (1: no shadow test).
  cv::Mat foreground(const cv::Mat& bgr, double sigma, double shadow_floor = 1.0) const;
  // The per-bin decisions foreground() looks up: bins()^3 bytes, index (b * bins + g) * bins + r
  // (bin indices), 255 where the bin is foreground. Same preconditions and throws as foreground().
  // The last table made is kept (shared by the model's copies, behind a mutex): asking again for
  // the same sigma and shadow floor copies it instead of computing it (what each detect() asks).
  std::vector<unsigned char> foreground_table(double sigma, double shadow_floor = 1.0) const;
  // foreground() with a table from this model's foreground_table(), into `out` (CV_8U, the image's
  // size; its memory is reused when it already has that size and type and is not shared).
  // Precondition: 8-bit BGR, table.size() == bins()^3.
  void foreground(const cv::Mat& bgr, const std::vector<unsigned char>& table, cv::Mat& out) const;
  // Continuous distance [sigma] of each pixel of `bgr(roi)` to the shadow segment (CV_32F).
  // Precondition: roi inside the image. The same values, to the bit, as colour_distance() computed
  // with this function's arithmetic (tests/vision/test_background.cpp keeps the per-pixel reference).
  cv::Mat distance(const cv::Mat& bgr, const cv::Rect& roi, double shadow_floor = 1.0) const;
  // distance() into `out` (reused as foreground()'s); with `where` (CV_8U, roi's size), only on
  // each row between its first and last non-zero pixel of `where` (0 elsewhere).
  void distance(const cv::Mat& bgr, const cv::Rect& roi, double shadow_floor, cv::Mat& out,
                const cv::Mat& where = cv::Mat()) const;
  // The distance [sigma] of one colour (B, G, R) to the segment, exactly (no bins).
  double colour_distance(const cv::Vec3d& bgr, double shadow_floor = 1.0) const;

 private:
  void build_table();
  std::vector<unsigned char> foreground_table_uncached(double sigma, double shadow_floor) const;
  int bins_ = 32;
  cv::Vec3d mean_;
  cv::Matx33d cov_, icov_;
  long long count_ = 0;
  cv::Mat mask_;
  std::vector<std::string> warnings_;
  double outlier_fraction_ = 0.0, bimodality_ = 0.0;
  struct TableCache;  // the last foreground_table() (background.cpp)
  std::shared_ptr<TableCache> table_cache_;  // made by build_table(): the model does not change after
  std::vector<double> table_;  // bins^3, index (b * bins + g) * bins + r (double: exp(-d^2/2) underflows float past 13 sigma)
};

}  // namespace jig::vision
