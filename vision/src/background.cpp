#include "jig/vision/background.hpp"

#include <fmt/core.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <algorithm>
#include <array>
#include <cstdint>
#include <mutex>
#include <random>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

#include "jig/core/assert.hpp"
#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"
#include "jig/vision/image_io.hpp"
#include "buffers.hpp"

namespace jig::vision {

double BackgroundModel::bin_value(int b, int g, int r) const {
  return table_[static_cast<std::size_t>((b * bins_ + g) * bins_ + r)];
}

double BackgroundModel::value_threshold(double sigma) { return std::exp(-0.5 * sigma * sigma); }

// The last table foreground_table() made, for its (sigma, shadow floor).
struct BackgroundModel::TableCache {
  std::mutex m;
  bool valid = false;
  double sigma = 0, shadow_floor = 0;
  std::vector<unsigned char> fg;
};

void BackgroundModel::build_table() {
  table_cache_ = std::make_shared<TableCache>();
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

namespace {

// A colour seen while learning and how many pixels had it.
struct ColourCount {
  cv::Vec3d bgr;
  long long n = 0;
};

// Chi-square CDFs with 3 and 5 degrees of freedom (closed forms for odd degrees).
double chi2_cdf3(double x) { return std::erf(std::sqrt(x / 2)) - std::sqrt(2 * x / M_PI) * std::exp(-x / 2); }
double chi2_cdf5(double x) { return chi2_cdf3(x) - std::pow(x / 2, 1.5) * std::exp(-x / 2) / (0.75 * std::sqrt(M_PI)); }

// Mean and covariance (floor not added) of the colours with keep[i] (all when keep is empty).
void moments(const std::vector<ColourCount>& c, const std::vector<char>& keep, cv::Vec3d& mean, cv::Matx33d& cov,
             long long& n) {
  cv::Vec3d s1(0, 0, 0);
  cv::Matx33d s2 = cv::Matx33d::zeros();
  n = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (!keep.empty() && !keep[i]) continue;
    const double w = static_cast<double>(c[i].n);
    const cv::Vec3d& v = c[i].bgr;
    s1 += v * w;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) s2(a, b) += w * v[a] * v[b];
    n += c[i].n;
  }
  if (n == 0) return;
  mean = s1 * (1.0 / static_cast<double>(n));
  cov = s2 * (1.0 / static_cast<double>(n)) - mean * mean.t();
}

double mahalanobis2(const cv::Vec3d& x, const cv::Vec3d& mean, const cv::Matx33d& icov) {
  const cv::Vec3d v = x - mean;
  return (v.t() * icov * v)(0);
}

// The robust fit from a start set: alternate a fit and keeping the colours within
// kRobustCutSigma, the covariance divided by the variance a Gaussian keeps inside
// that cut (E[d^2 | d < c] / 3 = F5(c^2) / F3(c^2)), until the kept set is stable.
// Returns the kept colours' flags; mean and cov (floor included) of the last fit.
std::vector<char> robust_from(const std::vector<ColourCount>& c, std::vector<char> keep, cv::Vec3d& mean, cv::Matx33d& cov,
                              long long& kept, int* iterations) {
  const double cut2 = kRobustCutSigma * kRobustCutSigma;
  const double kept_variance = chi2_cdf5(cut2) / chi2_cdf3(cut2);
  int it = 0;
  for (; it < 200; ++it) {
    moments(c, keep, mean, cov, kept);
    if (it > 0) cov *= 1.0 / kept_variance;  // the first set is a box around a peak, not a cut
    for (int a = 0; a < 3; ++a) cov(a, a) += kVarianceFloor;
    const cv::Matx33d icov = cov.inv(cv::DECOMP_CHOLESKY);
    bool changed = false;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const char k = mahalanobis2(c[i].bgr, mean, icov) <= cut2;
      changed = changed || k != keep[i];
      keep[i] = k;
    }
    if (!changed) break;
  }
  moments(c, keep, mean, cov, kept);
  cov *= 1.0 / kept_variance;
  for (int a = 0; a < 3; ++a) cov(a, a) += kVarianceFloor;
  if (iterations) *iterations = it + 1;
  return keep;
}

