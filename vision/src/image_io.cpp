#include "jig/vision/image_io.hpp"

#include <fmt/core.h>

#include <opencv2/core/utils/logger.hpp>
#include "jig/core/opencv_io.hpp"

#include <mutex>
#include <opencv2/imgproc.hpp>

#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"
#include "jig/core/image_file.hpp"
#include "jpeg_check.hpp"

namespace jig::vision {

void silence_opencv_log() {
  static std::once_flag once;
  std::call_once(once, [] { cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT); });
}

cv::Mat to_bgr(const cv::Mat& image, const std::string& what) {
  if (image.empty()) throw InputError(fmt::format("{}: empty image", what));
  if (image.depth() != CV_8U)
    throw InputError(fmt::format("{}: expected an 8-bit image, got depth {}", what, image.depth()));
  cv::Mat out;
  switch (image.channels()) {
    case 1: cv::cvtColor(image, out, cv::COLOR_GRAY2BGR); break;
    case 3: out = image; break;
    case 4: cv::cvtColor(image, out, cv::COLOR_BGRA2BGR); break;
    default: throw InputError(fmt::format("{}: {} channels, expected 1, 3 or 4", what, image.channels()));
  }
  return out;
}

namespace {
// Reads an image file with OpenCV `flags`; `what` ("image", "mask") names it in
// messages. The bytes are checked first (jig/core/image_file.hpp: folder,
// permission, empty, truncated PNG/JPEG, absurd size), so that OpenCV never
// warns on its own; its log is silenced and its exceptions become InputError.
cv::Mat read_with(const std::filesystem::path& path, int flags, const char* what) {
  silence_opencv_log();
  const std::string s = path.string();
  ImageHeader header;
  const std::string bytes = read_image_file(path, what, &header);
  if (header.format == "jpeg")
    if (const std::string damage = detail::jpeg_damage(bytes); !damage.empty())
      throw InputError(fmt::format("{}: {}: {}", s, what, damage));
  cv::Mat img;
  try {
    const cv::Mat buf(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
    img = jig::cvio::imdecode(buf, flags);
  } catch (const cv::Exception& e) {
    throw InputError(fmt::format("{}: cannot decode {} ({})", s, what, e.err));
  }
  if (img.empty()) throw InputError(fmt::format("{}: cannot decode {} (corrupt, or not an image format jig reads)", s, what));
  return img;
}
}  // namespace

cv::Mat read_image(const std::filesystem::path& path) { return read_with(path, cv::IMREAD_COLOR, "image"); }

cv::Mat read_mask(const std::filesystem::path& path, cv::Size expected) {
  const std::string s = path.string();
  const cv::Mat m = read_with(path, cv::IMREAD_GRAYSCALE, "mask");
  if (expected.area() > 0 && m.size() != expected)
    throw InputError(fmt::format("{}: mask is {}x{}, the image is {}x{}", s, m.cols, m.rows, expected.width,
                                 expected.height));
  return m;
}

void write_image(const std::filesystem::path& path, const cv::Mat& image) {
  silence_opencv_log();
  std::string ext = path.extension().string();
  if (ext.empty()) ext = ".png";
  std::vector<unsigned char> buf;
  try {
    if (!jig::cvio::imencode(ext, image, buf)) throw InputError(fmt::format("{}: cannot encode image", path.string()));
  } catch (const cv::Exception& e) {
    throw InputError(fmt::format("{}: cannot encode image ({})", path.string(), e.err));
  }
  write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(buf.data()), buf.size()));
}

}  // namespace jig::vision
