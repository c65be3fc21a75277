// The bad-input corpus (issue 14 "Reliability"): the `jig` binary run on
// generated bad inputs, each case in a fresh folder (the child's working
// directory), against the contract of ../shared/spec/cli.md: the exit code
// (2 for bad input), one to three clear lines on stderr naming the file and the
// field or value, no raw library text, no signal, nothing left behind in the
// folder by a failing command (no new file, no temp file), bounded time
// (kTimeout, then killed) and memory (RLIMIT_AS in the child).
//
// Every input is made here from small valid files by a deterministic mutation
// (truncation, wrong type, missing field, extra nesting, 1e400 / NaN / -1e308,
// invalid UTF-8, duplicated keys, huge arrays); the valid files themselves come
// from datasets/ and from `jig` (bg learn, calib fit, train).
//
// kOwnedElsewhere: cases whose fix belongs to another change (core's scene and
// plan readers, file_io, main, plan/check/bench). They run and print
// "pending" with what was seen, without failing the test; the change that
// fixes them empties the set.
#include <fcntl.h>
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include "jig/core/opencv_io.hpp"
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#ifndef JIG_BINARY
#error "JIG_BINARY (the path of the jig executable) must be defined"
#endif

namespace {
namespace fs = std::filesystem;
using nlohmann::json;

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
constexpr auto kTimeout = std::chrono::seconds(kSanitized ? 90 : 20);  // per case, then SIGKILL
// The corpus counts the lines a bad input costs: plain progress lines (off a
// terminal, every 2 s of a long step) are not among them (progress: test_cli.cpp).
[[maybe_unused]] const bool kNoProgressLines = [] { return ::setenv("JIG_PROGRESS_INTERVAL", "3600", 1) == 0; }();
constexpr rlim_t kMemoryLimit = rlim_t{4} << 30;                      // RLIMIT_AS of the child [bytes]
constexpr int kWorkers = 3;                                           // cases run at once

// Cases owned by another change (see the header comment), expected to fail
// until it lands: none now (the core readers, plan and bench commands landed).
const std::set<std::string> kOwnedElsewhere = {};

// ---------------------------------------------------------------------------
// Cases

struct Case {
  std::string name;
  std::vector<std::string> args;                 // after `jig`; relative paths are in the case folder
  std::function<void(const fs::path&)> setup;    // writes the case's files (may be empty)
  std::set<int> exits{2};                        // accepted exit codes
  std::vector<std::string> must;                 // substrings stderr must contain
};

void write(const fs::path& p, const std::string& bytes) {
  std::ofstream f(p, std::ios::binary);
  f << bytes;
  if (!f) throw std::runtime_error("test setup: cannot write " + p.string());
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  if (!f) throw std::runtime_error("test setup: cannot read " + p.string());
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// `s` with the first `from` replaced by `to`; a setup bug (throws) when absent.
std::string rep(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  if (at == std::string::npos) throw std::runtime_error("test setup: \"" + from + "\" not found");
  return s.replace(at, from.size(), to);
}

// ---------------------------------------------------------------------------
// The valid base files, made once per process, on demand.

class Base {
 public:
  static Base& get() {
    static Base b;
    return b;
  }
  // Path of the valid base file `name` (made on first use).
  fs::path path(const std::string& name) {
    std::lock_guard lock(mutex_);
    return make(name);
  }
  std::string text(const std::string& name) { return slurp(path(name)); }
  bool known(const std::string& name) const { return kNames.count(name) != 0; }
  ~Base() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  inline static const std::set<std::string> kNames = {"scene.json", "plan.json", "arm.json",   "goal.json",
                                                       "points.json", "image.jpg", "bg.yml",    "calib.json",
                                                       "labels.csv", "model.json", "small.png", "small.jpg",
                                                       "touch.json"};

 private:
  Base() : dir_(fs::path(JIG_TEST_TMP) / fmt::format("bad_inputs_base_{}", ::getpid())) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  fs::path make(const std::string& name) {
    const fs::path p = dir_ / name;
    if (fs::exists(p)) return p;
    const fs::path data = JIG_DATASETS;
    if (name == "scene.json" || name == "goal.json" || name == "points.json") {
      fs::copy_file(data / "demo" / name, p);
    } else if (name == "plan.json") {
      fs::copy_file(data / "arm" / "plan-two-moves.json", p);
    } else if (name == "arm.json") {
      fs::copy_file(data / "arm" / "arm.json", p);
    } else if (name == "image.jpg") {
      fs::create_symlink(fs::absolute(data / "demo" / "image.jpg"), p);
    } else if (name == "bg.yml") {
      run_ok({"bg", "learn", (data / "demo" / "background1.jpg").string(), (data / "demo" / "background2.jpg").string(),
              "-o", p.string()});
    } else if (name == "calib.json") {
      run_ok({"calib", "fit", make("points.json").string(), "-o", p.string()});
    } else if (name == "labels.csv") {
      write(p, labels(60, 7));
    } else if (name == "model.json") {
      run_ok({"train", make("labels.csv").string(), "-o", p.string(), "--folds", "2"});
    } else if (name == "touch.json") {  // `jig calib arm`: 4 marks, fingertips in the base frame and as servo readings
      write(p, R"({"points": [{"table": [150, 20], "base": [100, 50]}, {"table": [60, 40], "base": [120, -40]},)"
               R"( {"table": [100, 90], "servo": [512, 600, 700, 450]}, {"table": [20, 110], "joints_deg": [-60, 20, 80, 80]}]})");
    } else if (name == "small.png" || name == "small.jpg") {
      std::vector<unsigned char> buf;
      jig::cvio::imencode(name == "small.png" ? ".png" : ".jpg", small_image(), buf);
      write(p, std::string(buf.begin(), buf.end()));
    } else {
      throw std::runtime_error("test setup: no base file " + name);
    }
    return p;
  }
  void run_ok(const std::vector<std::string>& args) {
    std::string cmd = std::string("'") + JIG_BINARY + "'";
    for (const auto& a : args) cmd += " '" + a + "'";
    cmd += " >/dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("test setup failed: " + cmd);
  }

 public:
  // `n` labelled grasps (spec section 8), seeded: random points, unit normals, labels alternating.
  static std::string labels(int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> pos(0, 40), ang(0, 6.283185307179586);
    std::string s = "p1x,p1y,n1x,n1y,p2x,p2y,n2x,n2y,p3x,p3y,n3x,n3y,label\n";
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) {
        const double a = ang(rng);
        s += fmt::format("{:.17g},{:.17g},{:.17g},{:.17g},", pos(rng), pos(rng), std::cos(a), std::sin(a));
      }
      s += i % 2 ? "-1\n" : "1\n";
    }
    return s;
  }
  // A 64x48 seeded noisy green image (a background).
  static cv::Mat small_image() {
    cv::Mat img(48, 64, CV_8UC3);
    cv::RNG rng(12345);
    rng.fill(img, cv::RNG::NORMAL, cv::Scalar(60, 140, 50), cv::Scalar(4, 4, 4));
    return img;
  }

 private:
  std::mutex mutex_;
  fs::path dir_;
};

// ---------------------------------------------------------------------------
// Running a case

struct Outcome {
  bool ran = false, timed_out = false, signalled = false;
  int exit = -1, signal = 0;
  double seconds = 0;
  std::string err;
  std::vector<std::string> left_behind;  // new files after a failing run
};

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, fs::directory_options::skip_permission_denied, ec);
       it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) break;
    out.insert(fs::relative(it->path(), dir, ec).string());
  }
  return out;
}

Outcome spawn(const fs::path& dir, const std::vector<std::string>& args) {
  Outcome o;
  std::vector<std::string> store{JIG_BINARY};
  store.insert(store.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : store) argv.push_back(s.data());
  argv.push_back(nullptr);
  const std::string cwd = dir.string();
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return o;
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]), ::close(fds[1]);
    return o;
  }
  if (pid == 0) {  // child: async-signal-safe calls only
    if (::chdir(cwd.c_str()) != 0) ::_exit(126);
    if (!kSanitized) {
      const rlimit lim{kMemoryLimit, kMemoryLimit};
      ::setrlimit(RLIMIT_AS, &lim);
    }
    const int null = ::open("/dev/null", O_RDWR);
    ::dup2(null, 0), ::dup2(null, 1), ::dup2(fds[1], 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  o.ran = true;
  const auto deadline = std::chrono::steady_clock::now() + kTimeout;
  char buf[4096];
  bool open = true;
  while (open) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      o.timed_out = true;
      ::kill(pid, SIGKILL);
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 200))) > 0) {
      const ssize_t n = ::read(fds[0], buf, sizeof buf);
      if (n > 0 && o.err.size() < (1 << 20)) o.err.append(buf, static_cast<std::size_t>(n));
      if (n <= 0) open = false;
    }
  }
  ::close(fds[0]);
  int status = 0;
  // The pipe closes when the child exits (or a grandchild still holds it: wait with the same deadline).
  while (true) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (std::chrono::steady_clock::now() > deadline) {
      o.timed_out = true;
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (WIFSIGNALED(status)) o.signalled = true, o.signal = WTERMSIG(status);
  if (WIFEXITED(status)) o.exit = WEXITSTATUS(status);
  return o;
}

const std::vector<std::regex>& library_text() {
  static const std::vector<std::regex> r = [] {
    std::vector<std::regex> v;
    for (const char* s : {R"(OpenCV\()", "libpng", "libjpeg", R"(\[ WARN)", R"(\[ERROR)", "json.exception",
                          "terminate called", R"(what\(\))", "Assertion", "internal error", "std::", "basic_string",
                          "bad_alloc", "Corrupt JPEG", "Premature end"})
      v.emplace_back(s, std::regex::icase);
    return v;
  }();
  return r;
}