// The main colour: robust fits started at the peaks of a coarse histogram (its local
// maxima, the 6 largest); the fit that keeps the most pixels wins among those no wider
// than kWideSpreadSd (a fit that grew over two surfaces is not a colour), else among all.
// (The densest bin alone can be a small, uniform object while a lit sheet spreads over
// many bins.)
std::vector<char> robust_fit(const std::vector<ColourCount>& c, cv::Vec3d& mean, cv::Matx33d& cov, int* iterations) {
  constexpr int kModeBin = 16, kN = 256 / kModeBin;  // [grey level] coarse bins
  constexpr std::size_t kStarts = 6;
  std::vector<long long> hist(kN * kN * kN, 0);
  auto bin_of = [&](const cv::Vec3d& v) {
    return std::array<int, 3>{static_cast<int>(v[0]) / kModeBin, static_cast<int>(v[1]) / kModeBin,
                              static_cast<int>(v[2]) / kModeBin};
  };
  auto at = [&](int b, int g, int r) { return hist[static_cast<std::size_t>((b * kN + g) * kN + r)]; };
  for (const auto& x : c) {
    const auto b = bin_of(x.bgr);
    hist[static_cast<std::size_t>((b[0] * kN + b[1]) * kN + b[2])] += x.n;
  }
  std::vector<std::pair<long long, std::array<int, 3>>> peaks;
  for (int b = 0; b < kN; ++b)
    for (int g = 0; g < kN; ++g)
      for (int r = 0; r < kN; ++r) {
        const long long h = at(b, g, r);
        if (h == 0) continue;
        bool peak = true;
        for (int db = -1; db <= 1 && peak; ++db)
          for (int dg = -1; dg <= 1 && peak; ++dg)
            for (int dr = -1; dr <= 1 && peak; ++dr) {
              const int B = b + db, G = g + dg, R = r + dr;
              if ((db || dg || dr) && B >= 0 && G >= 0 && R >= 0 && B < kN && G < kN && R < kN && at(B, G, R) > h) peak = false;
            }
        if (peak) peaks.push_back({h, {b, g, r}});
      }
  std::sort(peaks.begin(), peaks.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  if (peaks.size() > kStarts) peaks.resize(kStarts);
  std::vector<char> best;
  long long best_kept = -1;
  bool best_narrow = false;
  for (const auto& [h, pb] : peaks) {
    std::vector<char> keep(c.size(), 0);
    for (std::size_t i = 0; i < c.size(); ++i) {
      const auto b = bin_of(c[i].bgr);
      keep[i] = std::abs(b[0] - pb[0]) <= 1 && std::abs(b[1] - pb[1]) <= 1 && std::abs(b[2] - pb[2]) <= 1;
    }
    cv::Vec3d m;
    cv::Matx33d s;
    long long kept = 0;
    int it = 0;
    keep = robust_from(c, std::move(keep), m, s, kept, &it);
    const bool narrow = std::max({s(0, 0), s(1, 1), s(2, 2)}) <= kWideSpreadSd * kWideSpreadSd;
    if ((narrow && !best_narrow) || (narrow == best_narrow && kept > best_kept))
      best_kept = kept, best_narrow = narrow, best = std::move(keep), mean = m, cov = s, *iterations = it;
  }
  return best;
}

// Sarle's bimodality coefficient of the colours projected on the covariance's main axis.
double bimodality_coefficient(const std::vector<ColourCount>& c, const cv::Vec3d& mean, const cv::Matx33d& cov, long long n) {
  if (n < 4) return 0.0;
  cv::Mat evals, evecs;
  cv::eigen(cv::Mat(cov), evals, evecs);  // descending
  const cv::Vec3d axis(evecs.at<double>(0, 0), evecs.at<double>(0, 1), evecs.at<double>(0, 2));
  double m2 = 0, m3 = 0, m4 = 0;
  for (const auto& x : c) {
    const double t = (x.bgr - mean).dot(axis), w = static_cast<double>(x.n);
    m2 += w * t * t, m3 += w * t * t * t, m4 += w * t * t * t * t;
  }
  const double N = static_cast<double>(n);
  m2 /= N, m3 /= N, m4 /= N;
  if (m2 <= 0) return 0.0;
  const double skew = m3 / std::pow(m2, 1.5), excess = m4 / (m2 * m2) - 3.0;
  return (skew * skew + 1.0) / (excess + 3.0 * (N - 1) * (N - 1) / ((N - 2) * (N - 3)));
}

}  // namespace

BackgroundModel BackgroundModel::learn(const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& masks, int bins) {
  LearnOptions o;
  o.bins = bins;
  return learn(images, masks, o);
}

