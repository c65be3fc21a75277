#pragma once
// OpenCV's image files, video capture and windows (opencv_imgcodecs, _videoio,
// _highgui) loaded on first use (target jig::opencv_io). Those three libraries
// pull ~240 shared libraries (GDAL, FFmpeg, GStreamer, Qt): a command that
// touches no image must not pay for them at start-up. Debian's OpenCV 4.6 offers
// no deferral of its own (imgcodecs has no plugin mechanism; its videoio and
// highgui backends are compiled in, not built as plugins), so each part here is
// a small plugin, libjig_opencv_<part>.so, dlopen'ed on the first call, looked
// for in EXE_DIR/../LIBDIR/jig (an installed jig), then in the build tree's
// lib/jig, then by the dynamic loader (RUNPATH, LD_LIBRARY_PATH).
// Each function does what the cv:: function of the same name does (same
// arguments, results and cv::Exception). A plugin that cannot be found or
// loaded throws jig::InputError naming it (one line: exit 2 in `jig`).
// The enums (cv::IMREAD_*, cv::CAP_*, cv::WINDOW_*, cv::EVENT_*) come from
// OpenCV's headers, included here; calling cv::imread & co. directly fails to
// link unless the target links those libraries itself.
#include <opencv2/core.hpp>
#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

namespace jig::cvio {

cv::Mat imread(const std::string& path, int flags = cv::IMREAD_COLOR);
bool imwrite(const std::string& path, cv::InputArray image, const std::vector<int>& params = {});
cv::Mat imdecode(cv::InputArray bytes, int flags);
bool imencode(const std::string& ext, cv::InputArray image, std::vector<unsigned char>& bytes,
              const std::vector<int>& params = {});

// cv::VideoCapture (only what jig uses). Not copyable.
class VideoCapture {
 public:
  VideoCapture();  // loads the videoio plugin
  ~VideoCapture();
  VideoCapture(const VideoCapture&) = delete;
  VideoCapture& operator=(const VideoCapture&) = delete;
  bool open(int index, int api);
  bool open(const std::string& name, int api);
  bool isOpened() const;
  bool read(cv::OutputArray frame);

 private:
  void* capture_;
};

using MouseCallback = void (*)(int event, int x, int y, int flags, void* user);
void namedWindow(const std::string& name, int flags);
void setMouseCallback(const std::string& name, MouseCallback callback, void* user);
void imshow(const std::string& name, cv::InputArray image);
int waitKey(int delay_ms);
void destroyWindow(const std::string& name);

// Where the plugins are looked for, in order (the last entry is the bare file
// name given to the dynamic loader). For messages and tests.
std::vector<std::string> plugin_candidates(const std::string& part);

}  // namespace jig::cvio
