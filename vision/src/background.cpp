#include "jig/vision/background.hpp"

#include <fmt/core.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"
#include "jig/vision/image_io.hpp"

namespace jig::vision {

double BackgroundModel::bin_value(int b, int g, int r) const {
  return table_[static_cast<std::size_t>((b * bins_ + g) * bins_ + r)];
}

double BackgroundModel::value_threshold(double sigma) { return std::exp(-0.5 * sigma * sigma); }

void BackgroundModel::build_table() {
  icov_ = cov_.inv(cv::DECOMP_CHOLESKY);
  table_.assign(static_cast<std::size_t>(bins_) * bins_ * bins_, 0.0);
  const double w = 256.0 / bins_;
  std::size_t k = 0;
  for (int b = 0; b < bins_; ++b)
    for (int g = 0; g < bins_; ++g)
      for (int r = 0; r < bins_; ++r) {
        const cv::Vec3d v = cv::Vec3d((b + 0.5) * w - 0.5, (g + 0.5) * w - 0.5, (r + 0.5) * w - 0.5) - mean_;
        const double d2 = (v.t() * icov_ * v)(0);
        table_[k++] = std::exp(-0.5 * d2);
      }
}

BackgroundModel BackgroundModel::learn(const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& masks, int bins) {
  if (bins < 4 || bins > 128) throw InputError(fmt::format("background model: bins {} not in [4, 128]", bins));
  if (images.empty()) throw InputError("background model: no background images");
  if (!masks.empty() && masks.size() != images.size() && masks.size() != 1)
    throw InputError(fmt::format("background model: {} masks for {} images (give one, or one per image)", masks.size(),
                                 images.size()));
  // Moments of the background colours; the Gaussian fitted to the histogram at
  // full 8-bit resolution (moment matching), then evaluated at the B^3 bin centres.
  cv::Vec3d s1(0, 0, 0);
  cv::Matx33d s2 = cv::Matx33d::zeros();
  long long n = 0;
  std::vector<long long> hist(256 * 3, 0);
  for (std::size_t i = 0; i < images.size(); ++i) {
    const cv::Mat img = to_bgr(images[i], fmt::format("background image {}", i));
    cv::Mat mask;
    if (!masks.empty()) mask = masks.size() == 1 ? masks[0] : masks[i];
    if (!mask.empty()) {
      if (mask.size() != img.size())
        throw InputError(fmt::format("background mask {}: size {}x{} differs from image {} size {}x{}",
                                     masks.size() == 1 ? 0 : i, mask.cols, mask.rows, i, img.cols, img.rows));
      if (mask.channels() != 1) cv::cvtColor(mask, mask, cv::COLOR_BGR2GRAY);
    }
    // Per-row sums in doubles: exact for 8-bit values.
    for (int y = 0; y < img.rows; ++y) {
      const auto* p = img.ptr<cv::Vec3b>(y);
      const auto* m = mask.empty() ? nullptr : mask.ptr<unsigned char>(y);
      for (int x = 0; x < img.cols; ++x) {
        if (m && m[x] == 0) continue;
        const cv::Vec3d v(p[x][0], p[x][1], p[x][2]);
        s1 += v;
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) s2(a, b) += v[a] * v[b];
        ++n;
      }
    }
  }
  if (n < 100) throw InputError(fmt::format("background model: only {} background pixels (mask empty?), need >= 100", n));
  BackgroundModel m;
  m.bins_ = bins;
  m.count_ = n;
  m.mean_ = s1 * (1.0 / static_cast<double>(n));
  m.cov_ = s2 * (1.0 / static_cast<double>(n)) - m.mean_ * m.mean_.t();
  for (int a = 0; a < 3; ++a) m.cov_(a, a) += kVarianceFloor;
  m.build_table();
  return m;
}

cv::Mat BackgroundModel::foreground(const cv::Mat& bgr, double sigma) const {
  CV_Assert(bgr.type() == CV_8UC3);
  if (!(sigma > 0 && sigma <= kMaxThresholdSigma))
    throw InputError(fmt::format("foreground threshold {} sigma not in (0, {}]", sigma, kMaxThresholdSigma));
  const double thr = value_threshold(sigma);
  // Per-bin decision once, then a byte lookup per pixel.
  std::vector<unsigned char> fg(table_.size());
  for (std::size_t i = 0; i < table_.size(); ++i) fg[i] = table_[i] < thr ? 255 : 0;
  int shift = 0;
  while ((256 >> shift) > bins_) ++shift;
  const bool pow2 = (256 >> shift) == bins_;
  cv::Mat out(bgr.size(), CV_8U);
  const int nb = bins_;
  cv::parallel_for_(cv::Range(0, bgr.rows), [&](const cv::Range& r) {
    for (int y = r.start; y < r.end; ++y) {
      const auto* p = bgr.ptr<cv::Vec3b>(y);
      auto* o = out.ptr<unsigned char>(y);
      if (pow2) {
        for (int x = 0; x < bgr.cols; ++x)
          o[x] = fg[static_cast<std::size_t>((((p[x][0] >> shift) * nb) + (p[x][1] >> shift)) * nb + (p[x][2] >> shift))];
      } else {
        for (int x = 0; x < bgr.cols; ++x) {
          const int b = p[x][0] * nb / 256, g = p[x][1] * nb / 256, rr = p[x][2] * nb / 256;
          o[x] = fg[static_cast<std::size_t>((b * nb + g) * nb + rr)];
        }
      }
    }
  });
  return out;
}

