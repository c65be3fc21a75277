#pragma once
// Sharded benchmark runs (`jig bench --shard K/N`, `jig bench merge`).
// The instance list (datasets in command-line order, scenes sorted within each)
// is numbered 0..T-1; shard K of N (K in 1..N) takes the instances i with
// i mod N == K - 1. A shard file is JSON Lines: a header line, then one record
// per (ranker, instance), the same record as `jig bench --json`'s "instances"
// plus "index". Merging checks that the shards come from one run (same header
// apart from "shard") and partition the list exactly.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "jig/bench/run.hpp"

namespace jig::bench {

inline constexpr const char* kShardFormat = "jig-bench-shard/1";

struct ShardSpec {
  int k = 1, n = 1;  // shard k of n, 1 <= k <= n
};
// "K/N" with 1 <= K <= N <= 100000. Throws InputError naming the text.
ShardSpec parse_shard(const std::string& text);
// Whether instance `index` (0-based, in run order) belongs to shard `s`.
bool in_shard(std::size_t index, const ShardSpec& s);
// How many of `total` instances shard `s` holds.
std::size_t shard_size(std::size_t total, const ShardSpec& s);

// What identifies the run a shard belongs to (everything in the header but the shard).
struct ShardRun {
  std::size_t total = 0;                 // instances in the whole list
  std::string list_hash;                 // FNV-1a 64 (hex) of "dataset/file\n" over the whole list
  std::vector<std::string> dataset_names;
  std::vector<int> dataset_instances;    // whole list, per dataset
  std::vector<int> dataset_expected;     // expected_solved per dataset (-1: none)
  std::vector<std::string> rankers;      // the first is the one reported
  nlohmann::json options;                // planner options (seed, time limit, ...) and min_solved
};

// The header of a run over `datasets` (whole list, before slicing).
ShardRun make_shard_run(const std::vector<Dataset>& datasets, const std::vector<std::string>& rankers,
                        nlohmann::json options);
// `datasets` with only the scenes of shard `s` left (names and expected counts kept); `indices`
// receives the run index of each kept scene, in order.
std::vector<Dataset> slice(const std::vector<Dataset>& datasets, const ShardSpec& s, std::vector<std::size_t>& indices);

// The shard file's text: the header line, then for each ranker (in run.rankers order) one
// line per result, `results[r][j]` being instance `indices[j]`.
std::string shard_jsonl(const ShardRun& run, const ShardSpec& s, const std::vector<std::size_t>& indices,
                        const std::vector<std::vector<InstanceResult>>& results);

// One instance record as JSON (the "instances" entries of results_json) and back.
nlohmann::json record_json(const InstanceResult& r);
// Throws InputError naming `where` and the field when a field is missing or of the wrong type.
InstanceResult record_from_json(const nlohmann::json& j, const std::string& where);

struct MergedRun {
  ShardRun run;
  // Per ranker (run.rankers order), every instance in run order.
  std::vector<std::pair<std::string, std::vector<InstanceResult>>> by_ranker;
};
// Reads and merges shard files. Throws InputError (one line naming the file) when a
// file is unreadable or not a shard, is from another run than the first, repeats a
// shard, or holds records outside its shard, duplicated or missing; and when a shard
// of 1..N is missing (naming the files given).
MergedRun merge_shards(const std::vector<std::filesystem::path>& files);

}  // namespace jig::bench
