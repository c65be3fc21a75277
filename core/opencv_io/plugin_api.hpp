#pragma once
// The tables of functions the OpenCV plugins (plugin_<part>.cpp, built as
// lib/jig/libjig_opencv_<part>.so) hand to jig/core/opencv_io.hpp. Each plugin
// exports one C function, jig_opencv_<part>_api(), returning its table; the
// facade checks `abi` against kPluginAbi before using it (a plugin from another
// jig build is refused, not called). Both sides are built by the same compiler
// and link the same libopencv_core, so C++ types and cv::Exception cross freely.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace jig::cvio::plugin {

// Bumped whenever a table below changes.
inline constexpr int kPluginAbi = 1;

struct Imgcodecs {  // opencv_imgcodecs
  int abi;
  cv::Mat (*imread)(const std::string& path, int flags);
  bool (*imwrite)(const std::string& path, cv::InputArray image, const std::vector<int>& params);
  cv::Mat (*imdecode)(cv::InputArray bytes, int flags);
  bool (*imencode)(const std::string& ext, cv::InputArray image, std::vector<unsigned char>& bytes,
                   const std::vector<int>& params);
};

struct Videoio {  // opencv_videoio: a cv::VideoCapture behind an opaque handle
  int abi;
  void* (*create)();
  void (*destroy)(void* capture);
  bool (*open_index)(void* capture, int index, int api);
  bool (*open_name)(void* capture, const std::string& name, int api);
  bool (*is_opened)(const void* capture);
  bool (*read)(void* capture, cv::OutputArray frame);
};

using MouseCallback = void (*)(int event, int x, int y, int flags, void* user);

struct Highgui {  // opencv_highgui
  int abi;
  void (*named_window)(const std::string& name, int flags);
  void (*set_mouse_callback)(const std::string& name, MouseCallback callback, void* user);
  void (*imshow)(const std::string& name, cv::InputArray image);
  int (*wait_key)(int delay_ms);
  void (*destroy_window)(const std::string& name);
};

}  // namespace jig::cvio::plugin