cv::Mat BackgroundModel::distance(const cv::Mat& bgr, const cv::Rect& roi) const {
  CV_Assert(bgr.type() == CV_8UC3);
  cv::Mat out(roi.size(), CV_32F);
  const cv::Matx33d& A = icov_;
  for (int y = 0; y < roi.height; ++y) {
    const auto* p = bgr.ptr<cv::Vec3b>(roi.y + y) + roi.x;
    auto* o = out.ptr<float>(y);
    for (int x = 0; x < roi.width; ++x) {
      const double v0 = p[x][0] - mean_[0], v1 = p[x][1] - mean_[1], v2 = p[x][2] - mean_[2];
      const double d2 = A(0, 0) * v0 * v0 + A(1, 1) * v1 * v1 + A(2, 2) * v2 * v2 +
                        2 * (A(0, 1) * v0 * v1 + A(0, 2) * v0 * v2 + A(1, 2) * v1 * v2);
      o[x] = static_cast<float>(std::sqrt(std::max(0.0, d2)));
    }
  }
  return out;
}

void BackgroundModel::save(const std::filesystem::path& path) const {
  silence_opencv_log();
  const auto write = [&](cv::FileStorage& fs) {
    fs << "jig_background_model" << "{";
    fs << "format_version" << kBackgroundFormatVersion;
    fs << "bins" << bins_;
    fs << "pixel_count" << static_cast<double>(count_);
    fs << "mean" << cv::Mat(mean_);
    fs << "covariance" << cv::Mat(cov_);
    fs << "table" << cv::Mat(1, static_cast<int>(table_.size()), CV_64F, const_cast<double*>(table_.data()));
    fs << "}";
  };
  const std::string name = path.filename().string();
  const bool gz = name.size() > 3 && name.compare(name.size() - 3, 3, ".gz") == 0;
  if (!gz) {
    // Serialised in memory (the format from the extension: .xml, .json, else YAML),
    // then written like every output file (write_file_atomic: temp + rename,
    // output path checks, `-` for stdout).
    const std::string ext = path.extension().string();
    const char* fmt_hint = ext == ".xml" ? ".xml" : ext == ".json" ? ".json" : ".yml";
    std::string text;
    try {
      cv::FileStorage fs(fmt_hint, cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
      write(fs);
      text = fs.releaseAndGetString();
    } catch (const cv::Exception& e) {
      throw InputError(fmt::format("{}: cannot write background model ({})", path.string(), e.err));
    }
    write_file_atomic(path, text);
    return;
  }
  const auto dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw InputError(fmt::format("{}: cannot write background model (no folder {})", path.string(), dir.string()));
  if (std::filesystem::is_directory(path, ec))
    throw InputError(fmt::format("{}: is a directory, cannot write the background model there", path.string()));
  std::random_device rd;
  // Same extension as the target, so FileStorage picks the same format.
  const auto tmp = dir / fmt::format(".tmp{}-{}-{}", ::getpid(), rd(), name);
  try {
    cv::FileStorage fs(tmp.string(), cv::FileStorage::WRITE);
    if (!fs.isOpened()) throw InputError(fmt::format("{}: cannot write background model", path.string()));
    write(fs);
    fs.release();
  } catch (const cv::Exception& e) {
    std::filesystem::remove(tmp, ec);
    throw InputError(fmt::format("{}: cannot write background model ({})", path.string(), e.err));
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw InputError(fmt::format("{}: cannot write background model ({})", path.string(), ec.message()));
  }
}

BackgroundModel BackgroundModel::load(const std::filesystem::path& path) {
  // `-`: the model's YAML text from stdin (read once, parsed from memory).
  const bool from_stdin = is_stdio(path);
  const std::string src = from_stdin ? std::string("stdin") : path.string();
  silence_opencv_log();
  std::string text;
  if (from_stdin) {
    text = read_file(path);
    if (text.empty()) throw InputError("stdin: empty input (0 bytes), not a background model");
  } else {
    struct stat st {};
    if (::stat(src.c_str(), &st) != 0) {
      const int err = errno;
      if (err == ENOENT) throw InputError(fmt::format("{}: background model file not found", src));
      throw InputError(fmt::format("{}: cannot read background model ({})", src, std::strerror(err)));
    }
    if (S_ISDIR(st.st_mode)) throw InputError(fmt::format("{}: is a directory, not a background model file", src));
    if (!S_ISREG(st.st_mode)) throw InputError(fmt::format("{}: not a regular file (background model expected)", src));
    if (st.st_size == 0) throw InputError(fmt::format("{}: empty file (0 bytes), not a background model", src));
  }
  BackgroundModel m;
  try {
    cv::FileStorage fs = from_stdin ? cv::FileStorage(text, cv::FileStorage::READ | cv::FileStorage::MEMORY)
                                    : cv::FileStorage(src, cv::FileStorage::READ);
    if (!fs.isOpened()) throw InputError(fmt::format("{}: cannot read background model", src));
    const cv::FileNode root = fs["jig_background_model"];
    if (root.empty() || !root.isMap())
      throw InputError(fmt::format("{}: not a jig background model (no jig_background_model section)", src));
    if (root["format_version"].empty() || !root["format_version"].isInt())
      throw InputError(fmt::format("{}: background model has no format_version", src));
    const int version = static_cast<int>(root["format_version"]);
    if (version != kBackgroundFormatVersion)
      throw InputError(fmt::format("{}: background model format version {}, this jig reads version {} (relearn it with "
                                   "`jig bg learn`)",
                                   src, version, kBackgroundFormatVersion));
    if (!root["bins"].isInt()) throw InputError(fmt::format("{}: bins: expected an integer in [4, 128]", src));
    m.bins_ = static_cast<int>(root["bins"]);
    if (!root["pixel_count"].isReal() && !root["pixel_count"].isInt())
      throw InputError(fmt::format("{}: pixel_count: expected a number", src));
    const double count = static_cast<double>(root["pixel_count"]);
    if (!(count >= 0 && count <= kMaxPixelCount) || count != std::floor(count))
      throw InputError(fmt::format("{}: pixel_count: {} is not a pixel count (an integer in 0..{:g})", src, count,
                                   kMaxPixelCount));
    m.count_ = static_cast<long long>(count);
    cv::Mat mean, cov, table;
    root["mean"] >> mean;
    root["covariance"] >> cov;
    root["table"] >> table;
    if (m.bins_ < 4 || m.bins_ > 128) throw InputError(fmt::format("{}: bins: {} not in [4, 128]", src, m.bins_));
    if (mean.total() != 3 || mean.type() != CV_64F) throw InputError(fmt::format("{}: mean: expected 3 doubles", src));
    if (cov.rows != 3 || cov.cols != 3 || cov.type() != CV_64F)
      throw InputError(fmt::format("{}: covariance: expected a 3x3 double matrix", src));
    if (table.type() != CV_64F || table.total() != static_cast<std::size_t>(m.bins_) * m.bins_ * m.bins_)
      throw InputError(fmt::format("{}: table: expected {}^3 doubles, got {}", src, m.bins_, table.total()));
    m.mean_ = cv::Vec3d(mean.ptr<double>());
    m.cov_ = cv::Matx33d(cov.ptr<double>());
    for (int i = 0; i < 3; ++i)
      if (!(m.mean_[i] >= 0 && m.mean_[i] <= 255))
        throw InputError(fmt::format("{}: mean: channel {} is {}, expected a colour value in [0, 255]", src, i, m.mean_[i]));
    for (int i = 0; i < 9; ++i)
      if (!(std::abs(m.cov_.val[i]) <= kMaxColourVariance))
        throw InputError(fmt::format("{}: covariance: entry {} is {}, expected a finite value within +-{} (8-bit colours)",
                                     src, i, m.cov_.val[i], kMaxColourVariance));
    cv::Matx33d L = m.cov_;
    if (!cv::Cholesky(L.val, 3 * sizeof(double), 3, nullptr, 0, 0))
      throw InputError(fmt::format("{}: covariance is not positive definite", src));
    m.build_table();  // the stored table must be the Gaussian's values
    const double* t = table.ptr<double>();
    for (std::size_t i = 0; i < m.table_.size(); ++i)
      if (!(std::abs(t[i] - m.table_[i]) <= 1e-9 * std::max(1e-300, m.table_[i]) + 1e-300))
        throw InputError(fmt::format("{}: table does not match the stored Gaussian (bin {}: {} vs {})", src, i, t[i],
                                     m.table_[i]));
  } catch (const cv::Exception& e) {
    throw InputError(fmt::format("{}: not a readable background model ({})", src, e.err));
  }
  return m;
}

}  // namespace jig::vision
