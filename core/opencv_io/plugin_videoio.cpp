// lib/jig/libjig_opencv_videoio.so: opencv_videoio (cv::VideoCapture) for jig/core/opencv_io.hpp.
#include <opencv2/videoio.hpp>

#include "plugin_api.hpp"

namespace {
using namespace jig::cvio::plugin;
cv::VideoCapture& cap(void* c) { return *static_cast<cv::VideoCapture*>(c); }
const Videoio kTable{
    kPluginAbi,
    []() -> void* { return new cv::VideoCapture(); },
    [](void* c) { delete static_cast<cv::VideoCapture*>(c); },
    [](void* c, int index, int api) { return cap(c).open(index, api); },
    [](void* c, const std::string& name, int api) { return cap(c).open(name, api); },
    [](const void* c) { return static_cast<const cv::VideoCapture*>(c)->isOpened(); },
    [](void* c, cv::OutputArray frame) { return cap(c).read(frame); },
};
}  // namespace

extern "C" __attribute__((visibility("default"))) const Videoio* jig_opencv_videoio_api() { return &kTable; }
