// lib/jig/libjig_opencv_imgcodecs.so: opencv_imgcodecs for jig/core/opencv_io.hpp.
#include <opencv2/imgcodecs.hpp>

#include "plugin_api.hpp"

namespace {
using namespace jig::cvio::plugin;
const Imgcodecs kTable{
    kPluginAbi,
    [](const std::string& path, int flags) { return cv::imread(path, flags); },
    [](const std::string& path, cv::InputArray image, const std::vector<int>& params) {
      return cv::imwrite(path, image, params);
    },
    [](cv::InputArray bytes, int flags) { return cv::imdecode(bytes, flags); },
    [](const std::string& ext, cv::InputArray image, std::vector<unsigned char>& bytes, const std::vector<int>& params) {
      return cv::imencode(ext, image, bytes, params);
    },
};
}  // namespace

extern "C" __attribute__((visibility("default"))) const Imgcodecs* jig_opencv_imgcodecs_api() { return &kTable; }
