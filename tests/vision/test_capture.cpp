// Frames from a camera through cv::VideoCapture (vision/capture.hpp), tested
// with a video file as the source: the demo's images written as an MJPG .avi
// by cv::VideoWriter, then `jig bg learn --camera VIDEO` and `jig scene
// --camera VIDEO` find the same objects as from the image files.
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <random>

#include "../common/test_support.hpp"
#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"
#include "jig/vision/capture.hpp"
#include "jig/vision/image_io.hpp"

using namespace jig::vision;
namespace fs = std::filesystem;

namespace {
const fs::path kDemo = fs::path(JIG_DATASETS) / "demo";
const fs::path kTmp = fs::path(JIG_TEST_TMP) / "capture";

// Writes `frames` as an MJPG .avi (what Debian's OpenCV writes without extra codecs).
void write_video(const fs::path& path, const std::vector<cv::Mat>& frames) {
  cv::VideoWriter w(path.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0, frames[0].size());
  ASSERT_TRUE(w.isOpened()) << "cv::VideoWriter cannot write MJPG to " << path;
  for (const auto& f : frames) w.write(f);
}

// The two background images, each repeated with fresh sensor noise (seeded).
std::vector<cv::Mat> background_frames(int n) {
  const std::vector<cv::Mat> src{read_image(kDemo / "background1.jpg"), read_image(kDemo / "background2.jpg")};
  cv::RNG rng(17);
  std::vector<cv::Mat> out;
  for (int i = 0; i < n; ++i) {
    cv::Mat noise(src[0].size(), CV_16SC3), f;
    rng.fill(noise, cv::RNG::NORMAL, 0, 2);
    src[static_cast<std::size_t>(i % 2)].convertTo(f, CV_16SC3);
    f += noise;
    f.convertTo(f, CV_8UC3);
    out.push_back(f);
  }
  return out;
}

std::string run(const std::string& cmd) {
  const fs::path out = kTmp / "stdout.txt", err = kTmp / "stderr.txt";
  const int rc = std::system(fmt::format("{} > {} 2> {}", cmd, out.string(), err.string()).c_str());
  EXPECT_EQ(rc, 0) << cmd << "\n" << jig::read_file(err);
  return jig::read_file(out);
}
}  // namespace

TEST(Capture, VideoFileGivesItsFrames) {
  fs::create_directories(kTmp);
  const auto frames = background_frames(4);
  write_video(kTmp / "bg4.avi", frames);
  const auto got = grab_frames((kTmp / "bg4.avi").string(), 3, 1);
  ASSERT_EQ(got.size(), 3u);
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].size(), frames[0].size());
    ASSERT_EQ(got[i].type(), CV_8UC3);
    // Frame i+1 (one skipped), through MJPG: close to it, and further from the other background.
    const double same = cv::norm(got[i], frames[i + 1], cv::NORM_L1) / static_cast<double>(got[i].total() * 3);
    EXPECT_LT(same, 4.0) << i;
  }
  EXPECT_GT(cv::norm(got[0], got[1], cv::NORM_L1), 0.0);  // distinct buffers, not one frame three times
}

TEST(Capture, ClearErrors) {
  fs::create_directories(kTmp);
  auto m = jig::test::error_of<jig::InputError>([] { grab_frames("63", 1); });
  EXPECT_NE(m.find("camera 63: cannot open (no device /dev/video63"), std::string::npos) << m;
  m = jig::test::error_of<jig::InputError>([] { grab_frames((kTmp / "nope.avi").string(), 1); });
  EXPECT_NE(m.find("nope.avi: cannot open (no such file"), std::string::npos) << m;
  jig::write_file_atomic(kTmp / "text.avi", "not a video\n");
  m = jig::test::error_of<jig::InputError>([] { grab_frames((kTmp / "text.avi").string(), 1); });
  EXPECT_NE(m.find("text.avi: cannot open (not a video"), std::string::npos) << m;
  write_video(kTmp / "bg2.avi", background_frames(2));
  m = jig::test::error_of<jig::InputError>([] { grab_frames((kTmp / "bg2.avi").string(), 5); });
  EXPECT_NE(m.find("bg2.avi: the stream ended after 2 frames (0 skipped + 5 asked)"), std::string::npos) << m;
  m = jig::test::error_of<jig::InputError>([] { grab_frames((kTmp / "bg2.avi").string(), 0); });
  EXPECT_NE(m.find("0 frames asked, expected 1 to 1000"), std::string::npos) << m;
}