BackgroundModel BackgroundModel::learn(const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& masks,
                                       const LearnOptions& options) {
  const int bins = options.bins;
  if (bins < 4 || bins > 128) throw InputError(fmt::format("background model: bins {} not in [4, 128]", bins));
  if (options.border_px < 0) throw InputError(fmt::format("background model: border {} px is negative", options.border_px));
  if (images.empty()) throw InputError("background model: no background images");
  if (!masks.empty() && masks.size() != images.size() && masks.size() != 1)
    throw InputError(fmt::format("background model: {} masks for {} images (give one, or one per image)", masks.size(),
                                 images.size()));
  // The learning pixels' colours, packed 0xBBGGRR, sorted into (colour, count):
  // exact moments (integer sums in doubles), and a compact set for the robust fit.
  std::vector<std::uint32_t> packed;
  cv::Mat sheet;  // union of the masks
  bool same_size = true;
  for (std::size_t i = 0; i < images.size(); ++i) {
    const cv::Mat img = to_bgr(images[i], fmt::format("background image {}", i));
    cv::Mat mask;
    if (!masks.empty()) mask = masks.size() == 1 ? masks[0] : masks[i];
    if (!mask.empty()) {
      if (mask.size() != img.size())
        throw InputError(fmt::format("background mask {}: size {}x{} differs from image {} size {}x{}",
                                     masks.size() == 1 ? 0 : i, mask.cols, mask.rows, i, img.cols, img.rows));
      if (mask.channels() != 1) cv::cvtColor(mask, mask, cv::COLOR_BGR2GRAY);
      if (sheet.empty() && same_size) sheet = cv::Mat::zeros(img.size(), CV_8U);
      if (sheet.size() != img.size()) same_size = false;
      if (same_size) sheet.setTo(255, mask != 0);
    }
    cv::Mat use = mask.empty() ? cv::Mat(img.size(), CV_8U, cv::Scalar(255)) : cv::Mat(mask != 0);
    if (options.border_px > 0) {
      const int b = options.border_px;
      if (2 * b < img.cols && 2 * b < img.rows) use(cv::Rect(b, b, img.cols - 2 * b, img.rows - 2 * b)).setTo(0);
    }
    packed.reserve(packed.size() + static_cast<std::size_t>(cv::countNonZero(use)));
    for (int y = 0; y < img.rows; ++y) {
      const auto* p = img.ptr<cv::Vec3b>(y);
      const auto* m = use.ptr<unsigned char>(y);
      for (int x = 0; x < img.cols; ++x)
        if (m[x]) packed.push_back(static_cast<std::uint32_t>(p[x][0]) << 16 | static_cast<std::uint32_t>(p[x][1]) << 8 | p[x][2]);
    }
  }
  if (packed.size() < 100)
    throw InputError(fmt::format("background model: only {} background pixels (mask empty?), need >= 100", packed.size()));
  std::sort(packed.begin(), packed.end());
  std::vector<ColourCount> colours;
  for (std::size_t i = 0; i < packed.size();) {
    std::size_t j = i;
    while (j < packed.size() && packed[j] == packed[i]) ++j;
    const std::uint32_t v = packed[i];
    colours.push_back({cv::Vec3d(v >> 16, (v >> 8) & 255, v & 255), static_cast<long long>(j - i)});
    i = j;
  }
  const long long all = static_cast<long long>(packed.size());
  packed = {};

  BackgroundModel m;
  m.bins_ = bins;
  if (same_size) m.mask_ = sheet;
  long long n = 0;
  moments(colours, {}, m.mean_, m.cov_, n);
  const cv::Vec3d plain_mean = m.mean_;
  const cv::Matx33d plain = m.cov_;
  const long long plain_n = n;
  cv::Vec3d rmean;
  cv::Matx33d rcov;
  int iterations = 0;
  const std::vector<char> kept = robust_fit(colours, rmean, rcov, &iterations);
  if (options.robust) {
    m.mean_ = rmean;
    m.cov_ = rcov;  // floor included
    n = 0;
    for (std::size_t i = 0; i < colours.size(); ++i)
      if (kept[i]) n += colours[i].n;
  } else {
    for (int a = 0; a < 3; ++a) m.cov_(a, a) += kVarianceFloor;
  }
  m.count_ = n;
  if (options.robust && n < all / 2)
    m.warnings_.push_back(fmt::format(
        "robust learning: the main colour, mean BGR ({:.0f}, {:.0f}, {:.0f}), covers only {:.0f}% of the learning pixels: "
        "is it the background? (--mask the sheet)",
        m.mean_[0], m.mean_[1], m.mean_[2], 100.0 * static_cast<double>(n) / static_cast<double>(all)));
  // Diagnostics, on every learning pixel.
  {
    const cv::Matx33d ricov = rcov.inv(cv::DECOMP_CHOLESKY);
    long long out = 0;
    for (const auto& x : colours)
      if (mahalanobis2(x.bgr, rmean, ricov) > kOutlierSigma * kOutlierSigma) out += x.n;
    m.outlier_fraction_ = static_cast<double>(out) / static_cast<double>(all);
    m.bimodality_ = bimodality_coefficient(colours, plain_mean, plain, plain_n);
  }
  const cv::Vec3d sd(std::sqrt(m.cov_(0, 0)), std::sqrt(m.cov_(1, 1)), std::sqrt(m.cov_(2, 2)));
  if (std::max({sd[0], sd[1], sd[2]}) > kWideSpreadSd)
    m.warnings_.push_back(fmt::format(
        "wide model: sd (B, G, R) = ({:.1f}, {:.1f}, {:.1f}) grey levels, over {:g}: objects of nearby colours will not "
        "separate (learn from an empty sheet, --mask the sheet, or --robust)",
        sd[0], sd[1], sd[2], kWideSpreadSd));
  if (all < kFewPixels)
    m.warnings_.push_back(fmt::format("only {} learning pixels (under {}): a noisy model", all, kFewPixels));
  if (!options.robust && m.outlier_fraction_ > kMaxOutlierFraction)
    m.warnings_.push_back(fmt::format(
        "{:.1f}% of the learning pixels lie beyond {:g} sigma of the main colour (over {:g}%): objects in the learning "
        "images? (--robust learns the main colour only; or --mask the sheet)",
        100 * m.outlier_fraction_, kOutlierSigma, 100 * kMaxOutlierFraction));
  // Bimodal only when the other mode widens the model: a clipped (saturated) white is skewed too.
  const double plain_sd = std::sqrt(std::max({plain(0, 0), plain(1, 1), plain(2, 2)}));
  const double robust_sd = std::sqrt(std::max({rcov(0, 0), rcov(1, 1), rcov(2, 2)}));
  if (!options.robust && m.bimodality_ > kBimodalCoefficient && plain_sd > kWideningFactor * robust_sd)
    m.warnings_.push_back(fmt::format(
        "the colour histogram is bimodal (Sarle's coefficient {:.2f}, over {:g}): two kinds of surface in the learning "
        "images? (--robust, or --mask the sheet)",
        m.bimodality_, kBimodalCoefficient));
  if (!same_size) m.warnings_.push_back("the images differ in size: the model keeps no mask");
  m.build_table();
  return m;
}

