#pragma once
// Frames from a live camera or a video through cv::VideoCapture (`jig scene
// --camera N`, `jig bg learn --camera N --frames K`).
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace jig::vision {

inline constexpr int kMaxCaptureFrames = 1000;  // frames one command may grab
inline constexpr int kDeviceWarmupFrames = 5;   // frames a device's auto exposure gets before the first kept

// Opens `source`: decimal digits N are the camera device N (/dev/videoN on
// Linux), anything else a video file or URL OpenCV's backends read. Drops
// `skip` frames (-1: kDeviceWarmupFrames for a device, 0 for a file), then
// returns `count` frames as 8-bit BGR, each checked against kMaxImagePixels.
// Throws InputError naming the source: "camera 0: cannot open (no device
// /dev/video0?)", a missing file, a stream that ends after fewer frames, a
// count outside [1, kMaxCaptureFrames].
std::vector<cv::Mat> grab_frames(const std::string& source, int count, int skip = -1);

// "camera 0" or "camera clip.avi": how messages name the source.
std::string capture_name(const std::string& source);

}  // namespace jig::vision
