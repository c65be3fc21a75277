// Sharded runs: the partition of the instance list, the shard file, the merge's
// refusals, and `jig bench --shard K/N` + `jig bench merge` against one run.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <random>
#include <set>

#include <fmt/core.h>

#include "jig/bench/shard.hpp"
#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"

namespace jig::bench {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(BenchShard, ParseShardAcceptsKOfNAndNamesBadText) {
  EXPECT_EQ(parse_shard("1/4").k, 1);
  EXPECT_EQ(parse_shard("4/4").n, 4);
  EXPECT_EQ(parse_shard("1/1").n, 1);
  for (const char* bad : {"0/4", "5/4", "4", "/4", "1/", "a/4", "1/4/2", "-1/4", "1/0", "1 /4", "1/1000000"})
    EXPECT_EQ(message_of([&] { parse_shard(bad); }),
              std::string("--shard: '") + bad + "' is not K/N with 1 <= K <= N (e.g. 1/4)")
        << bad;
}

// Brute force: every index in exactly one shard, shard_size the count of its indices.
TEST(BenchShard, ShardsPartitionEveryList) {
  for (std::size_t total = 0; total <= 60; ++total)
    for (int n = 1; n <= 9; ++n) {
      std::vector<int> owners(total, 0);
      for (int k = 1; k <= n; ++k) {
        std::size_t mine = 0;
        for (std::size_t i = 0; i < total; ++i)
          if (in_shard(i, {k, n})) ++owners[i], ++mine;
        EXPECT_EQ(mine, shard_size(total, {k, n})) << total << " " << k << "/" << n;
      }
      for (std::size_t i = 0; i < total; ++i) EXPECT_EQ(owners[i], 1) << i << " of " << total << ", n " << n;
    }
}

fs::path fmt_path(const std::string& dataset, int i) {
  return fs::path("/nowhere") / dataset / ("scene" + std::to_string(i) + ".json");
}

std::vector<Dataset> fake_sets() {
  Dataset a{"alpha", {}, 3}, b{"beta", {}, -1};
  for (int i = 0; i < 7; ++i) a.scenes.push_back(fmt_path("alpha", i));
  for (int i = 0; i < 4; ++i) b.scenes.push_back(fmt_path("beta", i));
  return {a, b};
}

InstanceResult fake_result(const std::string& dataset, const std::string& file, const std::string& ranker,
                           std::mt19937& rng) {
  InstanceResult r;
  r.dataset = dataset, r.file = file, r.ranker = ranker;
  r.vertices = static_cast<int>(rng() % 300), r.objects = 2 + static_cast<int>(rng() % 3);
  r.outcome = static_cast<Outcome>(rng() % 5);
  r.reason = r.outcome == Outcome::solved ? "" : "why \"quoted\"";
  r.moves = static_cast<int>(rng() % 4);
  r.time_ms = (rng() % 100000) / 7.0;
  r.candidates = rng() % 5000, r.ranked = rng() % 500, r.backtracks = rng() % 50, r.tried = rng() % 9;
  r.checker_rejections = rng() % 2, r.recheck_ms = (rng() % 1000) / 3.0;
  return r;
}

bool same(const InstanceResult& a, const InstanceResult& b) {
  return a.dataset == b.dataset && a.file == b.file && a.ranker == b.ranker && a.vertices == b.vertices &&
         a.objects == b.objects && a.outcome == b.outcome && a.reason == b.reason && a.moves == b.moves &&
         a.time_ms == b.time_ms && a.candidates == b.candidates && a.ranked == b.ranked &&
         a.backtracks == b.backtracks && a.tried == b.tried && a.checker_rejections == b.checker_rejections &&
         a.recheck_ms == b.recheck_ms;
}

// Writes the N shard files of a made-up run (two rankers) into `dir`; `all` receives every result.
std::vector<fs::path> write_fake_shards(const fs::path& dir, int n, std::vector<std::vector<InstanceResult>>& all,
                                        const Json& options = {{"seed", 1}}) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto sets = fake_sets();
  const std::vector<std::string> rankers{"quality", "random"};
  const ShardRun run = make_shard_run(sets, rankers, options);
  std::mt19937 rng(7);
  all.assign(rankers.size(), {});
  for (std::size_t r = 0; r < rankers.size(); ++r)
    for (const auto& d : sets)
      for (const auto& p : d.scenes) all[r].push_back(fake_result(d.name, p.filename().string(), rankers[r], rng));
  std::vector<fs::path> files;
  for (int k = 1; k <= n; ++k) {
    std::vector<std::size_t> indices;
    (void)slice(sets, {k, n}, indices);
    std::vector<std::vector<InstanceResult>> mine(rankers.size());
    for (std::size_t r = 0; r < rankers.size(); ++r)
      for (std::size_t i : indices) mine[r].push_back(all[r][i]);
    files.push_back(dir / ("shard-" + std::to_string(k) + ".jsonl"));
    write_file_atomic(files.back(), shard_jsonl(run, {k, n}, indices, mine));
  }
  return files;
}

