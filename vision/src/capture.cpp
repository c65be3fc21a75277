#include "jig/vision/capture.hpp"

#include <fmt/core.h>

#include <filesystem>
#include "jig/core/opencv_io.hpp"

#include "jig/core/error.hpp"
#include "jig/core/image_file.hpp"
#include "jig/vision/image_io.hpp"

namespace jig::vision {
namespace {
bool is_device(const std::string& s) {
  return !s.empty() && s.size() <= 4 && s.find_first_not_of("0123456789") == std::string::npos;
}
}  // namespace

std::string capture_name(const std::string& source) { return "camera " + source; }

std::vector<cv::Mat> grab_frames(const std::string& source, int count, int skip) {
  const std::string name = capture_name(source);
  if (count < 1 || count > kMaxCaptureFrames)
    throw InputError(fmt::format("{}: {} frames asked, expected 1 to {}", name, count, kMaxCaptureFrames));
  silence_opencv_log();  // backends print their failures; jig says it in one line
  const bool device = is_device(source);
  if (skip < 0) skip = device ? kDeviceWarmupFrames : 0;
  cvio::VideoCapture cap;
  try {
    if (device) {
      // Through V4L2, what a camera on Linux is (/dev/videoN). Left to choose, OpenCV
      // probes every backend it has for a missing device (GStreamer, FireWire through
      // libusb, ...): slower, and libusb's device list leaks (LeakSanitizer).
      cap.open(std::stoi(source), cv::CAP_V4L2);
    } else {
      // A URL (scheme://) goes to the backends as it is; a path must exist.
      if (source.find("://") == std::string::npos) {
        std::error_code ec;
        if (!std::filesystem::exists(source, ec))
          throw InputError(fmt::format("{}: cannot open (no such file; a device is given by its number, e.g. --camera 0)", name));
        if (std::filesystem::is_directory(source, ec)) throw InputError(fmt::format("{}: cannot open (a folder)", name));
      }
      // Files and URLs through FFmpeg, then OpenCV's own MJPEG reader, then GStreamer:
      // left to choose, OpenCV also tries its camera backends on a file it cannot read
      // (FireWire's through libusb, whose device list leaks).
      for (const int api : {cv::CAP_FFMPEG, cv::CAP_OPENCV_MJPEG, cv::CAP_GSTREAMER})
        if (cap.open(source, api)) break;
    }
  } catch (const cv::Exception& e) {
    throw InputError(fmt::format("{}: cannot open ({})", name, e.err));
  }
  if (!cap.isOpened()) {
    if (device)
      throw InputError(fmt::format("{}: cannot open (no device /dev/video{}{})", name, source,
                                   std::filesystem::exists("/dev/video" + source) ? ", or it is busy or not a camera"
                                                                                   : "?"));
    throw InputError(fmt::format("{}: cannot open (not a video OpenCV's backends read)", name));
  }
  std::vector<cv::Mat> frames;
  int read = 0;
  while (static_cast<int>(frames.size()) < count) {
    cv::Mat f;  // a new buffer per frame: read() reuses a Mat's memory
    bool ok = false;
    try {
      ok = cap.read(f);
    } catch (const cv::Exception& e) {
      throw InputError(fmt::format("{}: reading frame {} failed ({})", name, read, e.err));
    }
    if (!ok || f.empty())
      throw InputError(fmt::format("{}: the stream ended after {} frames ({} skipped + {} asked)", name, read, skip, count));
    ++read;
    if (read <= skip) continue;
    if (static_cast<std::int64_t>(f.cols) * f.rows > kMaxImagePixels)
      throw InputError(fmt::format("{}: frame of {}x{} pixels, more than {}", name, f.cols, f.rows, kMaxImagePixels));
    frames.push_back(to_bgr(f, name));
  }
  return frames;
}

}  // namespace jig::vision
