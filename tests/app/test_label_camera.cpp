// `jig label --camera`: features measured on the outlines the vision chain
// extracts from rendered camera images, against the clean labels of the same seed.
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "jig/core/file_io.hpp"
#include "jig/core/scene.hpp"
#include "jig/grasp/labels.hpp"

namespace fs = std::filesystem;
namespace {

const fs::path kTmp = fs::path(JIG_TEST_TMP) / ("label_camera-" + std::to_string(::getpid()));

int run_jig(const std::string& args, std::string* err = nullptr) {
  fs::create_directories(kTmp);
  const fs::path e = kTmp / "stderr.txt";
  const int st = std::system(fmt::format("{} {} > /dev/null 2> {}", JIG_BINARY, args, e.string()).c_str());
  if (err) *err = jig::read_file(e);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

TEST(LabelCamera, MeasuredPointsLieNearTheCleanOnes) {
  const fs::path scene = fs::path(JIG_DATASETS) / "grasp" / "pen_cap.json";
  const fs::path clean = kTmp / "clean.csv", cam = kTmp / "camera.csv";
  ASSERT_EQ(run_jig(fmt::format("label {} --per-scene 60 -o {}", scene.string(), clean.string())), 0);
  ASSERT_EQ(run_jig(fmt::format("label {} --per-scene 60 --camera --smooth 1 -o {}", scene.string(), cam.string())), 0);
  const auto a = jig::grasp::read_labels(clean), b = jig::grasp::read_labels(cam);
  ASSERT_EQ(a.size(), b.size());
  double sum = 0, most = 0, turn = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].label, b[i].label);  // labels are the clean geometry's
    for (int c = 0; c < 3; ++c) {
      const double d = (a[i].grasp.p[c] - b[i].grasp.p[c]).norm();
      sum += d, most = std::max(most, d);
      turn = std::max(turn, 1 - a[i].grasp.n[c].dot(b[i].grasp.n[c]));
    }
  }
  const double mean = sum / (3.0 * static_cast<double>(a.size()));
  fmt::print("camera vs clean contacts: mean {:.3f} mm, max {:.3f} mm, max normal 1-cos {:.4f}\n", mean, most, turn);
  // Sub-pixel edges at about 4.6 px/mm: well under a pixel (0.22 mm) on average, but not exact.
  EXPECT_GT(mean, 1e-3);
  EXPECT_LT(mean, 0.15);
  EXPECT_LT(most, 1.0);
  EXPECT_GT(turn, 0.0);

  std::string err;
  EXPECT_EQ(run_jig(fmt::format("label {} --camera --noise 0.3 -o {}", scene.string(), (kTmp / "x.csv").string()), &err), 2);
  EXPECT_NE(err.find("--camera and --noise are exclusive"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(kTmp / "x.csv"));
}

TEST(LabelCamera, AnObjectNotSeenAsOneSkipsTheSceneWithAWarning) {
  // Object a: two 20 mm squares joined by a 0.1 mm bridge (half a pixel): the
  // vision chain flags a merge and drops the non-simple outline, so the camera
  // sees no object; the scene is skipped with the reasons, and with no other
  // scene nothing is labelled (exit 2, no file).
  jig::Scene s;
  s.fixed.push_back(jig::Body{"wall", {{-500, -500}, {500, -500}, {500, -490}, {-500, -490}}});
  s.objects.push_back(jig::Body{"dumbbell",
                                {{0, 0}, {20, 0}, {20, 9.95}, {30, 9.95}, {30, 0}, {50, 0}, {50, 20}, {30, 20},
                                 {30, 10.05}, {20, 10.05}, {20, 20}, {0, 20}}});
  s.objects.push_back(jig::Body{"block", {{0, 0}, {20, 0}, {20, 10}, {0, 10}}});
  s.goal.a = "dumbbell";
  s.goal.b = "block";
  s.goal.relative = jig::Pose2d{0, -10, 0};
  s.goal.overlap = false;
  const fs::path scene = kTmp / "dumbbell.json";
  fs::create_directories(kTmp);
  jig::write_scene(scene, s);
  ASSERT_EQ(run_jig(fmt::format("label {} --per-scene 20 -o {}", scene.string(), (kTmp / "d.csv").string())), 0);
  std::string err;
  EXPECT_EQ(run_jig(fmt::format("label {} --per-scene 20 --camera -o {}", scene.string(), (kTmp / "dc.csv").string()), &err), 2);
  EXPECT_NE(err.find("warning: " + scene.string() + ": --camera: \"dumbbell\" seen as 0 objects (expected 1); "), std::string::npos) << err;
  EXPECT_NE(err.find("touching objects merged"), std::string::npos) << err;
  EXPECT_NE(err.find(": scene skipped"), std::string::npos) << err;
  EXPECT_NE(err.find("no grasp could be labelled"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(kTmp / "dc.csv"));
}

}  // namespace