TEST(BenchShard, SliceKeepsRunIndicesAndDatasets) {
  const auto sets = fake_sets();
  std::vector<std::size_t> indices;
  const auto s = slice(sets, {2, 3}, indices);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].name, "alpha");
  EXPECT_EQ(s[0].expected_solved, 3);
  EXPECT_EQ(indices, (std::vector<std::size_t>{1, 4, 7, 10}));
  ASSERT_EQ(s[0].scenes.size(), 2u);  // alpha 1, 4
  EXPECT_EQ(s[0].scenes[1], sets[0].scenes[4]);
  ASSERT_EQ(s[1].scenes.size(), 2u);  // beta 0 (7), 3 (10)
  EXPECT_EQ(s[1].scenes[1], sets[1].scenes[3]);
}

TEST(BenchShard, MergeInAnyOrderGivesEveryRecordBack) {
  const fs::path dir = fs::path(JIG_TEST_TMP) / "shard_merge";
  std::vector<std::vector<InstanceResult>> all;
  auto files = write_fake_shards(dir, 4, all);
  std::reverse(files.begin(), files.end());
  const MergedRun m = merge_shards(files);
  EXPECT_EQ(m.run.total, 11u);
  EXPECT_EQ(m.run.dataset_names, (std::vector<std::string>{"alpha", "beta"}));
  EXPECT_EQ(m.run.dataset_expected, (std::vector<int>{3, -1}));
  ASSERT_EQ(m.by_ranker.size(), 2u);
  EXPECT_EQ(m.by_ranker[1].first, "random");
  for (std::size_t r = 0; r < 2; ++r) {
    ASSERT_EQ(m.by_ranker[r].second.size(), all[r].size());
    for (std::size_t i = 0; i < all[r].size(); ++i) EXPECT_TRUE(same(m.by_ranker[r].second[i], all[r][i])) << r << " " << i;
  }
  // Each record line is one JSON object read back by another parser (nlohmann, not the merge's reader).
  std::size_t lines = 0;
  for (const auto& f : files) {
    const std::string text = read_file(f);
    for (std::size_t p = 0, q; (q = text.find('\n', p)) != std::string::npos; p = q + 1, ++lines)
      EXPECT_TRUE(Json::parse(text.substr(p, q - p)).is_object());
  }
  EXPECT_EQ(lines, 4u + 2 * 11u);
}

TEST(BenchShard, MergeRefusesOverlapGapsAndForeignShardsNamingTheFile) {
  const fs::path dir = fs::path(JIG_TEST_TMP) / "shard_refuse";
  std::vector<std::vector<InstanceResult>> all;
  const auto f = write_fake_shards(dir, 3, all);
  const auto msg = [](std::vector<fs::path> files) { return message_of([&] { (void)merge_shards(files); }); };
  EXPECT_EQ(msg({f[0], f[1], f[1]}), f[1].string() + ": shard 2/3 given twice (also " + f[1].string() + ")");
  EXPECT_EQ(msg({f[0], f[2]}), "bench merge: shard 2/3 missing (given: " + f[0].string() + ", " + f[2].string() + ")");
  EXPECT_EQ(msg({}), "bench merge: no shard files given");
  // Another run: other options, or another N.
  std::vector<std::vector<InstanceResult>> other;
  const auto g = write_fake_shards(dir / "other", 3, other, {{"seed", 2}});
  EXPECT_EQ(msg({f[0], g[1], f[2]}), g[1].string() + ": not a shard of the same run as " + f[0].string() +
                                         " (field 'options' differs)");
  const auto h = write_fake_shards(dir / "four", 4, other);
  EXPECT_EQ(msg({f[0], h[1]}), h[1].string() + ": shard 2/4 is not one of the 3 shards of " + f[0].string());
  // A truncated file (last line lost), a record moved into another shard, not a shard, not JSON.
  std::string text = read_file(f[1]);
  text.erase(text.rfind('\n', text.size() - 2) + 1);
  write_file_atomic(dir / "cut.jsonl", text);
  EXPECT_EQ(msg({f[0], dir / "cut.jsonl", f[2]}),
            (dir / "cut.jsonl").string() + ": 7 records, shard 2/3 of 11 instances needs 8 (a truncated file?)");
  text = read_file(f[1]);
  const auto at = text.find("\"index\":1,");  // keys are written sorted: index is not the last
  ASSERT_NE(at, std::string::npos);
  write_file_atomic(dir / "moved.jsonl", text.replace(at, 10, "\"index\":2,"));
  EXPECT_EQ(msg({dir / "moved.jsonl"}),
            (dir / "moved.jsonl").string() + ":2: instance 2 does not belong to shard 2/3 of 11 instances");
  write_file_atomic(dir / "run.json", "{\"summary\": {}, \"instances\": []}\n");
  EXPECT_EQ(msg({dir / "run.json"}), (dir / "run.json").string() +
                                         ":1: not a shard file of `jig bench --shard K/N` (first line has no "
                                         "\"format\": \"jig-bench-shard/1\")");
  write_file_atomic(dir / "junk.jsonl", read_file(f[0]) + "{oops\n");
  EXPECT_EQ(msg({dir / "junk.jsonl"}), (dir / "junk.jsonl").string() + ":10: not JSON (a shard file holds one JSON object per line)");
  write_file_atomic(dir / "empty.jsonl", "");
  EXPECT_EQ(msg({dir / "empty.jsonl"}), (dir / "empty.jsonl").string() + ": empty (not a shard file)");
}