double BackgroundModel::saturation() const {
  const double hi = std::max({mean_[0], mean_[1], mean_[2]}), lo = std::min({mean_[0], mean_[1], mean_[2]});
  return hi > 0 ? (hi - lo) / hi : 0.0;
}

namespace {

// The Mahalanobis distance [sigma] of colour x to the segment {a mean : a in [floor, 1]}
// (colour_distance()), with A mu and mu^T A mu given: one arithmetic for every caller, so
// the per-bin decisions of foreground_table() are those of colour_distance() to the bit.
double segment_distance(const cv::Vec3d& x, double floor, const cv::Vec3d& mean, const cv::Matx33d& icov,
                        const cv::Vec3d& Amu, double mAm) {
  // min over a in [floor, 1] of (x - a mu)^T A (x - a mu): a quadratic in a, minimum at mu^T A x / mu^T A mu.
  double a = mAm > 0 ? x.dot(Amu) / mAm : 1.0;
  a = std::clamp(a, floor, 1.0);
  const cv::Vec3d v = x - a * mean;
  return std::sqrt(std::max(0.0, (v.t() * icov * v)(0)));
}

#if defined(__x86_64__) || defined(__i386__)
bool has_ssse3() {
  static const bool yes = __builtin_cpu_supports("ssse3");
  return yes;
}

// The foreground lookup of 16 pixels at a time, from the start of a row of n BGR pixels:
// the channels separated by byte shuffles, the bin index (b >> s << 2k | g >> s << k | r >> s,
// bins = 2^k, s = 8 - k) in 16-bit lanes, then the table. Returns how many pixels it did (a
// multiple of 16; the caller does the rest). The same index as the per-pixel lookup.
__attribute__((target("ssse3"))) int lookup16(const unsigned char* p, unsigned char* o, int n, const unsigned char* fg, int k) {
  const __m128i mb0 = _mm_setr_epi8(0, 3, 6, 9, 12, 15, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1),
                mb1 = _mm_setr_epi8(-1, -1, -1, -1, -1, -1, 2, 5, 8, 11, 14, -1, -1, -1, -1, -1),
                mb2 = _mm_setr_epi8(-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, 1, 4, 7, 10, 13),
                mg0 = _mm_setr_epi8(1, 4, 7, 10, 13, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1),
                mg1 = _mm_setr_epi8(-1, -1, -1, -1, -1, 0, 3, 6, 9, 12, 15, -1, -1, -1, -1, -1),
                mg2 = _mm_setr_epi8(-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, 2, 5, 8, 11, 14),
                mr0 = _mm_setr_epi8(2, 5, 8, 11, 14, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1),
                mr1 = _mm_setr_epi8(-1, -1, -1, -1, -1, 1, 4, 7, 10, 13, -1, -1, -1, -1, -1, -1),
                mr2 = _mm_setr_epi8(-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, 0, 3, 6, 9, 12, 15);
  const __m128i zero = _mm_setzero_si128();
  const __m128i s = _mm_cvtsi32_si128(8 - k), sk = _mm_cvtsi32_si128(k), s2k = _mm_cvtsi32_si128(2 * k);
  alignas(16) std::uint16_t idx[16];
  int x = 0;
  for (; x + 16 <= n; x += 16, p += 48) {
    const __m128i a0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)),
                  a1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 16)),
                  a2 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 32));
    const __m128i b = _mm_or_si128(_mm_or_si128(_mm_shuffle_epi8(a0, mb0), _mm_shuffle_epi8(a1, mb1)), _mm_shuffle_epi8(a2, mb2));
    const __m128i g = _mm_or_si128(_mm_or_si128(_mm_shuffle_epi8(a0, mg0), _mm_shuffle_epi8(a1, mg1)), _mm_shuffle_epi8(a2, mg2));
    const __m128i r = _mm_or_si128(_mm_or_si128(_mm_shuffle_epi8(a0, mr0), _mm_shuffle_epi8(a1, mr1)), _mm_shuffle_epi8(a2, mr2));
    auto index = [&](__m128i bb, __m128i gg, __m128i rr) {
      return _mm_or_si128(_mm_or_si128(_mm_sll_epi16(_mm_srl_epi16(bb, s), s2k), _mm_sll_epi16(_mm_srl_epi16(gg, s), sk)),
                          _mm_srl_epi16(rr, s));
    };
    _mm_store_si128(reinterpret_cast<__m128i*>(idx),
                    index(_mm_unpacklo_epi8(b, zero), _mm_unpacklo_epi8(g, zero), _mm_unpacklo_epi8(r, zero)));
    _mm_store_si128(reinterpret_cast<__m128i*>(idx + 8),
                    index(_mm_unpackhi_epi8(b, zero), _mm_unpackhi_epi8(g, zero), _mm_unpackhi_epi8(r, zero)));
    for (int i = 0; i < 16; ++i) o[x + i] = fg[idx[i]];
  }
  return x;
}
#else
bool has_ssse3() { return false; }
int lookup16(const unsigned char*, unsigned char*, int, const unsigned char*, int) { return 0; }
#endif

