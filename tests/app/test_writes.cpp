// The write contract of cli.md for every command that writes a file, checked
// from outside (the `jig` binary as a child process; the folder and the bytes
// as the file system holds them):
//   - `-o /dev/null` works and leaves /dev/null a character device;
//   - `-o /dev/full` and a full disk (RLIMIT_FSIZE: writes fail with EFBIG)
//     exit non-zero with one line on stderr and leave nothing behind;
//   - kill -9 at a random moment (seeded) leaves the old file or a complete
//     new one, never a partial one, and no temp file;
//   - outputs are checked before the work: a bad second output fails at once
//     and the first output is not written.
// JIG_KILL_TRIALS (default 5) sets the kills per command (30 in the long run
// of the closing note).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "subprocess.hpp"

namespace fs = std::filesystem;
using jig::test::run_process;
using jig::test::RunOptions;
using jig::test::RunResult;

namespace {

const fs::path kDemo = fs::path(JIG_DATASETS) / "demo";
const fs::path kGrasp = fs::path(JIG_DATASETS) / "grasp";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string describe(const RunResult& r) {
  return "exit " + std::to_string(r.exit_code) + " signal " + std::to_string(r.signal) + "\nstderr:\n" + r.err;
}

// Inputs made on first use, once per process (bg model, calibration, a plan,
// a two-instance bench folder), in a folder of this process: ctest runs the
// cases of this file in parallel processes.
class Inputs {
 public:
  static Inputs& get() {
    static Inputs in;
    return in;
  }
  ~Inputs() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path scene() const { return kDemo / "scene.json"; }
  fs::path labels() const { return kGrasp / "labels_own.csv"; }
  const fs::path& bg() {
    return once(bg_, "bg.yml", [](const fs::path& p) {
      must({JIG_BINARY, "bg", "learn", (kDemo / "background1.jpg").string(), (kDemo / "background2.jpg").string(), "-o",
            p.string()});
    });
  }
  const fs::path& calib() {
    return once(calib_, "calib.json", [](const fs::path& p) {
      must({JIG_BINARY, "calib", "fit", (kDemo / "points.json").string(), "-o", p.string()});
    });
  }
  const fs::path& plan() {
    return once(plan_, "plan.json", [this](const fs::path& p) {
      must({JIG_BINARY, "plan", scene().string(), "-o", p.string()});
    });
  }
  const fs::path& bench() {
    return once(bench_, "bench", [](const fs::path& p) {
      fs::create_directories(p);
      std::vector<fs::path> reg;
      for (const auto& e : fs::directory_iterator(fs::path(JIG_DATASETS) / "regression"))
        if (e.path().extension() == ".json" && e.path().filename() != "expected.json") reg.push_back(e.path());
      std::sort(reg.begin(), reg.end());
      for (std::size_t i = 0; i < 2 && i < reg.size(); ++i) fs::copy_file(reg[i], p / reg[i].filename());
    });
  }