int run(const std::string& cmd) {
  const int status = std::system((cmd + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
std::string output(const std::string& cmd) {
  FILE* f = popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  char buf[512];
  while (fgets(buf, sizeof buf, f)) out += buf;
  pclose(f);
  return out;
}

// The real command: 3 shards of 4 regression scenes (2, 1, 1), merged, against one run of
// the same 4 (every field but the wall times; summary counts).
TEST(BenchShard, CommandShardsMergedEqualOneRun) {
  const fs::path dir = fs::path(JIG_TEST_TMP) / "shard_cmd";
  fs::remove_all(dir);
  fs::create_directories(dir / "set");
  std::vector<fs::path> scenes;
  for (const auto& e : fs::directory_iterator(fs::path(JIG_DATASETS) / "regression"))
    if (e.path().extension() == ".json" && e.path().filename() != "expected.json" && e.path().filename() != "manifest.json")
      scenes.push_back(e.path());
  std::sort(scenes.begin(), scenes.end());
  ASSERT_GE(scenes.size(), 5u);
  for (int i = 0; i < 4; ++i) fs::copy_file(scenes[static_cast<std::size_t>(i) * 7], dir / "set" / scenes[static_cast<std::size_t>(i) * 7].filename());
  // More than there are: one run fails it (exit 1); a shard does not apply it (a third of the set); the merge does.
  write_file_atomic(dir / "set" / "expected.json", "{\"solved\": 5}");
  const std::string jig = JIG_BINARY, set = (dir / "set").string();
  ASSERT_EQ(run(jig + " bench " + set + " --json " + (dir / "one.json").string()), 1);
  std::string shards;
  for (int k = 1; k <= 3; ++k) {
    const std::string f = (dir / ("s" + std::to_string(k) + ".jsonl")).string();
    ASSERT_EQ(run(jig + " bench " + set + " --shard " + std::to_string(k) + "/3 --json " + f), 0) << k;
    shards += " " + f;
  }
  const std::string merge = jig + " bench merge" + shards + " --json " + (dir / "merged.json").string() + " --plots " +
                            (dir / "plots").string();
  ASSERT_EQ(run(merge), 1);
  EXPECT_TRUE(fs::exists(dir / "plots" / "solve_rate.svg"));
  const Json one = Json::parse(read_file(dir / "one.json")), merged = Json::parse(read_file(dir / "merged.json"));
  ASSERT_EQ(one["instances"].size(), 4u);
  ASSERT_EQ(merged["instances"].size(), 4u);
  for (std::size_t i = 0; i < 4; ++i)
    for (const char* k : {"dataset", "file", "ranker", "vertices", "objects", "status", "reason", "moves", "candidates",
                          "ranked", "backtracks", "tried", "checker_rejections"})
      EXPECT_EQ(one["instances"][i][k], merged["instances"][i][k]) << i << " " << k;
  for (const char* k : {"instances", "solved", "infeasible", "invalid", "timeouts", "errors"})
    EXPECT_EQ(one["summary"][k], merged["summary"][k]) << k;
  EXPECT_EQ(one["summary"]["datasets"][0]["solved"], merged["summary"]["datasets"][0]["solved"]);
  const int solved = one["summary"]["solved"];
  EXPECT_NE(output(merge).find(fmt::format("REGRESSION: set: {} solved, expected at least 5", solved)), std::string::npos);
  // Bad input: one line naming the file, exit 2.
  EXPECT_EQ(run(jig + " bench merge " + (dir / "s1.jsonl").string() + " " + (dir / "s3.jsonl").string()), 2);
  EXPECT_EQ(output(jig + " bench merge " + (dir / "s1.jsonl").string() + " " + (dir / "s3.jsonl").string()),
            "jig: bench merge: shard 2/3 missing (given: " + (dir / "s1.jsonl").string() + ", " + (dir / "s3.jsonl").string() + ")\n");
  EXPECT_EQ(output(jig + " bench merge " + (dir / "s1.jsonl").string() + " " + (dir / "s1.jsonl").string()),
            "jig: " + (dir / "s1.jsonl").string() + ": shard 1/3 given twice (also " + (dir / "s1.jsonl").string() + ")\n");
  EXPECT_EQ(output(jig + " bench " + set + " --shard 4/3 --json " + (dir / "y.jsonl").string()),
            "jig: --shard: '4/3' is not K/N with 1 <= K <= N (e.g. 1/4)\n");
  EXPECT_EQ(run(jig + " bench " + set + " --shard 1/3"), 2);
}

}  // namespace
}  // namespace jig::bench