void check_foreground_args(double sigma, double shadow_floor) {
  if (!(sigma > 0 && sigma <= kMaxThresholdSigma))
    throw InputError(fmt::format("foreground threshold {} sigma not in (0, {}]", sigma, kMaxThresholdSigma));
  if (!(shadow_floor > 0 && shadow_floor <= 1))
    throw InputError(fmt::format("shadow floor {} not in (0, 1] (the darkest a shadow leaves the background)", shadow_floor));
}

}  // namespace

double BackgroundModel::colour_distance(const cv::Vec3d& x, double floor) const {
  const cv::Vec3d Amu = icov_ * mean_;
  return segment_distance(x, floor, mean_, icov_, Amu, mean_.dot(Amu));
}

std::vector<unsigned char> BackgroundModel::foreground_table(double sigma, double shadow_floor) const {
  check_foreground_args(sigma, shadow_floor);
  if (table_cache_) {
    {
      const std::lock_guard<std::mutex> lock(table_cache_->m);
      if (table_cache_->valid && table_cache_->sigma == sigma && table_cache_->shadow_floor == shadow_floor)
        return table_cache_->fg;
    }
    std::vector<unsigned char> fg = foreground_table_uncached(sigma, shadow_floor);
    const std::lock_guard<std::mutex> lock(table_cache_->m);
    table_cache_->valid = true;
    table_cache_->sigma = sigma;
    table_cache_->shadow_floor = shadow_floor;
    table_cache_->fg = fg;
    return fg;
  }
  return foreground_table_uncached(sigma, shadow_floor);
}