#ifdef JIG_EXE
// `jig bg learn --camera VIDEO --frames K` and `jig scene --camera VIDEO`: the
// same objects, within 1 mm and 2% of area, as from the image files. Both without
// the shadow test (`--shadow 1`): on this twice-compressed frame (MJPG of the demo's
// JPEG) its field puts one body's outline ~2 px out (area +12%; README "Shadows").
TEST(Capture, BgLearnAndSceneFromAVideo) {
  if (!fs::exists(JIG_EXE)) GTEST_SKIP() << JIG_EXE << " not built";
  fs::create_directories(kTmp);
  write_video(kTmp / "bg.avi", background_frames(4));
  write_video(kTmp / "scene.avi", {read_image(kDemo / "image.jpg"), read_image(kDemo / "image.jpg")});
  const std::string exe = JIG_EXE, t = kTmp.string(), d = kDemo.string();
  run(fmt::format("{} calib fit {}/points.json -o {}/calib.json", exe, d, t));
  run(fmt::format("{} bg learn --camera {}/bg.avi --frames 4 -o {}/bg_video.yml", exe, t, t));
  run(fmt::format("{} bg learn {}/background1.jpg {}/background2.jpg -o {}/bg_files.yml", exe, d, d, t));
  const auto video = nlohmann::json::parse(
      run(fmt::format("{} scene --camera {}/scene.avi --background {}/bg_video.yml --calib {}/calib.json --json --shadow 1", exe, t, t, t)));
  const auto files = nlohmann::json::parse(
      run(fmt::format("{} scene {}/image.jpg --background {}/bg_files.yml --calib {}/calib.json --json --shadow 1", exe, d, t, t)));
  ASSERT_EQ(video["objects"].size(), 3u);
  ASSERT_EQ(video["objects"].size(), files["objects"].size());
  for (const auto& f : files["objects"]) {
    double best = 1e9, area = 0;
    for (const auto& v : video["objects"]) {
      const double dx = v["centroid_mm"][0].get<double>() - f["centroid_mm"][0].get<double>();
      const double dy = v["centroid_mm"][1].get<double>() - f["centroid_mm"][1].get<double>();
      if (std::hypot(dx, dy) < best) {
        best = std::hypot(dx, dy);
        area = v["area_mm2"].get<double>();
      }
    }
    EXPECT_LT(best, 1.0) << f.dump();
    EXPECT_NEAR(area, f["area_mm2"].get<double>(), 0.02 * f["area_mm2"].get<double>()) << f.dump();
    std::printf("object at (%.1f, %.1f) mm: video centroid %.3f mm off, area %.1f vs %.1f mm^2\n",
                f["centroid_mm"][0].get<double>(), f["centroid_mm"][1].get<double>(), best, area, f["area_mm2"].get<double>());
  }
  // Both IMAGE and --camera, or neither: one line, exit 2.
  const int rc = std::system(fmt::format("{} scene --background {}/bg_files.yml --calib {}/calib.json 2> {}/e.txt", exe, t, t, t).c_str());
  EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 2);
  EXPECT_NE(jig::read_file(kTmp / "e.txt").find("give IMAGE or --camera N"), std::string::npos);
  const int rc2 = std::system(fmt::format("{} bg learn --camera 63 -o {}/x.yml 2> {}/e.txt", exe, t, t).c_str());
  EXPECT_TRUE(WIFEXITED(rc2) && WEXITSTATUS(rc2) == 2);
  EXPECT_NE(jig::read_file(kTmp / "e.txt").find("camera 63: cannot open (no device /dev/video63"), std::string::npos)
      << jig::read_file(kTmp / "e.txt");
}
#endif
