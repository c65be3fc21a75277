// Interactive goal choice: the click logic headless, and the HighGUI window
// under Xvfb with clicks sent by xdotool (skipped when those are absent).
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <thread>

#include "jig/core/file_io.hpp"
#include "jig/core/scene.hpp"
#include "jig/geometry/scene_io.hpp"
#include "jig/vision/image_io.hpp"
#include "jig/vision/interactive.hpp"

using namespace jig;
using namespace jig::vision;
namespace fs = std::filesystem;

namespace {
const fs::path kDemo = fs::path(JIG_DATASETS) / "demo";

struct DemoDetection {
  calib::Calibration cal;
  Detection det;
  DemoDetection() {
    const BackgroundModel m = BackgroundModel::learn({read_image(kDemo / "background1.jpg")}, {});
    cal = calib::Calibration::fit(calib::read_point_pairs(kDemo / "points.json"));
    det = detect(read_image(kDemo / "image.jpg"), m, &cal);
  }
};
}  // namespace

TEST(GoalPicker, ClicksBecomeTheGoal) {
  const DemoDetection d;
  const GoalSpec want = read_goal(kDemo / "goal.json");
  GoalPicker p(d.det, d.cal);
  EXPECT_NE(p.prompt().find("support"), std::string::npos);
  EXPECT_NE(p.click({3, 3}).find("not inside any object"), std::string::npos);
  EXPECT_EQ(p.click(*want.support), "");
  EXPECT_NE(p.click(*want.support).find("already the support"), std::string::npos);  // a must differ
  EXPECT_EQ(p.click(want.a), "");
  EXPECT_EQ(p.click(want.b), "");
  EXPECT_EQ(p.click(want.point_pairs[0][0]), "");
  EXPECT_EQ(p.click(want.point_pairs[0][1]), "");
  p.undo();
  EXPECT_EQ(p.click(want.point_pairs[0][1]), "");
  EXPECT_EQ(p.click(want.point_pairs[1][0]), "");
  EXPECT_FALSE(p.done());
  EXPECT_EQ(p.click(want.point_pairs[1][1]), "");
  ASSERT_TRUE(p.done());
  const GoalSpec g = p.goal();
  EXPECT_EQ(g.support->x, want.support->x);
  EXPECT_EQ(g.point_pairs[1][1].y, want.point_pairs[1][1].y);
  const Scene s = build_scene(d.det, d.cal, g, "clicks");
  EXPECT_EQ(s.objects.size(), 2u);
  // Round trip of the goal file.
  const GoalSpec r = parse_goal(goal_to_json(g), "goal");
  EXPECT_EQ(r.a.x, g.a.x);
  EXPECT_EQ(r.point_pairs[0][1].y, g.point_pairs[0][1].y);
}

TEST(GoalPicker, NoSupport) {
  const DemoDetection d;
  const GoalSpec want = read_goal(kDemo / "goal.json");
  GoalPicker p(d.det, d.cal);
  p.skip_support();
  EXPECT_NE(p.prompt().find("object a"), std::string::npos);
  for (const Vec2d q : {want.a, want.b, want.point_pairs[0][0], want.point_pairs[0][1], want.point_pairs[1][0],
                        want.point_pairs[1][1]})
    EXPECT_EQ(p.click(q), "");
  ASSERT_TRUE(p.done());
  EXPECT_FALSE(p.goal().support.has_value());
  const Scene s = build_scene(d.det, d.cal, p.goal(), "clicks");
  EXPECT_FALSE(s.support.has_value());
  EXPECT_EQ(s.fixed.size(), 1u);  // the bar stays, as an obstacle obj1
}

#ifdef JIG_EXE
TEST(Interactive, HighGuiUnderXvfb) {
  if (!fs::exists(JIG_EXE)) GTEST_SKIP() << JIG_EXE << " not built";
  if (std::system("command -v Xvfb > /dev/null 2>&1 && command -v xdotool > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "Xvfb or xdotool not installed (apt-get install xvfb xdotool)";
  const fs::path tmp = fs::path(JIG_TEST_TMP) / "interactive";
  fs::create_directories(tmp);
  // Xvfb picks a free display and writes its number to the pipe once it accepts
  // clients (-displayfd): no guessed number (other test runs on the machine) and no sleep.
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
  // Stops Xvfb however the test ends (an ASSERT returns early).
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
  const std::string disp = ":" + number;
  const std::string env = fmt::format("DISPLAY={}", disp);
  const std::string common = fmt::format("--background {} --calib {}", (tmp / "bg.yml").string(), (tmp / "calib.json").string());
  ASSERT_EQ(std::system(fmt::format("{} bg learn {} -o {} 2>/dev/null", JIG_EXE, (kDemo / "background1.jpg").string(),
                                    (tmp / "bg.yml").string()).c_str()), 0);
  ASSERT_EQ(std::system(fmt::format("{} calib fit {} -o {} 2>/dev/null", JIG_EXE, (kDemo / "points.json").string(),
                                    (tmp / "calib.json").string()).c_str()), 0);
  fs::remove(tmp / "scene.json");
  const std::string cmd = fmt::format("{} {} scene {} {} --interactive -o {} --goal-out {} 2> {}", env, JIG_EXE,
                                      (kDemo / "image.jpg").string(), common, (tmp / "scene.json").string(),
                                      (tmp / "goal.json").string(), (tmp / "stderr.txt").string());
  const pid_t app = ::fork();
  if (app == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const GoalSpec want = read_goal(kDemo / "goal.json");
  std::string clicks;
  for (const Vec2d q : {*want.support, want.a, want.b, want.point_pairs[0][0], want.point_pairs[0][1],
                        want.point_pairs[1][0], want.point_pairs[1][1]})
    clicks += fmt::format(" mousemove --window %1 {} {} sleep 0.1 click --window %1 1 sleep 0.15",
                          static_cast<int>(std::lround(q.x)), static_cast<int>(std::lround(q.y)));
  const int xd = std::system(fmt::format("{} timeout 60 xdotool search --sync --name 'jig scene' sleep 0.5 {} > /dev/null 2>&1", env, clicks).c_str());
  int status = 0;
  for (int i = 0; i < 200 && ::waitpid(app, &status, WNOHANG) == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  if (::waitpid(app, &status, WNOHANG) == 0) {
    ::kill(app, SIGTERM);
    ::waitpid(app, &status, 0);
  }
  EXPECT_EQ(xd, 0);
  const std::string err = fs::exists(tmp / "stderr.txt") ? read_file(tmp / "stderr.txt") : "";
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << err;
  const Scene s = read_scene(tmp / "scene.json");
  EXPECT_EQ(s.support.value_or(""), "support");
  EXPECT_EQ(s.objects.size(), 2u);
  const GoalSpec got = read_goal(tmp / "goal.json");
  EXPECT_NEAR(got.a.x, want.a.x, 1.0);
  EXPECT_NEAR(got.point_pairs[1][1].y, want.point_pairs[1][1].y, 1.0);
}
#endif
