#pragma once
// Background colour model of the paper (IV-A): a 3D colour histogram of the
// background pixels (B^3 bins over B, G, R), a Gaussian (mean, full covariance)
// fitted to it, and the Gaussian's values written into the bins. A pixel is
// foreground when its bin's value is below a threshold. Unlike OpenCV's
// adaptive subtractors the model is fixed once learnt, so a still object never
// fades into the background. Colours are 8-bit BGR; distances in units of the
// background's standard deviation ("sigma").
#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <vector>

namespace jig::vision {

inline constexpr int kBackgroundFormatVersion = 1;  // bumped when the file layout changes
inline constexpr double kMaxThresholdSigma = 35.0;  // exp(-sigma^2/2) still a normal double
inline constexpr double kVarianceFloor = 2.0;       // [grey level^2] added to the covariance diagonal
// A stored model's bounds (load): 8-bit colours have variances <= 127.5^2 (plus the floor).
inline constexpr double kMaxColourVariance = 127.5 * 127.5 + kVarianceFloor;  // [grey level^2]
inline constexpr double kMaxPixelCount = 1e15;                                // pixels a model was learnt from

class BackgroundModel {
 public:
  // Learns from 8-bit images (1 or 3 channels) and masks (8-bit, same size,
  // non-zero = background; an empty mask = the whole image). bins in [4, 128].
  // Throws InputError (naming image/mask by index and sizes) on empty images,
  // size mismatches, or fewer than 100 background pixels.
  static BackgroundModel learn(const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& masks, int bins = 32);

  // cv::FileStorage (YAML/XML; a name ending in .gz compresses). Written atomically.
  // load throws InputError naming the file: unreadable, not a model, another
  // format version, or inconsistent contents. `-` loads the YAML text from stdin.
  void save(const std::filesystem::path& path) const;
  static BackgroundModel load(const std::filesystem::path& path);

  int bins() const { return bins_; }
  const cv::Vec3d& mean() const { return mean_; }          // B, G, R [grey level]
  const cv::Matx33d& covariance() const { return cov_; }   // [grey level^2], floor included
  long long pixel_count() const { return count_; }

  // The bin's stored value: exp(-d^2 / 2) at the bin centre, d the Mahalanobis distance (1 at the mean).
  double bin_value(int b, int g, int r) const;
  // Threshold on the bin value for a distance of `sigma`: exp(-sigma^2 / 2).
  static double value_threshold(double sigma);

  // Foreground mask (CV_8U, 255 = foreground) by the bin lookup. Precondition: 8-bit BGR.
  // Throws InputError unless 0 < sigma <= kMaxThresholdSigma.
  cv::Mat foreground(const cv::Mat& bgr, double sigma) const;
  // Continuous Mahalanobis distance [sigma] of each pixel of `bgr(roi)` (CV_32F).
  cv::Mat distance(const cv::Mat& bgr, const cv::Rect& roi) const;

 private:
  void build_table();
  int bins_ = 32;
  cv::Vec3d mean_;
  cv::Matx33d cov_, icov_;
  long long count_ = 0;
  std::vector<double> table_;  // bins^3, index (b * bins + g) * bins + r (double: exp(-d^2/2) underflows float past 13 sigma)
};

}  // namespace jig::vision
