// lib/jig/libjig_opencv_highgui.so: opencv_highgui (windows, mouse, keys) for jig/core/opencv_io.hpp.
#include <opencv2/highgui.hpp>

#include "plugin_api.hpp"

namespace {
using namespace jig::cvio::plugin;
const Highgui kTable{
    kPluginAbi,
    [](const std::string& name, int flags) { cv::namedWindow(name, flags); },
    [](const std::string& name, MouseCallback callback, void* user) { cv::setMouseCallback(name, callback, user); },
    [](const std::string& name, cv::InputArray image) { cv::imshow(name, image); },
    [](int delay_ms) { return cv::waitKey(delay_ms); },
    [](const std::string& name) { cv::destroyWindow(name); },
};
}  // namespace

extern "C" __attribute__((visibility("default"))) const Highgui* jig_opencv_highgui_api() { return &kTable; }