std::vector<unsigned char> BackgroundModel::foreground_table_uncached(double sigma, double shadow_floor) const {
  const double thr = value_threshold(sigma);
  std::vector<unsigned char> fg(table_.size());
  if (shadow_floor >= 1) {
    for (std::size_t i = 0; i < table_.size(); ++i) fg[i] = table_[i] < thr ? 255 : 0;
    return fg;
  }
  // The bin centre's distance to the shadow segment, where the bin is beyond the threshold at all.
  const cv::Vec3d Amu = icov_ * mean_;
  const double mAm = mean_.dot(Amu);
  const double w = 256.0 / bins_;
  std::size_t k = 0;
  for (int b = 0; b < bins_; ++b)
    for (int g = 0; g < bins_; ++g)
      for (int r = 0; r < bins_; ++r, ++k) {
        const cv::Vec3d c((b + 0.5) * w - 0.5, (g + 0.5) * w - 0.5, (r + 0.5) * w - 0.5);
        fg[k] = table_[k] < thr && segment_distance(c, shadow_floor, mean_, icov_, Amu, mAm) > sigma ? 255 : 0;
      }
  return fg;
}

cv::Mat BackgroundModel::foreground(const cv::Mat& bgr, double sigma, double shadow_floor) const {
  CV_Assert(bgr.type() == CV_8UC3);
  const std::vector<unsigned char> table = foreground_table(sigma, shadow_floor);
  cv::Mat out;
  foreground(bgr, table, out);
  return out;
}

void BackgroundModel::foreground(const cv::Mat& bgr, const std::vector<unsigned char>& table, cv::Mat& out) const {
  CV_Assert(bgr.type() == CV_8UC3);
  JIG_ASSERT(table.size() == table_.size(), "foreground: a table of another model");
  // The bin index as a sum of one offset per channel: (b' * bins + g') * bins + r' with
  // c' = c * bins / 256 (c >> shift for a power of two), looked up per channel value.
  std::array<std::int32_t, 256> ob{}, og{}, orr{};
  for (int v = 0; v < 256; ++v) {
    const int q = v * bins_ / 256;
    ob[static_cast<std::size_t>(v)] = q * bins_ * bins_;
    og[static_cast<std::size_t>(v)] = q * bins_;
    orr[static_cast<std::size_t>(v)] = q;
  }
  detail::reuse(out, bgr.size(), CV_8U);
  const unsigned char* fg = table.data();
  int k = 0;  // bins = 2^k: 16 pixels at a time (SSSE3) while the index fits 16 bits
  while ((1 << k) < bins_) ++k;
  const bool simd = (1 << k) == bins_ && 3 * k <= 16 && has_ssse3();
  cv::parallel_for_(cv::Range(0, bgr.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const unsigned char* p = bgr.ptr<unsigned char>(y);
      unsigned char* o = out.ptr<unsigned char>(y);
      const int x0 = simd ? lookup16(p, o, bgr.cols, fg, k) : 0;
      p += 3 * x0;
      for (int x = x0; x < bgr.cols; ++x, p += 3) o[x] = fg[ob[p[0]] + og[p[1]] + orr[p[2]]];
    }
  });
}

cv::Mat BackgroundModel::distance(const cv::Mat& bgr, const cv::Rect& roi, double shadow_floor) const {
  cv::Mat out;
  distance(bgr, roi, shadow_floor, out);
  return out;
}

