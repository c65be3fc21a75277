// `jig calib pick`: the click logic headless, and the HighGUI window under
// Xvfb with the demo's nine marks clicked by xdotool (skipped when those are
// absent); the CALIB and POINTS.json written are checked against the marks.
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <thread>

#include "jig/calib/calibration.hpp"
#include "jig/core/file_io.hpp"
#include "jig/vision/mark_picker.hpp"

using namespace jig;
namespace fs = std::filesystem;

namespace {
const fs::path kDemo = fs::path(JIG_DATASETS) / "demo";
}

TEST(MarkPicker, ClicksInOrderBecomePairs) {
  vision::MarkPicker p({{0, 0}, {100, 0}, {100, 50}, {0, 50}});
  EXPECT_EQ(p.prompt(), "click mark 1 of 4 (table 0, 0 mm)");
  EXPECT_EQ(p.click({-3, 5}, 640, 480), "(-3, 5) is outside the image");
  EXPECT_EQ(p.click({10, 400}, 640, 480), "");
  EXPECT_EQ(p.click({10.2, 400.1}, 640, 480), "(10, 400) is mark 1 already (u: undo)");
  EXPECT_EQ(p.click({600, 410}, 640, 480), "");
  EXPECT_EQ(p.prompt(), "click mark 3 of 4 (table 100, 50 mm)");
  p.undo();
  EXPECT_EQ(p.prompt(), "click mark 2 of 4 (table 100, 0 mm)");
  for (const Vec2d q : {Vec2d{600, 410}, Vec2d{590, 100}, Vec2d{20, 90}}) EXPECT_EQ(p.click(q, 640, 480), "");
  ASSERT_TRUE(p.done());
  EXPECT_EQ(p.prompt(), "");
  EXPECT_EQ(p.click({5, 5}, 640, 480), "all marks are clicked");
  const auto pairs = p.pairs();
  ASSERT_EQ(pairs.size(), 4u);
  EXPECT_EQ(pairs[2].pixel.x, 590);
  EXPECT_EQ(pairs[2].table.y, 50);
}

#ifdef JIG_EXE
TEST(CalibPick, HighGuiUnderXvfb) {
  if (!fs::exists(JIG_EXE)) GTEST_SKIP() << JIG_EXE << " not built";
  if (std::system("command -v Xvfb > /dev/null 2>&1 && command -v xdotool > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "Xvfb or xdotool not installed (apt-get install xvfb xdotool)";
  const fs::path tmp = fs::path(JIG_TEST_TMP) / "pick";
  fs::create_directories(tmp);
  // Xvfb on a free display, its number through -displayfd (as tests/vision/test_interactive.cpp).
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t xvfb = ::fork();
  if (xvfb == 0) {
    ::close(fds[0]);
    const std::string fd = std::to_string(fds[1]);
    ::execlp("Xvfb", "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", "1600x1000x24", "-nolisten", "tcp",
             static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(fds[1]);
  struct Stop {
    pid_t pid;
    ~Stop() {
      ::kill(pid, SIGTERM);
      ::waitpid(pid, nullptr, 0);
    }
  } stop_xvfb{xvfb};
  std::string number;
  char ch = 0;
  while (::read(fds[0], &ch, 1) == 1 && ch != '\n') number += ch;
  ::close(fds[0]);
  if (number.empty()) FAIL() << "Xvfb did not start (no display number on -displayfd)";
  const std::string env = fmt::format("DISPLAY=:{}", number);
  // The demo's marks: table points from points.json, clicked at their pixels (rounded: a click is a whole pixel).
  const auto truth = calib::read_point_pairs(kDemo / "points.json");
  std::string table;
  for (const auto& p : truth) table += fmt::format(" --table {:g},{:g}", p.table.x, p.table.y);
  fs::remove(tmp / "calib.json");
  fs::remove(tmp / "points.json");
  const std::string cmd = fmt::format("{} {} calib pick {} {} -o {} --points {} 2> {}", env, JIG_EXE,
                                      (kDemo / "image.jpg").string(), table, (tmp / "calib.json").string(),
                                      (tmp / "points.json").string(), (tmp / "stderr.txt").string());
  const pid_t app = ::fork();
  if (app == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::string clicks;
  for (const auto& p : truth)
    clicks += fmt::format(" mousemove --window %1 {} {} sleep 0.1 click --window %1 1 sleep 0.15",
                          static_cast<int>(std::lround(p.pixel.x)), static_cast<int>(std::lround(p.pixel.y)));
  const int xd = std::system(
      fmt::format("{} timeout 60 xdotool search --sync --name 'jig calib pick' sleep 0.5 {} > /dev/null 2>&1", env, clicks).c_str());
  int status = 0;
  for (int i = 0; i < 200 && ::waitpid(app, &status, WNOHANG) == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  if (::waitpid(app, &status, WNOHANG) == 0) {
    ::kill(app, SIGTERM);
    ::waitpid(app, &status, 0);
  }
  EXPECT_EQ(xd, 0);
  const std::string err = fs::exists(tmp / "stderr.txt") ? read_file(tmp / "stderr.txt") : "";
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << err;
  // POINTS.json: the clicked pixels (whole pixels) with the table points in order.
  const auto got = calib::read_point_pairs(tmp / "points.json");
  ASSERT_EQ(got.size(), truth.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].pixel.x, std::lround(truth[i].pixel.x)) << i;
    EXPECT_EQ(got[i].pixel.y, std::lround(truth[i].pixel.y)) << i;
    EXPECT_EQ(got[i].table.x, truth[i].table.x) << i;
  }
  // CALIB: maps the true (sub-pixel) marks within the rounding (0.5 px at 4.6 px/mm: 0.16 mm).
  const calib::Calibration c = calib::load(tmp / "calib.json");
  for (const auto& p : truth) EXPECT_LT((c.to_table(p.pixel) - p.table).norm(), 0.2);
  EXPECT_NE(err.find("homography from 9 pairs"), std::string::npos) << err;
}
#endif
