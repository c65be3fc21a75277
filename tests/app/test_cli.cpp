// The command line as users meet it (issue: "a command line like its peers"),
// from outside: the `jig` binary as a child process, on pipes and on a
// pseudo-terminal.
//   - an unknown command gets the nearest names; `jig help CMD` is CMD --help;
//   - --version names the commit (and "unknown" without git);
//   - `-` is stdin or stdout for every file argument;
//   - every --json is one JSON object (parsed here);
//   - progress is redrawn ("\r") only on a terminal, plain lines otherwise;
//     colour only on a terminal and never with NO_COLOR;
//   - the bash completion script loads in bash and completes;
//   - the man page renders with nroff;
//   - `jig convert` reads WKT, GeoJSON and CGAL .dat; `plan --geojson`.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "subprocess.hpp"

namespace fs = std::filesystem;
using jig::test::run_process;
using jig::test::RunOptions;
using jig::test::RunResult;

extern char** environ;

namespace {
const std::string kJig = JIG_BINARY;
const fs::path kDemo = fs::path(JIG_DATASETS) / "demo";
const fs::path kGrasp = fs::path(JIG_DATASETS) / "grasp";
// Per child process, then SIGKILL: a generous cap (a sanitized build on a loaded
// machine is 3-5x slower; a normal run of any of these takes a second or two).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr double kChildTimeoutS = 600;
#else
constexpr double kChildTimeoutS = 120;
#endif
const RunOptions kLong = [] {
  RunOptions o;
  o.timeout_s = kChildTimeoutS;
  return o;
}();

std::string describe(const RunResult& r) {
  return "exit " + std::to_string(r.exit_code) + " signal " + std::to_string(r.signal) + "\nstderr:\n" + r.err;
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
void spit(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

// A folder of this process for the test's files (ctest runs cases in parallel processes).
const fs::path& tmp() {
  static const fs::path dir = [] {
    fs::path d = fs::path(JIG_TEST_TMP) / ("cli_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }();
  return dir;
}
struct Cleanup {
  ~Cleanup() {
    std::error_code ec;
    fs::remove_all(fs::path(JIG_TEST_TMP) / ("cli_" + std::to_string(::getpid())), ec);
  }
} cleanup;

RunResult jig(std::vector<std::string> args, const RunOptions& o = {}) {
  args.insert(args.begin(), kJig);
  RunOptions oo = o;
  if (oo.cwd.empty()) oo.cwd = tmp().string();
  if (o.timeout_s == RunOptions{}.timeout_s) oo.timeout_s = kChildTimeoutS;
  return run_process(args, oo);
}

// A plan of the demo scene, made once.
const fs::path& demo_plan() {
  static const fs::path p = [] {
    const fs::path out = tmp() / "demo_plan.json";
    const RunResult r = jig({"plan", (kDemo / "scene.json").string(), "-o", out.string()});
    EXPECT_EQ(r.exit_code, 0) << describe(r);
    return out;
  }();
  return p;
}

// argv[0] with stderr on a new pseudo-terminal (stdout to a pipe, stdin
// /dev/null), with `env` added to (or, value empty, removed from) the
// environment. Returns what the terminal received (stderr) and stdout.
struct PtyRun {
  int exit_code = -1;
  std::string tty, out;
};
PtyRun run_on_pty(const std::vector<std::string>& argv, const std::map<std::string, std::string>& env = {}) {
  PtyRun r;
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0) return r;
  const std::string slave = ::ptsname(master);
  int out_pipe[2];
  if (::pipe(out_pipe) != 0) return r;
  std::vector<std::string> envs;
  for (char** e = environ; *e; ++e) {
    const std::string kv = *e;
    if (!env.count(kv.substr(0, kv.find('=')))) envs.push_back(kv);
  }
  for (const auto& [k, v] : env)
    if (!v.empty()) envs.push_back(k + "=" + v);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setsid();
    const int s = ::open(slave.c_str(), O_RDWR);
    const int in = ::open("/dev/null", O_RDONLY);
    if (s < 0 || in < 0) ::_exit(125);
    ::dup2(in, 0);
    ::dup2(out_pipe[1], 1);
    ::dup2(s, 2);
    ::close(master), ::close(out_pipe[0]), ::close(out_pipe[1]);
    if (::chdir(tmp().c_str()) != 0) ::_exit(126);
    std::vector<char*> args, ev;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    for (const auto& e : envs) ev.push_back(const_cast<char*>(e.c_str()));
    ev.push_back(nullptr);
    ::execve(args[0], args.data(), ev.data());
    ::_exit(127);
  }
  ::close(out_pipe[1]);
  // Read both until the child is gone (EIO on the master once the slave closes).
  pollfd fds[2] = {{master, POLLIN, 0}, {out_pipe[0], POLLIN, 0}};
  bool open_tty = true, open_out = true;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(kChildTimeoutS);
  while ((open_tty || open_out) && std::chrono::steady_clock::now() < end) {
    fds[0].fd = open_tty ? master : -1;
    fds[1].fd = open_out ? out_pipe[0] : -1;
    if (::poll(fds, 2, 1000) < 0 && errno != EINTR) break;
    char buf[4096];
    for (int k = 0; k < 2; ++k) {
      if (fds[k].fd < 0 || !(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = ::read(fds[k].fd, buf, sizeof buf);
      if (n <= 0) (k == 0 ? open_tty : open_out) = false;
      else (k == 0 ? r.tty : r.out).append(buf, static_cast<std::size_t>(n));
    }
  }
  if (open_tty || open_out) ::kill(pid, SIGKILL);  // over the cap: fail, never hang
  ::close(master), ::close(out_pipe[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  return r;
}

// ---------------------------------------------------------------- commands

TEST(Cli, UnknownCommandNamesTheNearestOnes) {
  RunResult r = jig({"pln", "scene.json"});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_EQ(r.err.rfind("jig: unknown subcommand 'pln' for 'jig'; did you mean 'plan'", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  r = jig({"arm", "scna", "--port", "x"});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("unknown subcommand 'scna' for 'jig arm'; did you mean 'scan'?"), std::string::npos) << r.err;
  r = jig({"zzzzzz"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "jig: unknown subcommand 'zzzzzz' for 'jig' (see jig --help)\n");
  r = jig({});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("a command is required, one of: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" plan"), std::string::npos) << r.err;
}

TEST(Cli, HelpCommandIsTheHelpFlag) {
  const RunResult a = jig({"help", "plan"}), b = jig({"plan", "--help"});
  EXPECT_EQ(a.exit_code, 0) << describe(a);
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(a.out.find("Usage: jig plan [OPTIONS] SCENE"), std::string::npos) << a.out;
  const RunResult top = jig({"help"});
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_NE(top.out.find("Exit codes: 0 success"), std::string::npos) << top.out;  // the footer
  // A usage error names the command's own help.
  const RunResult bad = jig({"plan", (kDemo / "scene.json").string()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("(see jig plan --help)"), std::string::npos) << bad.err;
}

TEST(Cli, VersionNamesTheCommitOrUnknown) {
  const RunResult r = jig({"--version"});
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_TRUE(std::regex_match(r.out, std::regex(R"(jig \d+\.\d+\.\d+ \(commit ([0-9a-f]{12}(-dirty)?|unknown)\)\n)"))) << r.out;
  // The commit is git's own answer for the source tree (when it is a checkout).
  const RunResult git = run_process({"/usr/bin/git", "-C", JIG_SOURCE_DIR, "rev-parse", "--short=12", "HEAD"});
  if (git.exit_code == 0 && git.out.size() > 12) {
    EXPECT_NE(r.out.find("commit " + git.out.substr(0, 12)), std::string::npos) << r.out;
  }
  // From a tarball (no .git): "unknown". The same script the build runs, on a folder outside any checkout.
  const fs::path src = fs::temp_directory_path() / ("jig_no_git_" + std::to_string(::getpid()));
  fs::create_directories(src);
  const fs::path out = tmp() / "commit.cpp";
  const RunResult c = run_process({CMAKE_COMMAND, "-DSRC=" + src.string(), "-DOUT=" + out.string(), "-P",
                                   std::string(JIG_SOURCE_DIR) + "/cmake/JigVersion.cmake"});
  fs::remove_all(src);
  EXPECT_EQ(c.exit_code, 0) << describe(c);
  EXPECT_NE(slurp(out).find("kCommit = \"unknown\""), std::string::npos) << slurp(out);
}

TEST(Cli, QuietAndVerbose) {
  const std::string scene = (kDemo / "scene.json").string();
  const RunResult normal = jig({"plan", scene, "-o", (tmp() / "q.json").string()});
  const RunResult quiet = jig({"plan", scene, "-o", (tmp() / "q.json").string(), "-q"});
  const RunResult verbose = jig({"-v", "plan", scene, "-o", (tmp() / "q.json").string()});
  EXPECT_EQ(quiet.exit_code, 0) << describe(quiet);
  EXPECT_NE(normal.err.find("solved: 3 moves"), std::string::npos) << normal.err;
  EXPECT_EQ(quiet.err, "");
  EXPECT_NE(verbose.err.find("stats: "), std::string::npos) << verbose.err;
  EXPECT_EQ(normal.err.find("stats: "), std::string::npos) << normal.err;
}

// ------------------------------------------------------------------ stdio

bool is_png(const std::string& s) { return s.rfind("\x89PNG\r\n\x1a\n", 0) == 0; }
bool is_json(const std::string& s) { return nlohmann::json::accept(s); }

// `-` for every file argument of the commands of `group` (planner, vision, arm):
// the command succeeds, its output on stdout is what it should be, and no file
// named `-` appears.
void check_dash(const std::string& group) {
  const std::string scene = (kDemo / "scene.json").string(), scene_text = slurp(kDemo / "scene.json");
  const std::string plan = demo_plan().string(), plan_text = slurp(demo_plan());
  // exec needs a plan the arm can execute: the demo scene's, planned with --arm.
  const std::string arm_plan = (tmp() / "arm_plan.json").string();
  if (group == "arm") {
    const RunResult p = jig({"plan", scene, "--arm", (fs::path(JIG_DATASETS) / "arm" / "arm.json").string(), "-o", arm_plan});
    ASSERT_EQ(p.exit_code, 0) << describe(p);
  }
  const std::string arm_plan_text = group == "arm" ? slurp(arm_plan) : std::string();
  const fs::path bg = tmp() / "bg.yml", calib = tmp() / "calib.json";
  if (group == "vision") {
    ASSERT_EQ(jig({"bg", "learn", (kDemo / "background1.jpg").string(), "-o", bg.string()}).exit_code, 0);
    ASSERT_EQ(jig({"calib", "fit", (kDemo / "points.json").string(), "-o", calib.string()}).exit_code, 0);
  }
  const std::string img = (kDemo / "image.jpg").string(), goal = (kDemo / "goal.json").string();
  const std::string labels = (kGrasp / "labels_own.csv").string();
  const std::string o = (tmp() / "o.out").string();
  struct Case {
    std::string group, what;
    std::vector<std::string> args;
    std::string stdin_data;
    std::function<bool(const std::string&)> stdout_ok;  // null: stdout not the output
  };
  const auto csv = [](const std::string& s) { return s.find(',') != std::string::npos && s.find('\n') != std::string::npos; };
  const auto svg = [](const std::string& s) { return s.rfind("<svg", 0) == 0 && s.find("</svg>") != std::string::npos; };
  const auto yml = [](const std::string& s) { return s.rfind("%YAML", 0) == 0; };
  const std::vector<Case> cases = {
      {"planner", "plan SCENE -", {"plan", "-", "-o", o}, scene_text, nullptr},
      {"planner", "plan -o -", {"plan", scene, "-o", "-"}, "", is_json},
      {"planner", "plan --svg -", {"plan", scene, "-o", o, "--svg", "-"}, "", svg},
      {"planner", "plan --png -", {"plan", scene, "-o", o, "--png", "-"}, "", is_png},
      {"planner", "plan --geojson -", {"plan", scene, "-o", o, "--geojson", "-"}, "", is_json},
      {"planner", "check SCENE -", {"check", "-", plan}, scene_text, nullptr},
      {"planner", "check PLAN -", {"check", scene, "-"}, plan_text, nullptr},
      {"planner", "grasps -", {"grasps", "-", "--json"}, scene_text, is_json},
      {"planner", "label SCENE -", {"label", "-", "-o", o, "--per-scene", "4"}, scene_text, nullptr},
      {"planner", "label -o -", {"label", scene, "-o", "-", "--per-scene", "4"}, "", csv},
      {"planner", "train LABELS -", {"train", "-", "-o", o, "--folds", "2"}, slurp(labels), nullptr},
      {"planner", "train -o -", {"train", labels, "-o", "-", "--folds", "2"}, "", [](const std::string& s) { return s.find("jig-svm") != std::string::npos; }},
      {"vision", "bg learn IMAGE -", {"bg", "learn", "-", "-o", o}, slurp(kDemo / "background1.jpg"), nullptr},
      {"vision", "bg learn -o -", {"bg", "learn", (kDemo / "background1.jpg").string(), "-o", "-"}, "", yml},
      {"vision", "calib fit -", {"calib", "fit", "-", "-o", o}, slurp(kDemo / "points.json"), nullptr},
      {"vision", "calib fit -o -", {"calib", "fit", (kDemo / "points.json").string(), "-o", "-"}, "", is_json},
      {"vision", "calib map -", {"calib", "map", "-", "100", "100"}, slurp(calib), [](const std::string& s) { return !s.empty(); }},
      {"vision", "scene IMAGE -", {"scene", "-", "--background", bg.string(), "--calib", calib.string(), "--goal", goal, "-o", o}, slurp(kDemo / "image.jpg"), nullptr},
      {"vision", "scene --calib -", {"scene", img, "--background", bg.string(), "--calib", "-", "--goal", goal, "-o", o}, slurp(calib), nullptr},
      {"vision", "scene --goal -", {"scene", img, "--background", bg.string(), "--calib", calib.string(), "--goal", "-", "-o", o}, slurp(goal), nullptr},
      {"vision", "scene -o -", {"scene", img, "--background", bg.string(), "--calib", calib.string(), "--goal", goal, "-o", "-"}, "", is_json},
      {"vision", "scene --overlay -", {"scene", img, "--background", bg.string(), "--calib", calib.string(), "--overlay", "-"}, "", is_png},
      {"arm", "exec PLAN -", {"exec", "-", "--dry-run"}, arm_plan_text, [](const std::string& s) { return !s.empty(); }},
      {"arm", "exec --arm -", {"exec", arm_plan, "--dry-run", "--arm", "-"}, slurp(fs::path(JIG_DATASETS) / "arm" / "arm.json"), [](const std::string& s) { return !s.empty(); }},
      {"arm", "exec --svg -", {"exec", arm_plan, "--dry-run", "--json", "--svg", "/dev/null", "--scene", "-"}, scene_text, is_json},
      {"arm", "exec --svg - (picture)", {"exec", arm_plan, "--dry-run", "--svg", "-", "--scene", scene}, "", [&](const std::string& s) { return s.find("<svg") != std::string::npos; }},
      {"planner", "convert FILE -", {"convert", "-", "--format", "wkt"}, "POLYGON((0 0, 10 0, 10 10, 0 0))\n", nullptr},
      {"planner", "convert -o -", {"convert", "-", "--format", "wkt", "--ids", "w,a,b", "--support", "w", "--goal", "a,b", "--relative", "0,0,0", "-o", "-"},
       "POLYGON((0 0, 100 0, 100 10, 0 10, 0 0))\nPOLYGON((0 20, 10 20, 10 30, 0 20))\nPOLYGON((50 20, 60 20, 60 30, 50 20))\n", is_json},
      {"planner", "man -o -", {"man", "-o", "-"}, "", [](const std::string& s) { return s.rfind(".TH JIG 1", 0) == 0; }},
  };
  std::size_t ran = 0;
  for (const Case& c : cases) {
    if (c.group != group) continue;
    ++ran;
    RunOptions ro;
    ro.stdin_data = c.stdin_data;
    const RunResult r = jig(c.args, ro);
    EXPECT_EQ(r.exit_code, 0) << c.what << ": " << describe(r);
    if (c.stdout_ok) {
      EXPECT_TRUE(c.stdout_ok(r.out)) << c.what << ": stdout " << r.out.substr(0, 200);
    }
    EXPECT_FALSE(fs::exists(tmp() / "-")) << c.what << ": wrote a file named -";
    fs::remove(tmp() / "-");
  }
  EXPECT_GT(ran, 3u);
}

TEST(Cli, DashIsStdinOrStdoutForThePlannersFiles) { check_dash("planner"); }
TEST(Cli, DashIsStdinOrStdoutForTheVisionFiles) { check_dash("vision"); }
TEST(Cli, DashIsStdinOrStdoutForExecsFiles) { check_dash("arm"); }

// ------------------------------------------------------------------- json

TEST(Cli, EveryJsonOutputIsOneJsonObject) {
  const std::string scene = (kDemo / "scene.json").string(), plan = demo_plan().string();
  const fs::path bg = tmp() / "bg_j.yml", calib = tmp() / "calib_j.json";
  ASSERT_EQ(jig({"calib", "fit", (kDemo / "points.json").string(), "-o", calib.string()}).exit_code, 0);
  const fs::path bench = tmp() / "bench_j";
  fs::create_directories(bench);
  fs::copy_file(fs::path(JIG_DATASETS) / "regression" / "0007-sheath-straight-post.json", bench / "a.json");
  // Each command with --json, and the keys the spec names for it.
  const std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>> cases = {
      {{"plan", scene, "-o", (tmp() / "pj.json").string(), "--json"}, {"status", "moves", "time_ms", "candidates", "backtracks"}},
      {{"check", scene, plan, "--json"}, {}},
      {{"grasps", scene, "--json"}, {"candidates", "closed", "time_ms"}},
      {{"label", scene, "-o", (tmp() / "l.csv").string(), "--per-scene", "4", "--json"}, {"labels", "good", "bad"}},
      {{"train", (kGrasp / "labels_own.csv").string(), "-o", (tmp() / "m.svm").string(), "--folds", "2", "--json"},
       {"folds", "accuracy", "precision", "recall"}},
      {{"bench", bench.string(), "--json"}, {"summary", "instances"}},
      {{"bg", "learn", (kDemo / "background1.jpg").string(), "-o", bg.string(), "--json"}, {"pixels"}},
      {{"calib", "fit", (kDemo / "points.json").string(), "-o", (tmp() / "c2.json").string(), "--json"}, {}},
      {{"exec", (fs::path(JIG_DATASETS) / "arm" / "plan-demo.json").string(), "--dry-run", "--json"}, {"status", "packets"}},
      {{"convert", (tmp() / "p.wkt").string(), "--json"}, {"polygons"}},
  };
  spit(tmp() / "p.wkt", "POLYGON((0 0, 10 0, 10 10, 0 0))\n");
  for (const auto& [args, keys] : cases) {
    const RunResult r = jig(args);
    EXPECT_EQ(r.exit_code, 0) << args[0] << ": " << describe(r);
    nlohmann::json j;
    ASSERT_NO_THROW(j = nlohmann::json::parse(r.out)) << args[0] << ": stdout is not one JSON value:\n" << r.out.substr(0, 300);
    EXPECT_TRUE(j.is_object()) << args[0];
    for (const auto& k : keys) EXPECT_TRUE(j.contains(k)) << args[0] << ": no \"" << k << "\" in " << r.out.substr(0, 300);
  }
  // scene --json after the calibration and the model.
  const RunResult s = jig({"scene", (kDemo / "image.jpg").string(), "--background", bg.string(), "--calib", calib.string(), "--json"});
  EXPECT_EQ(s.exit_code, 0) << describe(s);
  EXPECT_TRUE(nlohmann::json::parse(s.out).contains("objects")) << s.out;
  // An infeasible plan's --json carries its reason.
  // An infeasible plan's --json carries its reason (a time limit already past at the start).
  const RunResult inf = jig({"plan", scene, "-o", (tmp() / "inf.json").string(), "--json", "--time-limit", "0.001"});
  EXPECT_EQ(inf.exit_code, 1) << describe(inf);
  EXPECT_EQ(nlohmann::json::parse(inf.out).value("reason", ""), "time limit") << inf.out;
  // -o - and --json would be two objects on stdout: refused.
  const RunResult both = jig({"plan", scene, "-o", "-", "--json"});
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_EQ(both.err, "jig: -o - and --json both write stdout: give -o a file\n");
}

// --------------------------------------------------------------- terminal

TEST(Cli, ProgressIsRedrawnOnlyOnATerminal) {
  const std::string scene = (kDemo / "scene.json").string();
  const std::vector<std::string> label = {kJig, "label", scene, scene, scene, "-o", (tmp() / "pl.csv").string(), "--per-scene", "4"};
  const PtyRun tty = run_on_pty(label);
  EXPECT_EQ(tty.exit_code, 0) << tty.tty;
  EXPECT_NE(tty.tty.find("\r\x1b[K[##########--------------------] 1/3 scenes labelled"), std::string::npos) << tty.tty;
  EXPECT_NE(tty.tty.find("3/3 scenes labelled"), std::string::npos) << tty.tty;
  // Off a terminal: plain lines, every one (JIG_PROGRESS_INTERVAL=0; by default
  // they are 2 s apart, and a quick run writes none).
  ::setenv("JIG_PROGRESS_INTERVAL", "0", 1);
  const RunResult pipe = run_process(label, kLong);
  EXPECT_EQ(pipe.exit_code, 0) << describe(pipe);
  EXPECT_EQ(pipe.err.find('\r'), std::string::npos) << pipe.err;
  EXPECT_NE(pipe.err.find("1/3 scenes labelled ("), std::string::npos) << pipe.err;
  EXPECT_NE(pipe.err.find("3/3 scenes labelled ("), std::string::npos) << pipe.err;
  // train's folds the same way.
  const std::vector<std::string> train = {kJig, "train", (kGrasp / "labels_own.csv").string(), "-o", (tmp() / "pt.svm").string(), "--folds", "3"};
  const PtyRun ttt = run_on_pty(train);
  EXPECT_NE(ttt.tty.find("\r\x1b[K["), std::string::npos) << ttt.tty;
  const RunResult tp = run_process(train, kLong);
  EXPECT_EQ(tp.err.find('\r'), std::string::npos) << tp.err;
  EXPECT_NE(tp.err.find("3/3 folds ("), std::string::npos) << tp.err;
  ::setenv("JIG_PROGRESS_INTERVAL", "1000", 1);  // as a quick run: none
  const RunResult quick = run_process(label, kLong);
  ::unsetenv("JIG_PROGRESS_INTERVAL");
  EXPECT_EQ(quick.err.find("scenes labelled ("), std::string::npos) << "a quick run off a terminal: " << quick.err;
  // -q: no progress at all, on a terminal too.
  std::vector<std::string> quiet = label;
  quiet.push_back("-q");
  EXPECT_EQ(run_on_pty(quiet).tty, "");
}

TEST(Cli, ColourOnlyOnATerminalAndNeverWithNoColor) {
  const std::vector<std::string> plan = {kJig, "plan", (kDemo / "scene.json").string(), "-o", (tmp() / "c.json").string()};
  const PtyRun colour = run_on_pty(plan, {{"NO_COLOR", ""}, {"TERM", "xterm"}});
  EXPECT_NE(colour.tty.find("\x1b[32msolved\x1b[0m: 3 moves"), std::string::npos) << colour.tty;
  const PtyRun plain = run_on_pty(plan, {{"NO_COLOR", "1"}, {"TERM", "xterm"}});
  EXPECT_EQ(plain.tty.find("\x1b[3"), std::string::npos) << plain.tty;
  EXPECT_NE(plain.tty.find("solved: 3 moves"), std::string::npos) << plain.tty;
  const RunResult pipe = run_process(plan, kLong);
  EXPECT_EQ(pipe.err.find('\x1b'), std::string::npos) << pipe.err;
}

// ------------------------------------------------------- completion, man

TEST(Cli, BashCompletionLoadsAndCompletes) {
  const auto complete = [](const std::string& words, int cword) {
    const std::string script = "source <(\"" + kJig + "\" completion bash) || exit 9; complete -p jig || exit 8; COMP_WORDS=(" +
                               words + "); COMP_CWORD=" + std::to_string(cword) + "; _jig; echo \"${COMPREPLY[*]}\"";
    return run_process({"/bin/bash", "--norc", "--noprofile", "-c", script});
  };
  RunResult r = complete("jig pl ''", 1);
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_NE(r.out.find("-F _jig jig\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nplan\n"), std::string::npos) << r.out;
  r = complete("jig plan scene.json --sv", 3);
  EXPECT_NE(r.out.find("\n--svg\n"), std::string::npos) << r.out;
  r = complete("jig arm sc", 2);
  EXPECT_NE(r.out.find("\nscan\n"), std::string::npos) << r.out;
  r = complete("jig -", 1);
  EXPECT_NE(r.out.find("--version"), std::string::npos) << r.out;
  const RunResult zsh = jig({"completion", "zsh"});
  EXPECT_EQ(zsh.exit_code, 0);
  EXPECT_EQ(zsh.out.rfind("#compdef jig\n", 0), 0u) << zsh.out.substr(0, 100);
  EXPECT_EQ(jig({"completion", "fish"}).exit_code, 2);
}

TEST(Cli, ManPageRendersWithEveryCommand) {
  const RunResult r = jig({"man"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_EQ(r.out.rfind(".TH JIG 1", 0), 0u);
  for (const char* c : {"plan", "check", "grasps", "label", "train", "bench", "bg learn", "calib fit", "scene", "sim", "exec",
                        "arm scan", "convert", "completion"})
    EXPECT_NE(r.out.find(std::string(".SS jig ") + c + "\n"), std::string::npos) << c;
  spit(tmp() / "jig.1", r.out);
  // nroff's own reading: no complaint on stderr; the text with overstrikes (bold) removed.
  const RunResult n = run_process({"/bin/sh", "-c", "nroff -man '" + (tmp() / "jig.1").string() + "' | sed 's/.\x08//g'"});
  EXPECT_EQ(n.exit_code, 0) << n.err;
  EXPECT_EQ(n.err, "");
  EXPECT_NE(n.out.find("EXIT STATUS"), std::string::npos) << n.out.substr(0, 500);
  EXPECT_NE(n.out.find("   jig plan\n"), std::string::npos) << n.out.substr(0, 500);
}

// ---------------------------------------------------------------- convert

// The polygons of a scene file (as the test reads it), by id, as vertex sets.
std::map<std::string, std::set<std::pair<double, double>>> bodies_of(const std::string& scene_json) {
  const auto j = nlohmann::json::parse(scene_json);
  std::map<std::string, std::set<std::pair<double, double>>> out;
  for (const char* list : {"fixed", "objects"})
    for (const auto& b : j[list])
      for (const auto& v : b["polygon"]) out[b["id"]].insert({v[0].get<double>(), v[1].get<double>()});
  return out;
}

TEST(Convert, WktGeoJsonAndCgalDatGiveTheSameScene) {
  // A wall, a triangle and a square [mm], written in the three formats by hand.
  spit(tmp() / "s.wkt", "# three bodies\nPOLYGON ((0 0, 200 0, 200 10, 0 10, 0 0))\n\nMULTIPOLYGON (((20 40, 40 40, 30 60, 20 40)), ((100 40, 120 40, 120 60, 100 60, 100 40)))\n");
  spit(tmp() / "s.geojson", R"({"type": "FeatureCollection", "features": [
    {"type": "Feature", "id": "wall", "properties": {"role": "support"}, "geometry": {"type": "Polygon", "coordinates": [[[0,0],[200,0],[200,10],[0,10],[0,0]]]}},
    {"type": "Feature", "properties": {"id": "tri"}, "geometry": {"type": "Polygon", "coordinates": [[[20,40],[40,40],[30,60],[20,40]]]}},
    {"type": "Feature", "properties": {"id": "sq"}, "geometry": {"type": "Polygon", "coordinates": [[[100,40],[120,40],[120,60],[100,60],[100,40]]]}}]})");
  // CGAL: a Polygon_2, a Polygon_with_holes_2 with 0 holes, a rational coordinate.
  spit(tmp() / "s.dat", "4\n0 0\n200 0\n200 10\n0 10\n3 20 40 40 40 30 60\n0\n4\n100 40\n120 40\n240/2 60\n100 60\n");
  const std::vector<std::string> goal = {"--goal", "tri,sq", "--relative", "10,0,0"};
  std::map<std::string, std::set<std::pair<double, double>>> first;
  for (const char* f : {"s.wkt", "s.geojson", "s.dat"}) {
    std::vector<std::string> args = {"convert", (tmp() / f).string(), "-o", "-"};
    if (std::string(f) != "s.geojson") args.insert(args.end(), {"--ids", "wall,tri,sq", "--support", "wall"});
    args.insert(args.end(), goal.begin(), goal.end());
    const RunResult r = jig(args);
    ASSERT_EQ(r.exit_code, 0) << f << ": " << describe(r);
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["support"], "wall") << f;
    EXPECT_EQ(j["fixed"].size(), 1u) << f;
    EXPECT_EQ(j["objects"].size(), 2u) << f;
    const auto b = bodies_of(r.out);
    EXPECT_EQ(b.at("tri"), (std::set<std::pair<double, double>>{{20, 40}, {40, 40}, {30, 60}})) << f;
    EXPECT_EQ(b.at("sq"), (std::set<std::pair<double, double>>{{100, 40}, {120, 40}, {120, 60}, {100, 60}})) << f;
    if (first.empty()) first = b;
    EXPECT_EQ(b, first) << f;
    // And the planner's commands read it.
    spit(tmp() / "conv_scene.json", r.out);
    const RunResult g = jig({"grasps", (tmp() / "conv_scene.json").string(), "--json"});
    EXPECT_EQ(g.exit_code, 0) << f << ": " << describe(g);
  }
}

TEST(Convert, BadPolygonsAreOneLineAndExit2) {
  // (Every reader's refusals are tested in-process: test_polygon_io.cpp.)
  spit(tmp() / "h.wkt", "POLYGON((0 0, 10 0, 10 10, 0 10, 0 0), (2 2, 4 2, 4 4, 2 2))\n");
  const RunResult h = jig({"convert", (tmp() / "h.wkt").string()});
  EXPECT_EQ(h.exit_code, 2) << describe(h);
  EXPECT_EQ(h.err, "jig: " + (tmp() / "h.wkt").string() + ":1: a polygon with 1 hole(s): jig bodies are one ring each\n");
  // A self-intersecting ring: the scene reader's exact check, through convert.
  spit(tmp() / "bow.wkt", "POLYGON((0 0, 10 10, 10 0, 0 10, 0 0))\nPOLYGON((20 0, 30 0, 30 10, 20 0))\nPOLYGON((40 0, 50 0, 50 10, 40 0))\n");
  const RunResult r = jig({"convert", (tmp() / "bow.wkt").string(), "--goal", "p2,p3", "--relative", "0,0,0", "-o", (tmp() / "bow.json").string()});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("p1"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp() / "bow.json"));
}

TEST(Plan, GeoJsonHasEveryBodyWhereThePlanLeavesIt) {
  const fs::path gj = tmp() / "final.geojson", pl = tmp() / "final_plan.json";
  const RunResult r = jig({"plan", (kDemo / "scene.json").string(), "-o", pl.string(), "--geojson", gj.string()});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const auto fc = nlohmann::json::parse(slurp(gj));
  const auto scene = nlohmann::json::parse(slurp(kDemo / "scene.json"));
  const auto plan = nlohmann::json::parse(slurp(pl));
  EXPECT_EQ(fc["type"], "FeatureCollection");
  std::map<std::string, nlohmann::json> features;
  for (const auto& f : fc["features"]) features[f["id"]] = f;
  EXPECT_EQ(features.size(), scene["fixed"].size() + scene["objects"].size());
  // The final pose applied here to the scene's polygon, against the feature's ring.
  for (const auto& b : scene["objects"]) {
    const std::string id = b["id"];
    ASSERT_TRUE(features.count(id)) << id;
    const auto& f = features[id];
    EXPECT_EQ(f["properties"]["role"], "object");
    const auto pose = plan["final"][id];
    const double tx = pose[0], ty = pose[1], th = pose[2];
    std::set<std::pair<long, long>> want, got;
    for (const auto& v : b["polygon"]) {
      const double x = v[0], y = v[1];
      want.insert({std::lround(1e6 * (std::cos(th) * x - std::sin(th) * y + tx)), std::lround(1e6 * (std::sin(th) * x + std::cos(th) * y + ty))});
    }
    const auto& ring = f["geometry"]["coordinates"][0];
    EXPECT_EQ(ring.front(), ring.back()) << id << ": ring not closed";
    for (const auto& v : ring) got.insert({std::lround(1e6 * v[0].get<double>()), std::lround(1e6 * v[1].get<double>())});
    EXPECT_EQ(got, want) << id;
  }
}

}  // namespace