// Runs `c` in a fresh folder; returns the problems found (empty: it passed).
std::vector<std::string> run_case(const Case& c, const fs::path& root, Outcome& out) {
  std::vector<std::string> problems;
  const fs::path dir = root / c.name;
  std::error_code ec;
  fs::permissions(dir, fs::perms::owner_all, fs::perm_options::add, ec);
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
  try {
    if (c.setup) c.setup(dir);
    for (const auto& a : c.args) {
      std::string n = a.rfind("svm:", 0) == 0 ? a.substr(4) : a;
      if (Base::get().known(n) && !fs::exists(dir / n) && !fs::is_symlink(dir / n))
        fs::create_symlink(Base::get().path(n), dir / n);
    }
  } catch (const std::exception& e) {
    return {std::string("setup: ") + e.what()};
  }
  const auto before = listing(dir);
  const auto t0 = std::chrono::steady_clock::now();
  out = spawn(dir, c.args);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.seconds = secs;
  if (!out.ran) return {"could not start jig"};
  if (out.timed_out) problems.push_back(fmt::format("timed out after {:.1f} s (killed)", secs));
  if (out.signalled) problems.push_back(fmt::format("killed by signal {}", out.signal));
  if (!out.timed_out && !out.signalled && !c.exits.count(out.exit)) {
    std::string want;
    for (int e : c.exits) want += (want.empty() ? "" : " or ") + std::to_string(e);
    problems.push_back(fmt::format("exit {}, expected {}", out.exit, want));
  }
  std::vector<std::string> lines;
  {
    std::istringstream in(out.err);
    std::string l;
    while (std::getline(in, l))
      if (!l.empty()) lines.push_back(l);
  }
  if (lines.empty() || lines.size() > 3) problems.push_back(fmt::format("{} lines on stderr, expected 1 to 3", lines.size()));
  for (const auto& m : c.must)
    if (out.err.find(m) == std::string::npos) problems.push_back(fmt::format("stderr does not name \"{}\"", m));
  for (const auto& r : library_text())
    if (std::regex_search(out.err, r)) {
      problems.push_back("stderr has library or internal text");
      break;
    }
  if (out.exit != 0) {
    fs::permissions(dir, fs::perms::owner_all, fs::perm_options::add, ec);
    for (const auto& f : listing(dir)) {
      if (!before.count(f)) out.left_behind.push_back(f);
      else if (fs::path(f).filename().string().find(".tmp") != std::string::npos) out.left_behind.push_back(f);
    }
    if (!out.left_behind.empty()) {
      std::string l;
      for (const auto& f : out.left_behind) l += " " + f;
      problems.push_back("left behind:" + l);
    }
  }
  return problems;
}

void run_cases(const std::string& group, const std::vector<Case>& cases) {
  {
    std::set<std::string> names;
    for (const auto& c : cases) ASSERT_TRUE(names.insert(c.name).second) << "duplicate case name " << c.name;
  }
  const fs::path root = fs::path(JIG_TEST_TMP) / fmt::format("bad_inputs_{}_{}", group, ::getpid());
  std::vector<std::vector<std::string>> problems(cases.size());
  std::vector<Outcome> outcomes(cases.size());
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> pool;
  for (int w = 0; w < kWorkers; ++w)
    pool.emplace_back([&] {
      for (std::size_t i; (i = next++) < cases.size();) problems[i] = run_case(cases[i], root, outcomes[i]);
    });
  for (auto& t : pool) t.join();
  std::size_t passed = 0, pending = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& c = cases[i];
    std::string cmd = "jig";
    for (const auto& a : c.args) cmd += " " + a;
    std::string what;
    for (const auto& p : problems[i]) what += "\n    " + p;
    const std::string seen = fmt::format("exit {}{}, stderr:\n{}", outcomes[i].exit,
                                         outcomes[i].signalled ? fmt::format(" (signal {})", outcomes[i].signal) : "",
                                         outcomes[i].err.substr(0, 1500));
    if (kOwnedElsewhere.count(c.name)) {
      ++pending;
      if (problems[i].empty())
        fmt::print("pending case passes now (remove it from kOwnedElsewhere): {}\n", c.name);
      else
        fmt::print("pending (owned elsewhere): {}: {}{}\n  {}\n", c.name, cmd, what, seen);
      continue;
    }
    if (problems[i].empty()) {
      ++passed;
      continue;
    }
    ADD_FAILURE() << c.name << ": " << cmd << what << "\n  " << seen;
  }
  std::vector<std::size_t> order(cases.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return outcomes[x].seconds > outcomes[y].seconds; });
  std::string slowest;
  for (std::size_t k = 0; k < order.size() && k < 3; ++k)
    slowest += fmt::format("{}{} {:.1f} s", k ? ", " : "", cases[order[k]].name, outcomes[order[k]].seconds);
  fmt::print("{}: {} cases, {} pass, {} pending (owned elsewhere), {} fail; slowest: {}\n", group, cases.size(), passed,
             pending, cases.size() - passed - pending, slowest);
  std::error_code ec;
  for (const auto& c : cases) fs::permissions(root / c.name, fs::perms::owner_all, fs::perm_options::add, ec);
  if (!::testing::Test::HasFailure()) fs::remove_all(root, ec);
}

// ---------------------------------------------------------------------------
// Setup helpers

using Setup = std::function<void(const fs::path&)>;

// Writes `bytes` to `name`.
Setup file(std::string name, std::string bytes) {
  return [name, bytes](const fs::path& d) { write(d / name, bytes); };
}
// Writes the base file `base` mutated by `f` to `name`.
Setup mutated(std::string name, std::string base, std::function<std::string(const std::string&)> f) {
  return [=](const fs::path& d) { write(d / name, f(Base::get().text(base))); };
}
// Writes the base JSON file `name` after `f` edits it; every string "@RAW@" in
// the result is then replaced by `raw` (for what JSON cannot hold: 1e400, NaN,
// duplicated keys, invalid UTF-8).
Setup jedit(std::string name, std::function<void(json&)> f, std::string raw = "") {
  return [=](const fs::path& d) {
    json j = json::parse(Base::get().text(name));
    f(j);
    std::string s = j.dump(1);
    for (std::size_t at; (at = s.find("\"@RAW@\"")) != std::string::npos;) s.replace(at, 7, raw);
    write(d / name, s);
  };
}
Setup both(Setup a, Setup b) {
  return [a, b](const fs::path& d) { a(d), b(d); };
}
// A regular file "file.txt" (so "file.txt/x" fails with ENOTDIR whoever runs the test).
Setup notdir() { return file("file.txt", "not a folder\n"); }
Setup mkdir(std::string name) {
  return [name](const fs::path& d) { fs::create_directories(d / name); };
}
std::string half(const std::string& s) { return s.substr(0, s.size() / 2); }
const std::string kBadUtf8 = "\xff\xfe\xc3\x28";