 private:
  Inputs() : dir_(fs::path(JIG_TEST_TMP) / ("writes_inputs_" + std::to_string(::getpid()))) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  static void must(const std::vector<std::string>& argv) {
    const RunResult r = run_process(argv);
    if (r.exit_code != 0) ADD_FAILURE() << argv[1] << ": " << describe(r);
  }
  template <class Make>
  const fs::path& once(fs::path& slot, const char* name, Make make) {
    if (slot.empty()) {
      slot = dir_ / name;
      make(slot);
    }
    return slot;
  }
  fs::path dir_, bg_, calib_, plan_, bench_;
};

// One writing command; `out` is its (first) output path.
struct Command {
  std::string name;
  std::function<std::vector<std::string>(const std::string& out)> argv;
};

std::vector<Command> commands() {
  const std::string jig = JIG_BINARY;
  return {
      {"plan",
       [=](const std::string& o) {
         return std::vector<std::string>{jig, "plan", Inputs::get().scene().string(), "-o", o};
       }},
      {"label",
       [=](const std::string& o) {
         return std::vector<std::string>{jig, "label", (kGrasp / "pen_cap.json").string(), "-o", o, "--per-scene", "20"};
       }},
      {"train",
       [=](const std::string& o) {
         return std::vector<std::string>{jig, "train", Inputs::get().labels().string(), "-o", o, "--folds", "2"};
       }},
      {"bg-learn",
       [=](const std::string& o) {
         return std::vector<std::string>{jig, "bg", "learn", (kDemo / "background1.jpg").string(), "-o", o};
       }},
      {"calib-fit",
       [=](const std::string& o) {
         return std::vector<std::string>{jig, "calib", "fit", (kDemo / "points.json").string(), "-o", o};
       }},
      {"scene",
       [=](const std::string& o) {
         Inputs& in = Inputs::get();
         return std::vector<std::string>{jig, "scene", (kDemo / "image.jpg").string(), "--background", in.bg().string(),
                                         "--calib", in.calib().string(), "--goal", (kDemo / "goal.json").string(), "-o", o};
       }},
      {"bench",
       [=](const std::string& o) {
         return std::vector<std::string>{jig, "bench", Inputs::get().bench().string(), "--jobs", "1", "--json", o};
       }},
  };
}

class Writes : public ::testing::TestWithParam<std::size_t> {
 protected:
  void SetUp() override {
    cmd_ = commands().at(GetParam());
    dir_ = fs::path(JIG_TEST_TMP) / ("writes_" + cmd_.name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::vector<std::string> entries() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
  Command cmd_;
  fs::path dir_;
};

std::string case_name(const ::testing::TestParamInfo<std::size_t>& info) {
  std::string n = commands().at(info.param).name;
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
}

// "complete": a JSON output parses and has the keys of a complete run; any
// other output is byte-equal to a complete run's (those are deterministic).
bool complete(const std::string& got, const std::string& reference) {
  if (!reference.empty() && reference[0] == '{') {
    const auto a = nlohmann::json::parse(got, nullptr, false), b = nlohmann::json::parse(reference, nullptr, false);
    if (a.is_discarded() || !a.is_object()) return false;
    for (auto it = b.begin(); it != b.end(); ++it)
      if (!a.contains(it.key())) return false;
    return true;
  }
  return got == reference;
}

TEST_P(Writes, DevNullStaysADevice) {
  const RunResult r = run_process(cmd_.argv("/dev/null"));
  EXPECT_TRUE(r.exit_code == 0 || (cmd_.name == "plan" && r.exit_code == 1)) << describe(r);
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "/dev/null was replaced by " << cmd_.name;
}

TEST_P(Writes, DevFullFailsWithOneLine) {
  const RunResult r = run_process(cmd_.argv("/dev/full"));
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_EQ(r.signal, 0);
  const auto lines = jig::test::lines_of(r.err);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back(), "jig: /dev/full: write failed (no space left on device)") << r.err;
}

TEST_P(Writes, FullDiskFailsAndLeavesNothing) {
  RunOptions ro;
  ro.max_file_size = 64;  // every output is larger: the write fails with EFBIG
  const std::string out = (dir_ / "out").string();
  const RunResult r = run_process(cmd_.argv(out), ro);
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_EQ(r.signal, 0);
  const auto lines = jig::test::lines_of(r.err);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back(), "jig: " + out + ": write failed (File too large)") << r.err;
  EXPECT_TRUE(entries().empty()) << entries()[0];
}

TEST_P(Writes, BadOutputFolderFailsBeforeTheWork) {
  const std::string out = (dir_ / "missing" / "out").string();
  const RunResult r = run_process(cmd_.argv(out));
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_EQ(r.err, "jig: " + out + ": cannot write file (folder " + (dir_ / "missing").string() + " does not exist)\n");
  EXPECT_TRUE(entries().empty());
}

TEST_P(Writes, KillLeavesOldOrCompleteNewFile) {
  const fs::path out = dir_ / "out";
  // A complete run: its time bounds the kill moments, its bytes are the reference.
  const RunResult full = run_process(cmd_.argv(out.string()));
  ASSERT_TRUE(full.exit_code == 0 || (cmd_.name == "plan" && full.exit_code == 1)) << describe(full);
  const std::string reference = slurp(out);
  ASSERT_FALSE(reference.empty());
  const char* env = std::getenv("JIG_KILL_TRIALS");
  const int trials = env ? std::atoi(env) : 5;
  std::mt19937 rng(1400 + static_cast<unsigned>(GetParam()));
  std::uniform_real_distribution<double> when(0.0, full.seconds * 1.2);
  const std::string old_content = "old content\n";
  int replaced = 0;
  for (int t = 0; t < trials; ++t) {
    { std::ofstream(out, std::ios::binary) << old_content; }
    RunOptions ro;
    ro.kill_after_s = when(rng);
    const RunResult r = run_process(cmd_.argv(out.string()), ro);
    const std::string now = slurp(out);
    const bool is_old = now == old_content;
    EXPECT_TRUE(is_old || complete(now, reference))
        << cmd_.name << " killed after " << ro.kill_after_s << " s: partial file of " << now.size() << " bytes";
    replaced += !is_old;
    // Only "out" is left, or (a kill -9 in the microseconds between linkat and
    // rename, file_io.cpp) also the killed writer's hidden temp, which the next
    // write removes (checked after the loop).
    const std::vector<std::string> e = entries();
    const bool only_out = e == std::vector<std::string>{"out"};
    const bool with_stale_temp = e.size() == 2 && e[1] == "out" && e[0].rfind(".out.jig-tmp-", 0) == 0;
    EXPECT_TRUE(only_out || with_stale_temp) << cmd_.name << " killed after " << ro.kill_after_s << " s: " << e.size()
                                             << " entries, first " << (e.empty() ? "" : e[0]);
    (void)r;
  }
  // A complete write removes any temp a killed writer left.
  const RunResult again = run_process(cmd_.argv(out.string()));
  ASSERT_TRUE(again.exit_code == 0 || (cmd_.name == "plan" && again.exit_code == 1)) << describe(again);
  EXPECT_EQ(entries(), std::vector<std::string>{"out"}) << cmd_.name << ": a stale temp survived a complete write";
  RecordProperty("kills", trials);
  RecordProperty("replaced", replaced);
}

INSTANTIATE_TEST_SUITE_P(Commands, Writes, ::testing::Range(std::size_t{0}, std::size_t{7}), case_name);

// plan's second and third outputs are checked before planning: a bad --svg
// path fails at once and the plan file is not written.
TEST(WritesPlan, BadPictureOutputLeavesNoPlanFile) {
  const fs::path dir = fs::path(JIG_TEST_TMP) / ("writes_plan_svg_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string svg = (dir / "no" / "plan.svg").string();
  const RunResult r = run_process({JIG_BINARY, "plan", (kDemo / "scene.json").string(), "-o", (dir / "plan.json").string(),
                                   "--svg", svg});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_EQ(r.err, "jig: " + svg + ": cannot write file (folder " + (dir / "no").string() + " does not exist)\n");
  EXPECT_FALSE(fs::exists(dir / "plan.json"));
  fs::remove_all(dir);
}

// `-o -` writes the plan to stdout (no file named "-"), and `-` as SCENE reads stdin.
TEST(WritesPlan, DashIsStdoutAndStdin) {
  const fs::path dir = fs::path(JIG_TEST_TMP) / ("writes_plan_dash_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  RunOptions ro;
  ro.cwd = dir.string();
  ro.stdin_data = slurp(kDemo / "scene.json");
  const RunResult r = run_process({JIG_BINARY, "plan", "-", "-o", "-"}, ro);
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_FALSE(fs::exists(dir / "-"));
  const auto plan = nlohmann::json::parse(r.out, nullptr, false);
  ASSERT_FALSE(plan.is_discarded()) << r.out;
  EXPECT_EQ(plan["format"], "jig-plan/1");
  EXPECT_EQ(plan["status"], "solved");
  // The plan read back from stdin by `jig check`.
  RunOptions rc;
  rc.stdin_data = r.out;
  const RunResult c = run_process({JIG_BINARY, "check", (kDemo / "scene.json").string(), "-"}, rc);
  EXPECT_EQ(c.exit_code, 0) << describe(c);
  fs::remove_all(dir);
}

// Output on stdout (--json, calib map) to a full device: exit 2, one line.
TEST(WritesStdout, FullStdoutIsAnError) {
  Inputs& in = Inputs::get();
  const std::vector<std::vector<std::string>> runs = {
      {JIG_BINARY, "grasps", in.scene().string(), "--json"},
      {JIG_BINARY, "check", in.scene().string(), in.plan().string(), "--json"},
      {JIG_BINARY, "calib", "map", in.calib().string(), "640", "400"},
  };
  for (const auto& argv : runs) {
    RunOptions ro;
    ro.stdout_path = "/dev/full";
    const RunResult r = run_process(argv, ro);
    EXPECT_EQ(r.exit_code, 2) << argv[1] << ": " << describe(r);
    const auto lines = jig::test::lines_of(r.err);
    ASSERT_FALSE(lines.empty()) << argv[1];
    EXPECT_EQ(lines.back(), "jig: stdout: write failed (No space left on device)") << argv[1];
  }
}

}  // namespace
