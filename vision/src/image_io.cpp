#include "jig/vision/image_io.hpp"

#include <fmt/core.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"

namespace jig::vision {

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
// Reads an image file with OpenCV `flags`; `what` ("image", "mask") names it in messages.
cv::Mat read_with(const std::filesystem::path& path, int flags, const char* what) {
  const std::string s = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(fmt::format("{}: {} file not found", s, what));
  cv::Mat img;
  try {
    img = cv::imread(s, flags);
  } catch (const cv::Exception& e) {
    throw InputError(fmt::format("{}: cannot decode {} ({})", s, what, e.msg));
  }
  if (img.empty()) throw InputError(fmt::format("{}: cannot decode {} (corrupt or not an image)", s, what));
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
  std::string ext = path.extension().string();
  if (ext.empty()) ext = ".png";
  std::vector<unsigned char> buf;
  try {
    if (!cv::imencode(ext, image, buf)) throw InputError(fmt::format("{}: cannot encode image", path.string()));
  } catch (const cv::Exception& e) {
    throw InputError(fmt::format("{}: cannot encode image ({})", path.string(), e.msg));
  }
  write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(buf.data()), buf.size()));
}

}  // namespace jig::vision