void BackgroundModel::distance(const cv::Mat& bgr, const cv::Rect& roi, double shadow_floor, cv::Mat& out,
                               const cv::Mat& where) const {
  CV_Assert(bgr.type() == CV_8UC3);
  CV_Assert(shadow_floor > 0 && shadow_floor <= 1);
  CV_Assert((roi & cv::Rect(0, 0, bgr.cols, bgr.rows)) == roi);
  CV_Assert(where.empty() || (where.type() == CV_8U && where.size() == roi.size()));
  if (out.size() != roi.size() || out.type() != CV_32F) detail::reuse(out, roi.size(), CV_32F);
  const cv::Matx33d& A = icov_;
  const cv::Vec3d Amu = icov_ * mean_;
  const double mAm = mean_.dot(Amu);
  const bool shadows = !(shadow_floor >= 1 || !(mAm > 0));
  const double m0 = mean_[0], m1 = mean_[1], m2 = mean_[2], u0 = Amu[0], u1 = Amu[1], u2 = Amu[2];
  const double a00 = A(0, 0), a11 = A(1, 1), a22 = A(2, 2), a01 = A(0, 1), a02 = A(0, 2), a12 = A(1, 2);
  // One row's channels as doubles, then straight-line arithmetic the compiler vectorises
  // (the same operations in the same order as per pixel: the same values to the bit).
  std::vector<double> c0(static_cast<std::size_t>(roi.width)), c1(c0.size()), c2(c0.size());
  for (int y = 0; y < roi.height; ++y) {
    float* o = out.ptr<float>(y);
    int x0 = 0, x1 = roi.width;  // the span computed
    if (!where.empty()) {
      const unsigned char* w = where.ptr<unsigned char>(y);
      while (x0 < x1 && !w[x0]) ++x0;
      while (x1 > x0 && !w[x1 - 1]) --x1;
      std::fill(o, o + x0, 0.0f);
      std::fill(o + x1, o + roi.width, 0.0f);
    }
    const unsigned char* p = bgr.ptr<unsigned char>(roi.y + y) + 3 * roi.x;
    for (int x = x0; x < x1; ++x) {
      c0[static_cast<std::size_t>(x)] = p[3 * x];
      c1[static_cast<std::size_t>(x)] = p[3 * x + 1];
      c2[static_cast<std::size_t>(x)] = p[3 * x + 2];
    }
    const double* b = c0.data();
    const double* g = c1.data();
    const double* r = c2.data();
    int x = x0;
#if defined(__SSE2__)
    // Two pixels at a time: the same IEEE operations as the scalar loop below (maxpd/minpd
    // pick as the comparisons there do for these finite values).
    const __m128d U0 = _mm_set1_pd(u0), U1 = _mm_set1_pd(u1), U2 = _mm_set1_pd(u2), MAM = _mm_set1_pd(mAm),
                  LO = _mm_set1_pd(shadow_floor), ONE = _mm_set1_pd(1.0), ZERO = _mm_setzero_pd(), TWO = _mm_set1_pd(2.0),
                  M0 = _mm_set1_pd(m0), M1 = _mm_set1_pd(m1), M2 = _mm_set1_pd(m2), A00 = _mm_set1_pd(a00),
                  A11 = _mm_set1_pd(a11), A22 = _mm_set1_pd(a22), A01 = _mm_set1_pd(a01), A02 = _mm_set1_pd(a02),
                  A12 = _mm_set1_pd(a12);
    for (; x + 2 <= x1; x += 2) {
      const __m128d B = _mm_loadu_pd(b + x), G = _mm_loadu_pd(g + x), R = _mm_loadu_pd(r + x);
      __m128d a = ONE;
      if (shadows) {
        const __m128d t =
            _mm_div_pd(_mm_add_pd(_mm_add_pd(_mm_mul_pd(B, U0), _mm_mul_pd(G, U1)), _mm_mul_pd(R, U2)), MAM);
        a = _mm_min_pd(_mm_max_pd(t, LO), ONE);
      }
      const __m128d v0 = _mm_sub_pd(B, _mm_mul_pd(a, M0)), v1 = _mm_sub_pd(G, _mm_mul_pd(a, M1)),
                    v2 = _mm_sub_pd(R, _mm_mul_pd(a, M2));
      const __m128d sq = _mm_add_pd(_mm_add_pd(_mm_mul_pd(_mm_mul_pd(A00, v0), v0), _mm_mul_pd(_mm_mul_pd(A11, v1), v1)),
                                    _mm_mul_pd(_mm_mul_pd(A22, v2), v2));
      const __m128d cross = _mm_add_pd(_mm_add_pd(_mm_mul_pd(_mm_mul_pd(A01, v0), v1), _mm_mul_pd(_mm_mul_pd(A02, v0), v2)),
                                       _mm_mul_pd(_mm_mul_pd(A12, v1), v2));
      const __m128d d2 = _mm_add_pd(sq, _mm_mul_pd(TWO, cross));
      _mm_storel_pi(reinterpret_cast<__m64*>(o + x), _mm_cvtpd_ps(_mm_sqrt_pd(_mm_max_pd(d2, ZERO))));
    }
#endif
    for (; x < x1; ++x) {
      // The nearest point a * mean of the shadow segment (a = 1 without shadows).
      double a = 1.0;
      if (shadows) {
        const double t = (b[x] * u0 + g[x] * u1 + r[x] * u2) / mAm;
        a = t < shadow_floor ? shadow_floor : (1.0 < t ? 1.0 : t);  // std::clamp(t, shadow_floor, 1.0)
      }
      const double v0 = b[x] - a * m0, v1 = g[x] - a * m1, v2 = r[x] - a * m2;
      const double d2 = a00 * v0 * v0 + a11 * v1 * v1 + a22 * v2 * v2 + 2 * (a01 * v0 * v1 + a02 * v0 * v2 + a12 * v1 * v2);
      o[x] = static_cast<float>(std::sqrt(d2 > 0.0 ? d2 : 0.0));  // std::max(0.0, d2)
    }
  }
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
    fs << "outlier_fraction" << outlier_fraction_ << "bimodality" << bimodality_;
    fs << "warnings" << "[";
    for (const auto& w : warnings_) fs << w;
    fs << "]";
    if (!mask_.empty()) {
      // Run-length rows (y, x_begin, x_end) of the mask: a sheet's mask is a few
      // thousand numbers, where FileStorage's text of the raw mask is megabytes.
      std::vector<int> runs;
      for (int y = 0; y < mask_.rows; ++y) {
        const auto* m = mask_.ptr<unsigned char>(y);
        for (int x = 0; x < mask_.cols;) {
          if (!m[x]) {
            ++x;
            continue;
          }
          int e = x;
          while (e < mask_.cols && m[e]) ++e;
          runs.insert(runs.end(), {y, x, e});
          x = e;
        }
      }
      fs << "mask_size" << cv::Size(mask_.cols, mask_.rows);
      fs << "mask_runs" << cv::Mat(static_cast<int>(runs.size() / 3), 3, CV_32S, runs.data());
    }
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
    if (version < kOldestBackgroundFormatVersion || version > kBackgroundFormatVersion)
      throw InputError(fmt::format("{}: background model format version {}, this jig reads versions {} to {} (relearn "
                                   "it with `jig bg learn`)",
                                   src, version, kOldestBackgroundFormatVersion, kBackgroundFormatVersion));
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
    if (version >= 2) {
      for (const char* key : {"outlier_fraction", "bimodality"})
        if (!root[key].empty() && !root[key].isReal() && !root[key].isInt())
          throw InputError(fmt::format("{}: {}: expected a number", src, key));
      m.outlier_fraction_ = root["outlier_fraction"].empty() ? 0.0 : static_cast<double>(root["outlier_fraction"]);
      m.bimodality_ = root["bimodality"].empty() ? 0.0 : static_cast<double>(root["bimodality"]);
      const cv::FileNode w = root["warnings"];
      if (!w.empty()) {
        if (!w.isSeq()) throw InputError(fmt::format("{}: warnings: expected a list of strings", src));
        for (const auto& e : w) {
          if (!e.isString()) throw InputError(fmt::format("{}: warnings: expected a list of strings", src));
          m.warnings_.push_back(static_cast<std::string>(e));
        }
      }
      if (!root["mask_size"].empty()) {
        cv::Size size;
        cv::Mat runs;
        root["mask_size"] >> size;
        root["mask_runs"] >> runs;
        if (size.width < 1 || size.height < 1 || size.width > kMaxMaskSide || size.height > kMaxMaskSide)
          throw InputError(fmt::format("{}: mask_size: {}x{} is not an image size (1..{} px a side)", src, size.width,
                                       size.height, kMaxMaskSide));
        if (!runs.empty() && (runs.type() != CV_32S || runs.cols != 3))
          throw InputError(fmt::format("{}: mask_runs: expected rows of 3 integers (y, x_begin, x_end)", src));
        m.mask_ = cv::Mat::zeros(size, CV_8U);
        for (int i = 0; i < runs.rows; ++i) {
          const int y = runs.at<int>(i, 0), x0 = runs.at<int>(i, 1), x1 = runs.at<int>(i, 2);
          if (y < 0 || y >= size.height || x0 < 0 || x1 > size.width || x0 >= x1)
            throw InputError(fmt::format("{}: mask_runs: row {} ({}, {}, {}) is outside the {}x{} mask", src, i, y, x0,
                                         x1, size.width, size.height));
          m.mask_.row(y).colRange(x0, x1).setTo(255);
        }
        if (cv::countNonZero(m.mask_) == 0)
          throw InputError(fmt::format("{}: mask_runs: the mask is empty (no pixel to look at)", src));
      }
    }
  } catch (const cv::Exception& e) {
    throw InputError(fmt::format("{}: not a readable background model ({})", src, e.err));
  }
  return m;
}

}  // namespace jig::vision