// The demo flow's arguments.
std::vector<std::string> scene_args(std::vector<std::string> extra = {}) {
  std::vector<std::string> a{"scene", "image.jpg", "--background", "bg.yml", "--calib", "calib.json",
                             "--goal", "goal.json", "-o", "out.json"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// Adds the usual file cases for one JSON input file: missing, empty, a
// directory, ENOTDIR, truncated, not JSON, wrong top-level type, invalid UTF-8,
// deep nesting.
void file_cases(std::vector<Case>& v, const std::string& prefix, const std::string& name,
                const std::function<std::vector<std::string>(const std::string&)>& args) {
  v.push_back({prefix + "_missing", args("nosuch.json"), {}, {2}, {"nosuch.json"}});
  v.push_back({prefix + "_zero_bytes", args(name), file(name, ""), {2}, {name}});
  v.push_back({prefix + "_directory", args(name), mkdir(name), {2}, {name}});
  v.push_back({prefix + "_enotdir", args("file.txt/x"), notdir(), {2}, {"file.txt/x"}});
  v.push_back({prefix + "_truncated", args(name), mutated(name, name, half), {2}, {name}});
  v.push_back({prefix + "_not_json", args(name), file(name, "hello, world\n"), {2}, {name}});
  v.push_back({prefix + "_top_array", args(name), file(name, "[1, 2, 3]\n"), {2}, {name}});
  v.push_back({prefix + "_bad_utf8", args(name),
               mutated(name, name, [](const std::string& s) { return rep(s, "{", "{\"" + kBadUtf8 + "\": 1, "); }),
               {2}, {name}});
  v.push_back({prefix + "_deep_nesting", args(name), file(name, std::string(100000, '[') + std::string(100000, ']')), {2},
               {name}});
}

// ---------------------------------------------------------------------------
// Scene (core/geometry readers: owned elsewhere where they fail)

std::vector<Case> scene_cases() {
  std::vector<Case> v;
  const auto grasps = [](const std::string& f) { return std::vector<std::string>{"grasps", f}; };
  file_cases(v, "scene", "scene.json", grasps);
  // `jig pair` reads scenes with or without a goal through the same reader.
  file_cases(v, "pair", "scene.json", [](const std::string& f) { return std::vector<std::string>{"pair", f, "-o", "out.json"}; });
  const auto c = [&](std::string name, std::function<void(json&)> f, std::string raw, std::vector<std::string> must) {
    v.push_back({"scene_" + name, {"grasps", "scene.json"}, jedit("scene.json", f, raw), {2}, must});
  };
  c("no_clearance", [](json& j) { j.erase("clearance"); }, "", {"scene.json", "clearance"});
  c("clearance_1e400", [](json& j) { j["clearance"] = "@RAW@"; }, "1e400", {"scene.json", "clearance"});
  c("clearance_negative", [](json& j) { j["clearance"] = -1; }, "", {"scene.json", "clearance"});
  c("clearance_string", [](json& j) { j["clearance"] = "10"; }, "", {"scene.json", "clearance"});
  c("nan_literal", [](json& j) { j["clearance"] = "@RAW@"; }, "NaN", {"scene.json"});
  c("vertex_1e400", [](json& j) { j["objects"][0]["polygon"][1][0] = "@RAW@"; }, "1e400", {"scene.json", "polygon"});
  c("vertex_minus_1e308", [](json& j) { j["objects"][0]["polygon"][1][0] = "@RAW@"; }, "-1e308", {"scene.json"});
  c("vertex_huge_magnitude", [](json& j) { j["objects"][1]["polygon"][0][1] = 1e200; }, "", {"scene.json"});
  c("vertex_string", [](json& j) { j["objects"][0]["polygon"][1][0] = "x"; }, "", {"scene.json", "polygon"});
  c("vertex_extra_nesting", [](json& j) { j["objects"][0]["polygon"][1] = json::array({j["objects"][0]["polygon"][1]}); },
    "", {"scene.json", "polygon"});
  c("two_vertices", [](json& j) { j["objects"][0]["polygon"] = json::array({{0, 0}, {10, 0}}); }, "", {"scene.json"});
  c("self_intersecting", [](json& j) { j["objects"][0]["polygon"] = json::array({{0, 0}, {10, 10}, {10, 0}, {0, 10}}); },
    "", {"scene.json"});
  c("duplicate_key", [](json& j) { j["clearance"] = "@RAW@"; }, "10, \"clearance\": -5", {"scene.json"});
  c("format_wrong", [](json& j) { j["format"] = "jig-scene/9"; }, "", {"scene.json", "format"});
  c("format_missing", [](json& j) { j.erase("format"); }, "", {"scene.json", "format"});
  c("units_cm", [](json& j) { j["units"] = "cm"; }, "", {"scene.json", "units"});
  c("goal_unknown_id", [](json& j) { j["goal"]["a"] = "nosuch"; }, "", {"scene.json", "nosuch"});
  c("goal_relative_1e400", [](json& j) { j["goal"]["relative"][2] = "@RAW@"; }, "1e400", {"scene.json", "relative"});
  c("friction_negative", [](json& j) { j["gripper"]["friction"] = -0.5; }, "", {"scene.json", "friction"});
  c("goal_missing", [](json& j) { j.erase("goal"); }, "", {"scene.json", "goal"});  // (workspace is optional)
  c("duplicate_ids", [](json& j) { j["objects"][1]["id"] = "cap"; }, "", {"scene.json", "cap"});
  c("huge_polygon", [](json& j) {
      json poly = json::array();
      const int n = 200000;  // a circle of 200000 vertices: cheap to write, a limit to read
      for (int i = 0; i < n; ++i) {
        const double a = 6.283185307179586 * i / n;
        poly.push_back({150 + 5 * std::cos(a), 50 + 5 * std::sin(a)});
      }
      j["objects"][1]["polygon"] = poly;
    }, "", {"scene.json"});
  // Simple polygons whose size does not survive doubles (areas overflow, or underflow to denormals): the
  // grasp quality's torque scale is then not finite (ferrari_canny's precondition), said as bad input.
  for (const auto& [name, k] : {std::pair{"scaled_1e160", 1e160}, std::pair{"scaled_1e-160", 1e-160}})
    for (const char* cmd : {"grasps", "label"}) {
      std::vector<std::string> args{cmd, "scene.json"};
      if (std::string(cmd) == "label") args.insert(args.end(), {"-o", "out.csv"});
      const double f = k;
      v.push_back({fmt::format("scene_{}_{}", name, cmd), args, jedit("scene.json", [f](json& j) {
                     for (const char* key : {"fixed", "objects"})
                       for (auto& o : j[key])
                         for (auto& p : o["polygon"]) p = {p[0].get<double>() * f, p[1].get<double>() * f};
                   }), {2}, {"scene.json"}});
    }
  c("huge_object_count", [](json& j) {
      for (int i = 0; i < 20000; ++i)
        j["fixed"].push_back({{"id", fmt::format("f{}", i)},
                              {"polygon", {{1000 + 3 * i, 1000}, {1001 + 3 * i, 1000}, {1001 + 3 * i, 1001}}}});
    }, "", {"scene.json"});
  return v;
}

// ---------------------------------------------------------------------------
// Plan (core reader: owned elsewhere where it fails); `jig check`

std::vector<Case> plan_cases() {
  std::vector<Case> v;
  const auto check = [](const std::string& f) { return std::vector<std::string>{"check", "scene.json", f}; };
  file_cases(v, "plan", "plan.json", check);
  const auto c = [&](std::string name, std::function<void(json&)> f, std::string raw, std::vector<std::string> must) {
    v.push_back({"plan_" + name, {"check", "scene.json", "plan.json"}, jedit("plan.json", f, raw), {2}, must});
  };
  c("format_wrong", [](json& j) { j["format"] = "jig-plan/0"; }, "", {"plan.json", "format"});
  c("status_unknown", [](json& j) { j["status"] = "maybe"; }, "", {"plan.json", "status"});
  c("moves_object", [](json& j) { j["moves"] = json::object(); }, "", {"plan.json", "moves"});
  c("move_unknown_object", [](json& j) { j["moves"][0]["object"] = "nosuch"; }, "", {"plan.json", "nosuch"});
  c("to_1e400", [](json& j) { j["moves"][0]["to"][0] = "@RAW@"; }, "1e400", {"plan.json", "to"});
  c("to_nan_literal", [](json& j) { j["moves"][0]["to"][0] = "@RAW@"; }, "NaN", {"plan.json"});
  c("from_missing", [](json& j) { j["moves"][0].erase("from"); }, "", {"plan.json", "from"});
  c("fingers_three", [](json& j) { j["moves"][0]["fingers"].push_back({1, 2}); }, "", {"plan.json", "fingers"});
  c("direction_string", [](json& j) { j["moves"][0]["direction"] = "down"; }, "", {"plan.json", "direction"});
  c("distance_minus_1e308", [](json& j) { j["moves"][0]["distance"] = "@RAW@"; }, "-1e308", {"plan.json", "distance"});
  c("duplicate_key", [](json& j) { j["status"] = "@RAW@"; }, "\"solved\", \"status\": \"infeasible\"", {"plan.json"});
  c("object_bad_utf8", [](json& j) { j["moves"][0]["object"] = "@RAW@"; }, "\"" + kBadUtf8 + "\"", {"plan.json"});
  c("to_extra_nesting", [](json& j) { j["moves"][0]["to"] = json::array({j["moves"][0]["to"]}); }, "",
    {"plan.json", "to"});
  c("to_huge_magnitude", [](json& j) { j["moves"][1]["to"][1] = 1e200; }, "", {"plan.json"});
  c("huge_moves", [](json& j) {
      const json m = j["moves"][0];
      for (int i = 0; i < 20000; ++i) j["moves"].push_back(m);
    }, "", {"plan.json"});
  return v;
}

// ---------------------------------------------------------------------------
// GOAL.json of `jig scene`

std::vector<Case> goal_cases() {
  std::vector<Case> v;
  file_cases(v, "goal", "goal.json", [](const std::string& f) {
    return std::vector<std::string>{"scene", "image.jpg", "--background", "bg.yml", "--calib", "calib.json",
                                    "--goal", f, "-o", "out.json"};
  });
  const auto c = [&](std::string name, std::function<void(json&)> f, std::string raw, std::vector<std::string> must) {
    v.push_back({"goal_" + name, scene_args(), jedit("goal.json", f, raw), {2}, must});
  };
  c("a_missing", [](json& j) { j.erase("a"); }, "", {"goal.json", "a"});  // (support is optional)
  c("a_not_array", [](json& j) { j["a"] = 5; }, "", {"goal.json", "a"});
  c("a_1e400", [](json& j) { j["a"][0] = "@RAW@"; }, "1e400", {"goal.json", "a"});
  c("a_minus_1e308", [](json& j) { j["a"][1] = "@RAW@"; }, "-1e308", {"goal.json", "a"});
  c("a_on_background", [](json& j) { j["a"] = {3, 3}; }, "", {"goal.json", "a"});
  c("a_equals_b", [](json& j) { j["a"] = j["b"]; }, "", {"goal.json"});
  c("one_point_pair", [](json& j) { j["point_pairs"].erase(1); }, "", {"goal.json", "point_pairs"});
  c("point_pairs_extra_nesting", [](json& j) { j["point_pairs"][0][0] = json::array({j["point_pairs"][0][0]}); }, "",
    {"goal.json", "point_pairs"});
  c("units_cm", [](json& j) { j["units"] = "cm"; }, "", {"goal.json", "units"});
  c("units_mm_with_pixels", [](json& j) { j["units"] = "mm"; }, "", {"goal.json"});
  c("clearance_negative", [](json& j) { j["clearance"] = -10; }, "", {"goal.json", "clearance"});
  c("friction_string", [](json& j) { j["gripper"]["friction"] = "high"; }, "", {"goal.json", "friction"});
  c("duplicate_key", [](json& j) { j["units"] = "@RAW@"; }, "\"px\", \"units\": \"mm\"", {"goal.json"});
  c("units_bad_utf8", [](json& j) { j["units"] = "@RAW@"; }, "\"" + kBadUtf8 + "\"", {"goal.json"});
  c("workspace_nan", [](json& j) { j["workspace"]["max_radius"] = "@RAW@"; }, "NaN", {"goal.json"});
  return v;
}

// ---------------------------------------------------------------------------
// Background model (`jig scene --background BG`)

std::vector<Case> background_cases() {
  std::vector<Case> v;
  const auto a = [](const std::string& bg) {
    return std::vector<std::string>{"scene", "image.jpg", "--background", bg, "--calib", "calib.json"};
  };
  v.push_back({"bg_missing", a("nosuch.yml"), {}, {2}, {"nosuch.yml"}});
  v.push_back({"bg_zero_bytes", a("bg.yml"), file("bg.yml", ""), {2}, {"bg.yml"}});
  v.push_back({"bg_directory", a("bg.yml"), mkdir("bg.yml"), {2}, {"bg.yml"}});
  v.push_back({"bg_enotdir", a("file.txt/x"), notdir(), {2}, {"file.txt/x"}});
  v.push_back({"bg_truncated", a("bg.yml"), mutated("bg.yml", "bg.yml", half), {2}, {"bg.yml"}});
  v.push_back({"bg_truncated_header", a("bg.yml"), mutated("bg.yml", "bg.yml", [](const std::string& s) { return s.substr(0, 40); }),
               {2}, {"bg.yml"}});
  v.push_back({"bg_random_bytes", a("bg.yml"), [](const fs::path& d) {
                 std::mt19937 rng(99);
                 std::string s(4096, '\0');
                 for (auto& ch : s) ch = static_cast<char>(rng());
                 write(d / "bg.yml", s);
               }, {2}, {"bg.yml"}});
  v.push_back({"bg_json_instead", a("bg.yml"), file("bg.yml", "{\"mean\": [1, 2, 3]}\n"), {2}, {"bg.yml"}});
  // The model's fields, edited in the YAML text (OpenCV FileStorage).
  const auto y = [&](std::string name, std::function<std::string(const std::string&)> f, std::vector<std::string> must) {
    v.push_back({"bg_" + name, a("bg.yml"), mutated("bg.yml", "bg.yml", f), {2}, must});
  };
  // The mean is a 3x1 !!opencv-matrix: replace its first datum.
  const auto first_datum = [](const std::string& s, const std::string& section, const std::string& to) {
    const auto at = s.find(section);
    if (at == std::string::npos) throw std::runtime_error("test setup: no " + section);
    const auto d = s.find("data: [", at);
    const auto b = d + 7, e = s.find_first_of(",]", b);
    return s.substr(0, b) + " " + to + s.substr(e);
  };
  y("mean_nan", [=](const std::string& s) { return first_datum(s, "mean:", ".nan"); }, {"bg.yml", "mean"});
  y("mean_inf", [=](const std::string& s) { return first_datum(s, "mean:", ".Inf"); }, {"bg.yml", "mean"});
  y("mean_huge", [=](const std::string& s) { return first_datum(s, "mean:", "1e300"); }, {"bg.yml", "mean"});
  y("cov_nan", [=](const std::string& s) { return first_datum(s, "covariance:", ".nan"); }, {"bg.yml", "covariance"});
  y("cov_inf", [=](const std::string& s) { return first_datum(s, "covariance:", "-.Inf"); }, {"bg.yml", "covariance"});
  y("cov_not_pd", [=](const std::string& s) { return first_datum(s, "covariance:", "-5."); }, {"bg.yml", "covariance"});
  y("bins_3", [](const std::string& s) { return rep(s, "bins: 32", "bins: 3"); }, {"bg.yml", "bins"});
  y("bins_huge", [](const std::string& s) { return rep(s, "bins: 32", "bins: 2000000000"); }, {"bg.yml", "bins"});
  y("bins_string", [](const std::string& s) { return rep(s, "bins: 32", "bins: many"); }, {"bg.yml", "bins"});
  y("version_99", [](const std::string& s) { return rep(s, "format_version: 2", "format_version: 99"); },
    {"bg.yml", "version"});
  // Version 2 fields: the mask (run-length rows) and the learning warnings.
  const auto with_mask = [](const std::string& s, const std::string& size, const std::string& runs) {
    const auto at = s.rfind("warnings:");
    if (at == std::string::npos) throw std::runtime_error("test setup: no warnings:");
    return s.substr(0, at) + "mask_size: " + size + "\n   mask_runs: !!opencv-matrix\n      rows: 1\n      cols: 3\n      dt: i\n      data: " +
           runs + "\n   " + s.substr(at);
  };
  y("mask_run_outside", [=](const std::string& s) { return with_mask(s, "[ 10, 10 ]", "[ 3, 2, 40 ]"); },
    {"bg.yml", "mask_runs", "outside the 10x10 mask"});
  y("mask_size_huge", [=](const std::string& s) { return with_mask(s, "[ 2000000, 10 ]", "[ 3, 2, 4 ]"); },
    {"bg.yml", "mask_size"});
  y("warnings_not_strings", [](const std::string& s) { return rep(s, "warnings:\n      []", "warnings: [ 1, 2 ]"); },
    {"bg.yml", "warnings"});
  y("mask_empty", [=](const std::string& s) {
      return rep(with_mask(s, "[ 10, 10 ]", "[ 3, 2, 4 ]"), "      rows: 1\n      cols: 3\n      dt: i\n      data: [ 3, 2, 4 ]",
                 "      rows: 0\n      cols: 0\n      dt: i\n      data: []");
    }, {"bg.yml", "mask", "empty"});
  y("table_datum_nan", [=](const std::string& s) { return first_datum(s, "table:", ".nan"); }, {"bg.yml", "table"});
  y("pixel_count_negative", [](const std::string& s) {
      const auto at = s.find("pixel_count:");
      const auto e = s.find('\n', at);
      return s.substr(0, at) + "pixel_count: -5." + s.substr(e);
    }, {"bg.yml", "pixel_count"});
  y("no_section", [](const std::string& s) { return rep(s, "jig_background_model", "something_else"); }, {"bg.yml"});
  return v;
}

// ---------------------------------------------------------------------------
// Images (`jig bg learn`, `jig scene`)

std::string png_chunk(const std::string& type, const std::string& data) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xedb88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  auto be32 = [](std::uint32_t x) {
    return std::string{static_cast<char>(x >> 24), static_cast<char>(x >> 16), static_cast<char>(x >> 8),
                       static_cast<char>(x)};
  };
  std::uint32_t crc = 0xffffffffu;
  for (unsigned char ch : type + data) crc = table[(crc ^ ch) & 0xff] ^ (crc >> 8);
  return be32(static_cast<std::uint32_t>(data.size())) + type + data + be32(crc ^ 0xffffffffu);
}
// A PNG header claiming w x h RGB pixels, with a tiny IDAT and IEND.
std::string huge_png(std::uint32_t w, std::uint32_t h) {
  auto be32 = [](std::uint32_t x) {
    return std::string{static_cast<char>(x >> 24), static_cast<char>(x >> 16), static_cast<char>(x >> 8),
                       static_cast<char>(x)};
  };
  const std::string ihdr = be32(w) + be32(h) + std::string{8, 2, 0, 0, 0};
  const std::string idat("\x78\x9c\x03\x00\x00\x00\x00\x01", 8);  // zlib of nothing
  return std::string("\x89PNG\r\n\x1a\n", 8) + png_chunk("IHDR", ihdr) + png_chunk("IDAT", idat) + png_chunk("IEND", "");
}
// A BMP header claiming w x h 24-bit pixels, with no pixel data.
std::string huge_bmp(std::int32_t w, std::int32_t h) {
  auto le32 = [](std::uint32_t x) {
    return std::string{static_cast<char>(x), static_cast<char>(x >> 8), static_cast<char>(x >> 16),
                       static_cast<char>(x >> 24)};
  };
  std::string s = "BM" + le32(54) + le32(0) + le32(54);
  s += le32(40) + le32(static_cast<std::uint32_t>(w)) + le32(static_cast<std::uint32_t>(h));
  s += std::string{1, 0, 24, 0} + le32(0) + le32(0) + le32(2835) + le32(2835) + le32(0) + le32(0);
  return s;
}

std::vector<Case> image_cases() {
  std::vector<Case> v;
  const auto learn = [](const std::string& img) { return std::vector<std::string>{"bg", "learn", img, "-o", "out.yml"}; };
  const auto img = [&](std::string name, std::string file_name, Setup s, std::vector<std::string> must = {}) {
    if (must.empty()) must = {file_name};
    v.push_back({"image_learn_" + name, learn(file_name), s, {2}, must});
  };
  img("missing", "nosuch.png", {});
  img("zero_bytes_png", "a.png", file("a.png", ""));
  img("zero_bytes_jpg", "a.jpg", file("a.jpg", ""));
  img("directory", "a.png", mkdir("a.png"), {"a.png", "directory"});
  img("enotdir", "file.txt/x.png", notdir());
  img("truncated_png", "a.png", mutated("a.png", "small.png", half));
  img("png_without_iend", "a.png", mutated("a.png", "small.png", [](const std::string& s) { return s.substr(0, s.size() - 12); }));
  img("png_header_only", "a.png", mutated("a.png", "small.png", [](const std::string& s) { return s.substr(0, 33); }));
  img("png_magic_only", "a.png", file("a.png", std::string("\x89PNG\r\n\x1a\n", 8)));
  img("truncated_jpg", "a.jpg", mutated("a.jpg", "small.jpg", half));
  img("truncated_big_jpg", "a.jpg", mutated("a.jpg", "image.jpg", [](const std::string& s) { return s.substr(0, s.size() * 3 / 4); }));
  img("jpg_soi_only", "a.jpg", file("a.jpg", "\xff\xd8"));
  // Damage inside the compressed data, the end marker intact (libjpeg warns, OpenCV decodes anyway).
  img("jpg_zeroed_middle", "a.jpg", mutated("a.jpg", "image.jpg", [](const std::string& s) {
        std::string t = s;
        std::fill(t.begin() + static_cast<long>(t.size() / 2), t.begin() + static_cast<long>(t.size() / 2 + 3000), '\0');
        return t;
      }));
  img("jpg_flipped_bytes", "a.jpg", mutated("a.jpg", "image.jpg", [](const std::string& s) {
        std::string t = s;
        std::mt19937 rng(17);
        std::uniform_int_distribution<std::size_t> at(1000, t.size() - 10);
        for (int i = 0; i < 50; ++i) t[at(rng)] = static_cast<char>(rng());
        return t;
      }));
  img("text_as_png", "a.png", file("a.png", "this is not an image\n"));
  img("random_bytes", "a.jpg", [](const fs::path& d) {
        std::mt19937 rng(5);
        std::string s(2000, '\0');
        for (auto& ch : s) ch = static_cast<char>(rng());
        write(d / "a.jpg", s);
      });
  img("huge_png_header", "a.png", file("a.png", huge_png(100000, 100000)));
  img("large_png_header", "a.png", file("a.png", huge_png(30000, 30000)));
  img("huge_bmp_header", "a.bmp", file("a.bmp", huge_bmp(60000, 60000)));
  img("tiny_image", "a.png", [](const fs::path& d) {
        std::vector<unsigned char> buf;
        jig::cvio::imencode(".png", cv::Mat(2, 2, CV_8UC3, cv::Scalar(1, 2, 3)), buf);
        write(d / "a.png", std::string(buf.begin(), buf.end()));
      }, {"a.png"});
  // Masks and other arguments of bg learn.
  v.push_back({"image_learn_mask_truncated", {"bg", "learn", "small.png", "--mask", "m.png", "-o", "out.yml"},
               mutated("m.png", "small.png", half), {2}, {"m.png"}});
  v.push_back({"image_learn_mask_wrong_size", {"bg", "learn", "small.png", "--mask", "m.png", "-o", "out.yml"},
               [](const fs::path& d) {
                 std::vector<unsigned char> buf;
                 jig::cvio::imencode(".png", cv::Mat(10, 10, CV_8UC1, cv::Scalar(255)), buf);
                 write(d / "m.png", std::string(buf.begin(), buf.end()));
               }, {2}, {"m.png"}});
  v.push_back({"image_learn_bins_nan", {"bg", "learn", "small.png", "--bins", "nan", "-o", "out.yml"}, {}, {2}, {"--bins"}});
  v.push_back({"image_learn_bins_huge", {"bg", "learn", "small.png", "--bins", "100000", "-o", "out.yml"}, {}, {2}, {"--bins"}});
  v.push_back({"image_learn_second_truncated", {"bg", "learn", "small.png", "b.png", "-o", "out.yml"},
               mutated("b.png", "small.png", half), {2}, {"b.png"}});
  // jig scene's image.
  const auto scene = [&](std::string name, std::string file_name, Setup s, std::vector<std::string> must = {}) {
    if (must.empty()) must = {file_name};
    std::vector<std::string> args = scene_args();
    args[1] = file_name;
    v.push_back({"image_scene_" + name, args, s, {2}, must});
  };
  scene("truncated_jpg", "a.jpg", mutated("a.jpg", "image.jpg", half));
  scene("zero_bytes", "a.jpg", file("a.jpg", ""));
  scene("directory", "a.jpg", mkdir("a.jpg"), {"a.jpg", "directory"});
  scene("enotdir", "file.txt/a.jpg", notdir());
  scene("huge_png_header", "a.png", file("a.png", huge_png(70000, 70000)));
  return v;
}

// ---------------------------------------------------------------------------
// Calibration points (`jig calib fit`) and calibration file (`jig calib map`)

std::vector<Case> calib_cases() {
  std::vector<Case> v;
  file_cases(v, "points", "points.json", [](const std::string& f) {
    return std::vector<std::string>{"calib", "fit", f, "-o", "out.json"};
  });
  const auto p = [&](std::string name, std::function<void(json&)> f, std::string raw, std::vector<std::string> must,
                     std::vector<std::string> extra = {}) {
    std::vector<std::string> args{"calib", "fit", "points.json", "-o", "out.json"};
    args.insert(args.end(), extra.begin(), extra.end());
    v.push_back({"points_" + name, args, jedit("points.json", f, raw), {2}, must});
  };
  p("pairs_missing", [](json& j) { j.erase("pairs"); }, "", {"points.json", "pairs"});
  p("pairs_empty", [](json& j) { j["pairs"] = json::array(); }, "", {"points.json"});
  p("three_pairs", [](json& j) { j["pairs"].erase(j["pairs"].begin() + 3, j["pairs"].end()); }, "", {"points.json", "3"});  // placeholder replaced below
  p("pixel_1e400", [](json& j) { j["pairs"][2][0][0] = "@RAW@"; }, "1e400", {"points.json", "pairs"});
  p("table_minus_1e308", [](json& j) { j["pairs"][2][1][1] = "@RAW@"; }, "-1e308", {"points.json", "pairs"});
  p("nan_literal", [](json& j) { j["pairs"][0][0][0] = "@RAW@"; }, "NaN", {"points.json"});
  p("all_collinear", [](json& j) {
      for (std::size_t i = 0; i < j["pairs"].size(); ++i) j["pairs"][i] = {{10.0 * i, 10.0 * i}, {3.0 * i, 3.0 * i}};
    }, "", {"points.json", "collinear"});
  p("repeated_pixel", [](json& j) { j["pairs"][1][0] = j["pairs"][0][0]; }, "", {"points.json", "repeated"});
  p("pair_extra_nesting", [](json& j) { j["pairs"][0] = json::array({j["pairs"][0]}); }, "", {"points.json", "pairs"});
  p("pair_three_numbers", [](json& j) { j["pairs"][0][0].push_back(1.0); }, "", {"points.json", "pairs"});
  p("number_as_string", [](json& j) { j["pairs"][0][1][0] = "20"; }, "", {"points.json", "pairs"});
  p("duplicate_key", [](json& j) { j["x"] = "@RAW@"; }, "1, \"pairs\": []", {"points.json"});
  p("huge_array", [](json& j) {
      json pairs = json::array();
      std::mt19937 rng(3);
      std::uniform_real_distribution<double> u(0, 1000);
      for (int i = 0; i < 200000; ++i) {
        const double x = u(rng), y = u(rng);
        pairs.push_back({{x, y}, {x / 4.6, y / 4.6}});
      }
      j["pairs"] = pairs;
    }, "", {"points.json", "pairs"});
  p("bilinear_nine_pairs", [](json&) {}, "", {"points.json", "bilinear"}, {"--model", "bilinear"});
  v.back().must = {"points.json", "4"};
  p("model_unknown", [](json&) {}, "", {"--model"}, {"--model", "affine"});
  p("checkerboard_truncated", [](json&) {}, "", {"b.png"}, {"--checkerboard", "b.png"});
  v.back().setup = both(v.back().setup, mutated("b.png", "small.png", half));
  p("square_nan", [](json&) {}, "", {"--square"}, {"--checkerboard", "small.png", "--square", "nan"});
  p("board_bad", [](json&) {}, "", {"--board"}, {"--checkerboard", "small.png", "--board", "axb"});
  // three_pairs: "3 point pairs, need at least 4".
  for (auto& c : v)
    if (c.name == "points_three_pairs") c.must = {"points.json", "at least 4"};

  // Touch points of `jig calib arm`.
  file_cases(v, "touch", "touch.json", [](const std::string& f) {
    return std::vector<std::string>{"calib", "arm", f, "-o", "out.json"};
  });
  const auto t = [&](std::string name, std::function<void(json&)> f, std::string raw, std::vector<std::string> must,
                     std::vector<std::string> extra = {}) {
    std::vector<std::string> args{"calib", "arm", "touch.json", "-o", "out.json"};
    args.insert(args.end(), extra.begin(), extra.end());
    v.push_back({"touch_" + name, args, jedit("touch.json", f, raw), {2}, must});
  };
  t("points_missing", [](json& j) { j.erase("points"); }, "", {"touch.json", "points"});
  t("two_points", [](json& j) { j["points"].erase(j["points"].begin() + 2, j["points"].end()); }, "", {"touch.json", "at least 3"});
  t("table_1e400", [](json& j) { j["points"][0]["table"][0] = "@RAW@"; }, "1e400", {"touch.json", "points"});
  t("base_nan", [](json& j) { j["points"][1]["base"][1] = "@RAW@"; }, "NaN", {"touch.json"});
  t("servo_2000", [](json& j) { j["points"][2]["servo"][3] = 2000; }, "", {"touch.json", "points[2].servo[3]", "2000"});
  t("servo_fraction", [](json& j) { j["points"][2]["servo"][0] = 511.5; }, "", {"touch.json", "511.5"});
  t("servo_three", [](json& j) { j["points"][2]["servo"].erase(3); }, "", {"touch.json", "points[2].servo", "4 values"});
  t("joints_1e6", [](json& j) { j["points"][3]["joints_deg"][1] = 1e6; }, "", {"touch.json", "joints_deg[1]"});
  t("base_and_servo", [](json& j) { j["points"][0]["servo"] = {512, 512, 512, 512}; }, "", {"touch.json", "exactly one"});
  t("no_fingertip", [](json& j) { j["points"][0].erase("base"); }, "", {"touch.json", "points[0]", "exactly one"});
  t("pixel_without_calib", [](json& j) { j["points"][0].erase("table"); j["points"][0]["pixel"] = {10, 10}; }, "",
    {"touch.json", "--calib"});
  t("coincident", [](json& j) { for (auto& q : j["points"]) { q.erase("servo"); q.erase("joints_deg"); q["base"] = {100, 0}; } },
    "", {"touch.json", "within 0.000 mm"});
  t("arm_missing", [](json&) {}, "", {"nosuch-arm.json"}, {"--arm", "nosuch-arm.json"});

  file_cases(v, "calibfile", "calib.json", [](const std::string& f) {
    return std::vector<std::string>{"calib", "map", f, "100", "200"};
  });
  const auto k = [&](std::string name, std::function<void(json&)> f, std::string raw, std::vector<std::string> must) {
    v.push_back({"calibfile_" + name, {"calib", "map", "calib.json", "100", "200"}, jedit("calib.json", f, raw), {2}, must});
  };
  // The file's pairs (the mapping is refitted from them on load) and its lens.
  k("model_unknown", [](json& j) { j["model"] = "affine"; }, "", {"calib.json", "model"});
  k("pair_1e400", [](json& j) { j["pairs"][0][0][0] = "@RAW@"; }, "1e400", {"calib.json"});
  k("pair_nan_literal", [](json& j) { j["pairs"][1][1][0] = "@RAW@"; }, "NaN", {"calib.json"});
  k("pair_minus_1e308", [](json& j) { j["pairs"][2][0][1] = "@RAW@"; }, "-1e308", {"calib.json"});
  k("pairs_all_zero", [](json& j) {
      for (auto& p : j["pairs"]) p = {{0, 0}, {0, 0}};
    }, "", {"calib.json"});
  k("three_pairs", [](json& j) { j["pairs"].erase(j["pairs"].begin() + 3, j["pairs"].end()); }, "", {"calib.json", "at least 4"});
  k("pairs_missing", [](json& j) { j.erase("pairs"); }, "", {"calib.json", "pairs"});
  k("format_missing", [](json& j) { j.erase("format"); }, "", {"calib.json", "format"});
  k("duplicate_key", [](json& j) { j["format"] = "@RAW@"; }, "\"x\", \"format\": \"y\"", {"calib.json"});
  k("lens_nan", [](json& j) {
      j["lens"] = {{"camera_matrix", {1000, 0, 640, 0, 1000, 400, 0, 0, 1}}, {"coefficients", {"@RAW@", 0, 0, 0, 0}},
                   {"image_size", {1280, 800}}};
    }, "NaN", {"calib.json"});
  k("lens_size_1e400", [](json& j) {
      j["lens"] = {{"camera_matrix", {1000, 0, 640, 0, 1000, 400, 0, 0, 1}}, {"coefficients", {0, 0, 0, 0, 0}},
                   {"image_size", {"@RAW@", 800}}};
    }, "1e400", {"calib.json", "image_size"});
  // Values of U V.
  const auto m = [&](std::string name, std::string u, std::string vv, std::vector<std::string> must) {
    v.push_back({"calibmap_" + name, {"calib", "map", "calib.json", u, vv}, {}, {2}, must});
  };
  m("u_nan", "nan", "400", {"nan"});
  m("v_inf", "100", "inf", {"inf"});
  m("u_minus_inf", "-inf", "100", {"V"});  // CLI11 takes "-inf" for an option: V is then missing
  m("u_1e400", "1e400", "100", {"1e400"});
  m("u_huge", "1e300", "100", {"1e300"});
  m("u_text", "abc", "100", {"abc"});
  m("v_empty", "100", "", {"V"});
  return v;
}

// ---------------------------------------------------------------------------
// Labels CSV (`jig train`) and SVM model (`--ranker svm:MODEL`)

std::vector<Case> learning_cases() {
  std::vector<Case> v;
  const auto train = [](const std::string& f) {
    return std::vector<std::string>{"train", f, "-o", "out.json", "--folds", "2"};
  };
  const std::string header = "p1x,p1y,n1x,n1y,p2x,p2y,n2x,n2y,p3x,p3y,n3x,n3y,label\n";
  const auto l = [&](std::string name, std::function<std::string(const std::string&)> f, std::vector<std::string> must) {
    v.push_back({"labels_" + name, train("labels.csv"), mutated("labels.csv", "labels.csv", f), {2}, must});
  };
  // Replaces field `col` of data row `row` (0-based, after the header).
  const auto field = [](int row, int col, std::string to) {
    return [=](const std::string& s) {
      std::vector<std::string> lines;
      std::istringstream in(s);
      for (std::string ln; std::getline(in, ln);) lines.push_back(ln);
      std::vector<std::string> f;
      std::stringstream ls(lines.at(static_cast<std::size_t>(row) + 1));
      for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
      f.at(static_cast<std::size_t>(col)) = to;
      std::string out;
      for (std::size_t i = 0; i < f.size(); ++i) out += (i ? "," : "") + f[i];
      lines[static_cast<std::size_t>(row) + 1] = out;
      std::string all;
      for (const auto& ln : lines) all += ln + "\n";
      return all;
    };
  };
  v.push_back({"labels_missing", train("nosuch.csv"), {}, {2}, {"nosuch.csv"}});
  v.push_back({"labels_zero_bytes", train("labels.csv"), file("labels.csv", ""), {2}, {"labels.csv"}});
  v.push_back({"labels_directory", train("labels.csv"), mkdir("labels.csv"), {2}, {"labels.csv"}});
  v.push_back({"labels_enotdir", train("file.txt/x.csv"), notdir(), {2}, {"file.txt/x.csv"}});
  v.push_back({"labels_header_only", train("labels.csv"), file("labels.csv", header), {2}, {"labels.csv"}});
  l("wrong_header", [](const std::string& s) { return rep(s, "p1x", "q1x"); }, {"labels.csv:1", "header"});
  l("twelve_fields", [](const std::string& s) { return rep(s, ",-1\n", "\n"); }, {"labels.csv:3", "13"});
  l("field_nan", field(4, 0, "nan"), {"labels.csv:6", "p1x", "nan"});
  l("field_inf", field(4, 5, "inf"), {"labels.csv:6", "p2y", "inf"});
  l("field_1e400", field(2, 8, "1e400"), {"labels.csv:4", "p3x", "1e400"});
  l("field_minus_1e308", field(2, 9, "-1e308"), {"labels.csv:4"});
  l("field_text", field(7, 3, "abc"), {"labels.csv:9", "n1y", "abc"});
  l("label_zero", field(1, 12, "0"), {"labels.csv:3", "label"});
  l("normal_not_unit", field(1, 2, "3"), {"labels.csv:3", "n1"});
  l("bad_utf8", field(3, 1, kBadUtf8), {"labels.csv:5", "p1y"});
  l("truncated_mid_row", [](const std::string& s) { return s.substr(0, s.size() / 2); }, {"labels.csv"});
  l("one_class", [](const std::string& s) {
      std::string t = s;
      for (std::size_t at; (at = t.find(",-1\n")) != std::string::npos;) t.replace(at, 4, ",1\n");
      return t;
    }, {"labels.csv"});
  v.push_back({"labels_too_few_rows", train("labels.csv"), file("labels.csv", Base::labels(3, 11)), {2}, {"labels.csv"}});
  v.push_back({"labels_huge_field", train("labels.csv"),
               mutated("labels.csv", "labels.csv", [=](const std::string& s) { return field(0, 0, std::string(200000, '9'))(s); }),
               {2}, {"labels.csv:2"}});
  // Arguments of train.
  const auto targ = [&](std::string name, std::vector<std::string> extra, std::vector<std::string> must) {
    std::vector<std::string> args{"train", "labels.csv", "-o", "out.json"};
    args.insert(args.end(), extra.begin(), extra.end());
    v.push_back({"train_" + name, args, {}, {2}, must});
  };
  targ("folds_zero", {"--folds", "0"}, {"--folds"});
  targ("folds_negative", {"--folds", "-1"}, {"--folds"});
  targ("folds_nan", {"--folds", "nan"}, {"--folds"});
  targ("folds_huge", {"--folds", "1000000000"}, {"--folds"});
  targ("folds_more_than_rows", {"--folds", "500"}, {"labels.csv", "500"});
  targ("c_grid_nan", {"--folds", "2", "--c-grid", "nan"}, {"--c-grid"});
  targ("c_grid_negative", {"--folds", "2", "--c-grid", "-1"}, {"--c-grid"});
  targ("gamma_grid_inf", {"--folds", "2", "--gamma-grid", "inf"}, {"--gamma-grid"});
  targ("seed_negative", {"--folds", "2", "--seed", "-1"}, {"--seed"});
  targ("features_unknown", {"--folds", "2", "--features", "bogus"}, {"bogus"});
  targ("kernel_unknown", {"--folds", "2", "--kernel", "bogus"}, {"bogus"});
  v.push_back({"train_output_enotdir", {"train", "labels.csv", "--folds", "2", "-o", "file.txt/out.json"}, notdir(), {2},
               {"file.txt/out.json"}});

  // SVM model through `jig plan --ranker svm:MODEL`.
  const auto s = [&](std::string name, std::function<void(json&)> f, std::string raw, std::vector<std::string> must) {
    v.push_back({"svm_" + name, {"plan", "scene.json", "-o", "out.json", "--ranker", "svm:model.json"},
                 jedit("model.json", f, raw), {2}, must});
  };
  const auto plan_with = [](const std::string& model) {
    return std::vector<std::string>{"plan", "scene.json", "-o", "out.json", "--ranker", "svm:" + model};
  };
  v.push_back({"svm_missing", plan_with("nosuch.json"), {}, {2}, {"nosuch.json"}});
  v.push_back({"svm_zero_bytes", plan_with("model.json"), file("model.json", ""), {2}, {"model.json"}});
  v.push_back({"svm_directory", plan_with("model.json"), mkdir("model.json"), {2}, {"model.json"}});
  v.push_back({"svm_truncated", plan_with("model.json"), mutated("model.json", "model.json", half), {2}, {"model.json"}});
  v.push_back({"svm_libsvm_text", plan_with("model.json"),
               file("model.json", "svm_type c_svc\nkernel_type rbf\ngamma 0.5\nnr_class 2\ntotal_sv 1\nrho 0\nSV\n1 1:0.5\n"),
               {2}, {"model.json"}});
  v.push_back({"svm_empty_name", plan_with(""), {}, {2}, {"svm:"}});
  s("format_wrong", [](json& j) { j["format"] = "libsvm"; }, "", {"model.json", "format"});
  s("features_unknown", [](json& j) { j["features"] = "bogus"; }, "", {"model.json", "features"});
  s("c_zero", [](json& j) { j["C"] = 0; }, "", {"model.json", "C"});
  s("gamma_1e400", [](json& j) { j["gamma"] = "@RAW@"; }, "1e400", {"model.json", "gamma"});
  s("sv_empty", [](json& j) { j["sv"] = json::array(); }, "", {"model.json", "sv"});
  s("sv_row_short", [](json& j) { j["sv"][0].erase(0); }, "", {"model.json", "sv"});
  s("coef_long", [](json& j) { j["coef"].push_back(1.0); }, "", {"model.json", "coef"});
  s("scale_inverted", [](json& j) { j["scale_min"][0] = 1e9; }, "", {"model.json", "scale_max"});
  s("label0_two", [](json& j) { j["label0"] = 2; }, "", {"model.json", "label0"});
  s("prob_string", [](json& j) { j["probability"] = {{"A", "x"}, {"B", 1}}; }, "", {"model.json", "A"});
  s("sv_nan_literal", [](json& j) { j["sv"][0][0] = "@RAW@"; }, "NaN", {"model.json"});
  s("rho_minus_1e308_dup", [](json& j) { j["rho"] = "@RAW@"; }, "0, \"rho\": -1e308", {"model.json"});
  s("coef_1e400", [](json& j) { j["coef"][0] = "@RAW@"; }, "1e400", {"model.json", "coef"});
  return v;
}

// ---------------------------------------------------------------------------
// Arm config (`jig exec --arm ARM.json --dry-run`)

std::vector<Case> arm_cases() {
  std::vector<Case> v;
  const auto exec = [](const std::string& f) {
    return std::vector<std::string>{"exec", "plan.json", "--arm", f, "--dry-run"};
  };
  file_cases(v, "arm", "arm.json", exec);
  const auto c = [&](std::string name, std::function<void(json&)> f, std::string raw, std::vector<std::string> must) {
    v.push_back({"arm_" + name, exec("arm.json"), jedit("arm.json", f, raw), {2}, must});
  };
  c("format_wrong", [](json& j) { j["format"] = "jig-arm/2"; }, "", {"arm.json", "format"});
  c("three_joints", [](json& j) { j["joints"].erase(3); }, "", {"arm.json", "joints"});
  c("min_above_max", [](json& j) { j["joints"][1]["min_deg"] = 120; }, "", {"arm.json", "max_deg"});
  c("min_deg_1e400", [](json& j) { j["joints"][0]["min_deg"] = "@RAW@"; }, "1e400", {"arm.json", "min_deg"});
  c("min_deg_nan", [](json& j) { j["joints"][0]["min_deg"] = "@RAW@"; }, "NaN", {"arm.json"});
  c("id_300", [](json& j) { j["joints"][2]["id"] = 300; }, "", {"arm.json", "id"});
  c("id_shared", [](json& j) { j["joints"][2]["id"] = 1; }, "", {"arm.json", "id"});
  c("upper_arm_negative", [](json& j) { j["links"]["upper_arm"] = -1; }, "", {"arm.json", "upper_arm"});
  c("links_missing", [](json& j) { j.erase("links"); }, "", {"arm.json", "links"});
  c("base_pose_1e400", [](json& j) { j["base_pose"][0] = "@RAW@"; }, "1e400", {"arm.json", "base_pose"});
  c("base_pose_huge", [](json& j) { j["base_pose"][0] = 1e300; }, "", {"arm.json", "base_pose"});
  c("baud_zero", [](json& j) { j["bus"]["baud"] = 0; }, "", {"arm.json", "baud"});
  c("timeout_negative", [](json& j) { j["bus"]["timeout_ms"] = -5; }, "", {"arm.json", "timeout_ms"});
  c("gripper_map_one", [](json& j) { j["gripper"]["map"].erase(1); }, "", {"arm.json", "map"});
  c("slide_step_zero", [](json& j) { j["motion"]["slide_step"] = 0; }, "", {"arm.json", "slide_step"});
  c("slide_step_tiny", [](json& j) { j["motion"]["slide_step"] = 1e-12; }, "", {"arm.json", "slide_step"});
  c("yaw_tolerance_huge", [](json& j) { j["motion"]["yaw_tolerance_deg"] = 1e300; }, "", {"arm.json", "yaw_tolerance"});
  c("max_speed_1e400", [](json& j) { j["joints"][0]["max_speed_dps"] = "@RAW@"; }, "1e400", {"arm.json", "max_speed"});
  c("retries_huge", [](json& j) { j["bus"]["retries"] = 1e12; }, "", {"arm.json", "retries"});
  c("duplicate_key", [](json& j) { j["table_height"] = "@RAW@"; }, "0, \"table_height\": 5", {"arm.json"});
  c("name_bad_utf8", [](json& j) { j["name"] = "@RAW@"; }, "\"" + kBadUtf8 + "\"", {"arm.json"});
  c("on_stop_unknown", [](json& j) { j["bus"]["on_stop"] = "explode"; }, "", {"arm.json", "on_stop"});
  c("joint_missing_field", [](json& j) { j["joints"][1].erase("max_deg"); }, "", {"arm.json", "max_deg"});
  // The plan given to exec.
  v.push_back({"exec_to_far", {"exec", "plan.json", "--dry-run"}, jedit("plan.json", [](json& j) {
                 j["moves"][1]["to"] = {1e9, 0, 0};
                 j["moves"][1]["pre"] = {1e9, 10, 0};
                 j["final"]["pen"] = {1e9, 0, 0};
               }), {1, 2}, {}});
  v.push_back({"exec_to_1e300", {"exec", "plan.json", "--dry-run"}, jedit("plan.json", [](json& j) {
                 j["moves"][0]["to"] = {1e300, 0, 0};
                 j["final"]["cap"] = {1e300, 0, 0};
               }), {1, 2}, {}});
  v.push_back({"exec_no_port", {"exec", "plan.json"}, {}, {2}, {"--port"}});
  v.push_back({"exec_baud_zero", {"exec", "plan.json", "--baud", "0", "--port", "nosuch-port"}, {}, {2}, {"baud"}});
  v.push_back({"exec_baud_negative", {"exec", "plan.json", "--baud", "-1", "--dry-run"}, {}, {2}, {"--baud"}});
  v.push_back({"exec_svg_enotdir", {"exec", "plan.json", "--dry-run", "--svg", "file.txt/x.svg"}, notdir(), {2},
               {"file.txt/x.svg"}});
  return v;
}

// ---------------------------------------------------------------------------
// Bench folders (`jig bench DIR`: owned elsewhere where they fail)

std::vector<Case> bench_cases() {
  std::vector<Case> v;
  v.push_back({"bench_missing", {"bench", "nosuch"}, {}, {2}, {"nosuch"}});
  v.push_back({"bench_empty", {"bench", "d"}, mkdir("d"), {2}, {"d"}});
  v.push_back({"bench_unreadable_scene", {"bench", "d"}, both(mkdir("d"), file("d/bad.json", "{\"format\": ")), {2},
               {"bad.json"}});
  v.push_back({"bench_bad_utf8_name", {"bench", "d"},
               both(mkdir("d"), [](const fs::path& d) { write(d / "d" / ("x" + kBadUtf8 + ".json"), "{}"); }), {2}, {"d/"}});
  v.push_back({"bench_file_not_dir", {"bench", "file.txt"}, notdir(), {2}, {"file.txt"}});
  v.push_back({"bench_enotdir", {"bench", "file.txt/x"}, notdir(), {2}, {"file.txt/x"}});
  v.push_back({"bench_jobs_zero", {"bench", "--jobs", "0"}, {}, {2}, {"--jobs"}});
  v.push_back({"bench_time_limit_nan", {"bench", "--time-limit", "nan"}, {}, {2}, {"--time-limit"}});
  v.push_back({"bench_expected_bad", {"bench", "d"},
               both(mkdir("d"), both([](const fs::path& d) { fs::copy_file(Base::get().path("scene.json"), d / "d" / "s.json"); },
                                     file("d/expected.json", "{\"solved\": \"all\"}"))),
               {2}, {"expected.json", "solved"}});
  return v;
}

// ---------------------------------------------------------------------------
// Output paths

std::vector<Case> output_cases() {
  std::vector<Case> v;
  struct Cmd {
    std::string name;
    std::vector<std::string> args;  // ends with -o; the path follows
  };
  const std::vector<Cmd> cmds = {
      {"plan", {"plan", "scene.json", "--time-limit", "5", "-o"}},
      {"calib", {"calib", "fit", "points.json", "-o"}},
      {"bg", {"bg", "learn", "small.png", "-o"}},
      {"train", {"train", "labels.csv", "--folds", "2", "-o"}},
      {"scene", {"scene", "image.jpg", "--background", "bg.yml", "--calib", "calib.json", "--goal", "goal.json", "-o"}},
  };
  for (const auto& c : cmds) {
    const auto add = [&](std::string kind, std::string out, Setup s, std::vector<std::string> must) {
      std::vector<std::string> a = c.args;
      a.push_back(out);
      v.push_back({"output_" + c.name + "_" + kind, a, s, {2}, must});
    };
    const std::string ext = c.name == "bg" ? ".yml" : ".json";
    add("missing_folder", "nodir/out" + ext, {}, {"nodir/out" + ext});
    add("is_directory", "out" + ext, mkdir("out" + ext), {"out" + ext});
    add("enotdir", "file.txt/out" + ext, notdir(), {"file.txt/out" + ext});
    add("proc", "/proc/jig-out" + ext, {}, {"/proc/jig-out" + ext});
  }
  v.push_back({"output_plan_svg_enotdir", {"plan", "scene.json", "--time-limit", "5", "-o", "out.json", "--svg", "file.txt/p.svg"},
               notdir(), {2}, {"file.txt/p.svg"}});
  v.push_back({"output_scene_overlay_dir", scene_args({"--overlay", "ov.png"}), mkdir("ov.png"), {2}, {"ov.png"}});
  v.push_back({"output_label_enotdir", {"label", "scene.json", "-o", "file.txt/l.csv"}, notdir(), {2}, {"file.txt/l.csv"}});
  return v;
}

// ---------------------------------------------------------------------------
// Argument values

std::vector<Case> argument_cases() {
  std::vector<Case> v;
  const auto a = [&](std::string name, std::vector<std::string> args, std::vector<std::string> must,
                     std::set<int> exits = {2}) { v.push_back({"arg_" + name, args, {}, exits, must}); };
  const std::vector<std::string> plan{"plan", "scene.json", "-o", "out.json"};
  const auto with = [](std::vector<std::string> base, std::vector<std::string> extra) {
    base.insert(base.end(), extra.begin(), extra.end());
    return base;
  };
  a("plan_time_limit_nan", with(plan, {"--time-limit", "nan"}), {"--time-limit"});
  a("plan_time_limit_inf", with(plan, {"--time-limit", "inf"}), {"--time-limit"});
  a("plan_time_limit_negative", with(plan, {"--time-limit", "-1"}), {"--time-limit"});
  a("plan_time_limit_1e400", with(plan, {"--time-limit", "1e400"}), {"--time-limit"});
  a("plan_seed_negative", with(plan, {"--seed", "-1"}), {"--seed"});
  a("plan_seed_huge", with(plan, {"--seed", "1e30"}), {"--seed"});
  a("plan_seed_text", with(plan, {"--seed", "abc"}), {"--seed"});
  a("plan_spacing_tiny", with(plan, {"--spacing", "1e-9"}), {"spacing"});
  a("plan_spacing_nan", with(plan, {"--spacing", "nan"}), {"spacing"});
  a("plan_max_grasps_huge", with(plan, {"--max-grasps", "2000000000"}), {"--max-grasps"});
  a("plan_ranker_unknown", with(plan, {"--ranker", "best"}), {"best"});
  a("plan_friction_margin_zero", with(plan, {"--friction-margin", "0"}), {"--friction-margin"});
  a("plan_friction_margin_nan", with(plan, {"--friction-margin", "nan"}), {"--friction-margin"});
  a("plan_friction_margin_above_one", with(plan, {"--friction-margin", "1.5"}), {"--friction-margin"});
  a("plan_friction_margin_text", with(plan, {"--friction-margin", "abc"}), {"--friction-margin"});
  a("plan_insert_cone_negative", with(plan, {"--insert-cone", "-0.1"}), {"--insert-cone"});
  a("plan_insert_cone_above_one", with(plan, {"--insert-cone", "1.5"}), {"--insert-cone"});
  a("plan_insert_cone_nan", with(plan, {"--insert-cone", "nan"}), {"--insert-cone"});
  a("plan_insert_cone_text", with(plan, {"--insert-cone", "wide"}), {"--insert-cone"});
  a("plan_physics_fallback_without_physics", with(plan, {"--physics-fallback"}), {"--physics-fallback"});
  a("plan_physics_fallback_without_trials", with(plan, {"--physics", "--physics-fallback"}), {"--physics-fallback"});
  const std::vector<std::string> grasps{"grasps", "scene.json"};
  a("grasps_spacing_tiny", with(grasps, {"--spacing", "1e-9"}), {"spacing"});
  a("grasps_spacing_zero", with(grasps, {"--spacing", "0"}), {"--spacing"});
  a("grasps_spacing_nan", with(grasps, {"--spacing", "nan"}), {"spacing"});
  a("grasps_spacing_inf", with(grasps, {"--spacing", "inf"}), {"spacing"});
  a("grasps_samples_huge", with(grasps, {"--samples", "2000000000"}), {"samples"});
  a("grasps_samples_negative", with(grasps, {"--samples", "-5"}), {"--samples"});
  a("grasps_smooth_nan", with(grasps, {"--smooth", "nan"}), {"smooth"});
  a("grasps_smooth_huge", with(grasps, {"--smooth", "1e300"}), {"smooth"});
  const std::vector<std::string> label{"label", "scene.json", "-o", "out.csv"};
  a("label_spacing_tiny", with(label, {"--spacing", "1e-9"}), {"spacing"});
  a("label_spacing_nan", with(label, {"--spacing", "nan"}), {"spacing"});
  a("label_per_scene_huge", with(label, {"--per-scene", "2000000000"}), {"per-scene"});
  a("label_epsilon_nan", with(label, {"--epsilon", "nan"}), {"epsilon"});
  a("label_noise_inf", with(label, {"--noise", "inf"}), {"noise"});
  a("label_smooth_nan", with(label, {"--smooth", "nan"}), {"smooth"});
  a("label_simplify_inf", with(label, {"--simplify", "inf"}), {"simplify"});
  a("label_real_huge", with(label, {"--real", "2000000000", "--datasets", "nosuch"}), {"--real"});
  a("label_datasets_missing", with(label, {"--real", "2", "--datasets", "nosuch"}), {"nosuch"});
  a("label_physics_trials_zero", with(label, {"--physics", "--physics-trials", "0"}), {"--physics-trials"});
  a("label_physics_trials_huge", with(label, {"--physics", "--physics-trials", "2000000000"}), {"--physics-trials"});
  a("label_physics_rate_two", with(label, {"--physics", "--physics-rate", "2"}), {"--physics-rate"});
  a("label_physics_rate_nan", with(label, {"--physics", "--physics-rate", "nan"}), {"--physics-rate"});
  a("label_physics_seed_negative", with(label, {"--physics", "--physics-seed", "-1"}), {"--physics-seed"});
  a("label_physics_jobs_zero", with(label, {"--physics", "--jobs", "0"}), {"--jobs"});
  a("label_physics_time_limit_nan", with(label, {"--physics", "--time-limit", "nan"}), {"--time-limit"});
  a("label_physics_time_limit_zero", with(label, {"--physics", "--time-limit", "0"}), {"--time-limit"});
  a("label_physics_with_noise", with(label, {"--physics", "--noise", "0.3"}), {"--physics", "--noise", "exclusive"});
  a("label_physics_with_epsilon", with(label, {"--physics", "--epsilon", "0.1"}), {"--epsilon", "exclusive"});
  a("label_physics_trials_alone", with(label, {"--physics-trials", "5"}), {"--physics-trials", "--physics"});
  a("label_jobs_alone", with(label, {"--jobs", "2"}), {"--jobs", "--physics"});
  const std::vector<std::string> scene = scene_args();
  a("scene_threshold_nan", with(scene, {"--threshold", "nan"}), {"threshold"});
  a("scene_threshold_negative", with(scene, {"--threshold", "-1"}), {"threshold"});
  a("scene_min_area_nan", with(scene, {"--min-area", "nan"}), {"min-area"});
  a("scene_max_area_negative", with(scene, {"--max-area", "-5"}), {"max-area"});
  a("scene_simplify_negative", with(scene, {"--simplify", "-1"}), {"simplify"});
  a("scene_simplify_inf", with(scene, {"--simplify", "inf"}), {"simplify"});
  a("scene_open_negative", with(scene, {"--open", "-1"}), {"open"});
  a("scene_close_huge", with(scene, {"--close", "2000000000"}), {"close"});
  a("scene_overlay_scale_nan", with(scene, {"--overlay", "ov.png", "--overlay-scale", "nan"}), {"--overlay-scale"});
  a("scene_mask_wrong_size", with(scene, {"--mask", "small.png"}), {"small.png"});
  const std::vector<std::string> sim{"sim"};
  a("sim_drop_nan", with(sim, {"--drop", "nan"}), {"--drop"});
  a("sim_drop_two", with(sim, {"--drop", "2"}), {"--drop"});
  a("sim_corrupt_negative", with(sim, {"--corrupt", "-0.5"}), {"--corrupt"});
  a("sim_time_scale_zero", with(sim, {"--time-scale", "0"}), {"--time-scale"});
  a("sim_time_scale_nan", with(sim, {"--time-scale", "nan"}), {"--time-scale"});
  a("sim_servos_out_of_range", with(sim, {"--servos", "0-300"}), {"--servos"});
  a("sim_servos_text", with(sim, {"--servos", "a,b"}), {"--servos"});
  a("sim_fault_garbage", with(sim, {"--fault", "garbage"}), {"garbage"});
  a("sim_seed_negative", with(sim, {"--seed", "-1"}), {"--seed"});
  a("bg_unknown_subcommand", {"bg", "forget"}, {"subcommand"});
  a("calib_fit_square_negative", {"calib", "fit", "points.json", "-o", "out.json", "--checkerboard", "small.png",
                                  "--square", "-25"}, {"square"});
  a("check_missing_plan", {"check", "scene.json"}, {"PLAN"});
  // A board too small to draw was an OpenCV assertion (exit 4) before it was checked.
  a("calib_print_size_tiny", {"calib", "print", "--squares", "9x6", "--size", "1e-300", "-o", "b.png"}, {"px"});
  a("calib_print_px_per_mm_tiny", {"calib", "print", "--squares", "9x6", "--size", "20", "--px-per-mm", "0.001", "-o",
                                   "b.png"}, {"0.001", "px"});
  a("calib_board_angle_inf", {"calib", "board", "small.png", "--squares", "9x6", "--size", "20", "--angle", "inf", "-o",
                              "out.json"}, {"--angle", "deg"});
  a("calib_pick_scale_nan", {"calib", "pick", "small.png", "--table", "0,0", "--scale", "nan", "-o", "out.json"},
    {"--scale"});
  // CLI11's Range let NaN through: the replay ran at a NaN speed and reported "jammed".
  const std::vector<std::string> replay{"replay", "scene.json", "plan.json"};
  a("replay_slide_speed_nan", with(replay, {"--slide-speed", "nan"}), {"--slide-speed"});
  a("replay_noise_mm_nan", with(replay, {"--noise", "--noise-mm", "nan"}), {"--noise-mm"});
  a("replay_finger_gap_inf", with(replay, {"--finger-gap", "inf"}), {"--finger-gap"});
  a("replay_seed_negative", with(replay, {"--seed", "-1"}), {"--seed"});
  a("bench_reference_max_vertices_negative", {"bench", "--reference", "--reference-max-vertices", "-5"},
    {"--reference-max-vertices"});
  return v;
}

TEST(BadInputs, Scene) { run_cases("scene", scene_cases()); }
TEST(BadInputs, Plan) { run_cases("plan", plan_cases()); }
TEST(BadInputs, Goal) { run_cases("goal", goal_cases()); }
TEST(BadInputs, Background) { run_cases("background", background_cases()); }
TEST(BadInputs, Images) { run_cases("images", image_cases()); }
TEST(BadInputs, Calibration) { run_cases("calib", calib_cases()); }
TEST(BadInputs, LabelsAndModel) { run_cases("learning", learning_cases()); }
TEST(BadInputs, ArmConfig) { run_cases("arm", arm_cases()); }
TEST(BadInputs, BenchFolders) { run_cases("bench", bench_cases()); }
TEST(BadInputs, OutputPaths) { run_cases("output", output_cases()); }
TEST(BadInputs, Arguments) { run_cases("arguments", argument_cases()); }

// The corpus is at least what issue 14 asks for, and every kOwnedElsewhere name is a case.
TEST(BadInputs, CorpusSize) {
  std::set<std::string> names;
  for (const auto& cases : {scene_cases(), plan_cases(), goal_cases(), background_cases(), image_cases(), calib_cases(),
                            learning_cases(), arm_cases(), bench_cases(), output_cases(), argument_cases()})
    for (const auto& c : cases) names.insert(c.name);
  fmt::print("{} cases in all, {} owned elsewhere\n", names.size(), kOwnedElsewhere.size());
  EXPECT_GE(names.size(), 150u);
  for (const auto& n : kOwnedElsewhere) EXPECT_TRUE(names.count(n)) << "kOwnedElsewhere names no case: " << n;
}

}  // namespace
