// Sharded benchmark runs (shard.hpp).
#include "jig/bench/shard.hpp"

#include <fmt/core.h>

#include <map>
#include <set>
#include <sstream>

#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"

namespace jig::bench {

namespace fs = std::filesystem;
using Json = nlohmann::json;

ShardSpec parse_shard(const std::string& text) {
  const auto bad = [&] {
    return InputError(fmt::format("--shard: '{}' is not K/N with 1 <= K <= N (e.g. 1/4)", text));
  };
  const auto slash = text.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == text.size()) throw bad();
  const auto number = [&](const std::string& s) {
    if (s.size() > 6 || s.find_first_not_of("0123456789") != std::string::npos) throw bad();
    return std::stoi(s);
  };
  ShardSpec s{number(text.substr(0, slash)), number(text.substr(slash + 1))};
  if (s.n < 1 || s.n > 100000 || s.k < 1 || s.k > s.n) throw bad();
  return s;
}

bool in_shard(std::size_t index, const ShardSpec& s) {
  return index % static_cast<std::size_t>(s.n) == static_cast<std::size_t>(s.k - 1);
}

std::size_t shard_size(std::size_t total, const ShardSpec& s) {
  const auto n = static_cast<std::size_t>(s.n), k = static_cast<std::size_t>(s.k - 1);
  return total / n + (k < total % n ? 1 : 0);
}

ShardRun make_shard_run(const std::vector<Dataset>& datasets, const std::vector<std::string>& rankers, Json options) {
  ShardRun run;
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a 64
  for (const Dataset& d : datasets) {
    run.dataset_names.push_back(d.name);
    run.dataset_instances.push_back(static_cast<int>(d.scenes.size()));
    run.dataset_expected.push_back(d.expected_solved);
    for (const fs::path& p : d.scenes) {
      for (const char c : d.name + "/" + p.filename().string() + "\n") h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
      ++run.total;
    }
  }
  run.list_hash = fmt::format("{:016x}", h);
  run.rankers = rankers;
  run.options = std::move(options);
  return run;
}

std::vector<Dataset> slice(const std::vector<Dataset>& datasets, const ShardSpec& s, std::vector<std::size_t>& indices) {
  std::vector<Dataset> out;
  indices.clear();
  std::size_t i = 0;
  for (const Dataset& d : datasets) {
    Dataset mine{d.name, {}, d.expected_solved};
    for (const fs::path& p : d.scenes) {
      if (in_shard(i, s)) mine.scenes.push_back(p), indices.push_back(i);
      ++i;
    }
    out.push_back(std::move(mine));
  }
  return out;
}

Json record_json(const InstanceResult& r) {
  return {{"dataset", r.dataset},
          {"file", r.file},
          {"ranker", r.ranker},
          {"vertices", r.vertices},
          {"objects", r.objects},
          {"status", to_string(r.outcome)},
          {"reason", r.reason},
          {"moves", r.moves},
          {"time_ms", r.time_ms},
          {"candidates", r.candidates},
          {"ranked", r.ranked},
          {"backtracks", r.backtracks},
          {"tried", r.tried},
          {"checker_rejections", r.checker_rejections},
          {"recheck_ms", r.recheck_ms},
          {"physical", r.physical},
          {"physics_failure", r.physics_failure},
          {"physics_rate", r.physics_rate},
          {"replay_ms", r.replay_ms}};
}

namespace {
template <class T>
T field(const Json& j, const char* key, const std::string& where) {
  if (!j.contains(key)) throw InputError(fmt::format("{}: field '{}' is missing", where, key));
  const Json& v = j[key];
  if constexpr (std::is_same_v<T, std::string>) {
    if (!v.is_string()) throw InputError(fmt::format("{}: field '{}' must be a string", where, key));
  } else if constexpr (std::is_integral_v<T>) {
    if (!v.is_number_integer()) throw InputError(fmt::format("{}: field '{}' must be an integer", where, key));
  } else {
    if (!v.is_number()) throw InputError(fmt::format("{}: field '{}' must be a number", where, key));
  }
  return v.get<T>();
}

Json header_json(const ShardRun& run, const ShardSpec& s) {
  Json datasets = Json::array();
  for (std::size_t d = 0; d < run.dataset_names.size(); ++d)
    datasets.push_back({{"name", run.dataset_names[d]},
                        {"instances", run.dataset_instances[d]},
                        {"expected_solved", run.dataset_expected[d]}});
  return {{"format", kShardFormat},
          {"shard", {s.k, s.n}},
          {"instances", run.total},
          {"list_hash", run.list_hash},
          {"datasets", datasets},
          {"rankers", run.rankers},
          {"options", run.options}};
}
}  // namespace

InstanceResult record_from_json(const Json& j, const std::string& where) {
  if (!j.is_object()) throw InputError(fmt::format("{}: a record must be a JSON object", where));
  InstanceResult r;
  r.dataset = field<std::string>(j, "dataset", where);
  r.file = field<std::string>(j, "file", where);
  r.ranker = field<std::string>(j, "ranker", where);
  r.vertices = field<int>(j, "vertices", where);
  r.objects = field<int>(j, "objects", where);
  const std::string status = field<std::string>(j, "status", where);
  bool known = false;
  for (Outcome o : {Outcome::solved, Outcome::infeasible, Outcome::invalid, Outcome::timeout, Outcome::error})
    if (status == to_string(o)) r.outcome = o, known = true;
  if (!known) throw InputError(fmt::format("{}: field 'status': unknown status '{}'", where, status));
  r.reason = field<std::string>(j, "reason", where);
  r.moves = field<int>(j, "moves", where);
  r.time_ms = field<double>(j, "time_ms", where);
  r.candidates = field<long long>(j, "candidates", where);
  r.ranked = field<long long>(j, "ranked", where);
  r.backtracks = field<long long>(j, "backtracks", where);
  r.tried = field<long long>(j, "tried", where);
  r.checker_rejections = field<long long>(j, "checker_rejections", where);
  r.recheck_ms = field<double>(j, "recheck_ms", where);
  // Physics (jig bench --physics): optional, shards written without it have none.
  if (j.contains("physical")) {
    r.physical = field<int>(j, "physical", where);
    r.physics_failure = field<std::string>(j, "physics_failure", where);
    r.physics_rate = field<double>(j, "physics_rate", where);
    r.replay_ms = field<double>(j, "replay_ms", where);
  }
  return r;
}

std::string shard_jsonl(const ShardRun& run, const ShardSpec& s, const std::vector<std::size_t>& indices,
                        const std::vector<std::vector<InstanceResult>>& results) {
  // File names are bytes: one that is not UTF-8 is written with U+FFFD.
  const auto line = [](const Json& j) { return j.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n"; };
  std::string out = line(header_json(run, s));
  for (const auto& rs : results)
    for (std::size_t j = 0; j < rs.size() && j < indices.size(); ++j) {
      Json rec = record_json(rs[j]);
      rec["index"] = indices[j];
      out += line(rec);
    }
  return out;
}

namespace {
struct ShardFile {
  fs::path path;
  ShardSpec spec;
  Json header;  // without "shard"
  ShardRun run;
  std::vector<std::pair<std::size_t, InstanceResult>> records;
};

ShardFile read_shard(const fs::path& path) {
  ShardFile f;
  f.path = path;
  const std::string name = display_name(path);
  std::istringstream in(read_file(path));
  std::string text;
  int line_no = 0;
  while (std::getline(in, text)) {
    ++line_no;
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = fmt::format("{}:{}", name, line_no);
    const Json j = Json::parse(text, nullptr, false);
    if (j.is_discarded()) throw InputError(fmt::format("{}: not JSON (a shard file holds one JSON object per line)", where));
    if (f.header.is_null()) {
      if (!j.is_object() || !j.contains("format") || j["format"] != kShardFormat)
        throw InputError(fmt::format("{}: not a shard file of `jig bench --shard K/N` (first line has no \"format\": \"{}\")",
                                     where, kShardFormat));
      const Json& s = j.contains("shard") ? j["shard"] : Json();
      if (!s.is_array() || s.size() != 2 || !s[0].is_number_integer() || !s[1].is_number_integer())
        throw InputError(fmt::format("{}: field 'shard' must be [K, N]", where));
      f.spec = parse_shard(fmt::format("{}/{}", s[0].get<long long>(), s[1].get<long long>()));
      f.header = j;
      f.header.erase("shard");
      f.run.total = field<std::size_t>(j, "instances", where);
      f.run.list_hash = field<std::string>(j, "list_hash", where);
      if (!j.contains("datasets") || !j["datasets"].is_array()) throw InputError(fmt::format("{}: field 'datasets' must be an array", where));
      for (const Json& d : j["datasets"]) {
        f.run.dataset_names.push_back(field<std::string>(d, "name", where + ": datasets"));
        f.run.dataset_instances.push_back(field<int>(d, "instances", where + ": datasets"));
        f.run.dataset_expected.push_back(field<int>(d, "expected_solved", where + ": datasets"));
      }
      if (!j.contains("rankers") || !j["rankers"].is_array() || j["rankers"].empty())
        throw InputError(fmt::format("{}: field 'rankers' must be a non-empty array", where));
      for (const Json& r : j["rankers"]) {
        if (!r.is_string()) throw InputError(fmt::format("{}: field 'rankers' must hold strings", where));
        f.run.rankers.push_back(r.get<std::string>());
      }
      f.run.options = j.contains("options") ? j["options"] : Json::object();
      continue;
    }
    const auto index = field<std::size_t>(j, "index", where);
    f.records.emplace_back(index, record_from_json(j, where));
    if (index >= f.run.total || !in_shard(index, f.spec))
      throw InputError(fmt::format("{}: instance {} does not belong to shard {}/{} of {} instances", where, index,
                                   f.spec.k, f.spec.n, f.run.total));
  }
  if (f.header.is_null()) throw InputError(fmt::format("{}: empty (not a shard file)", name));
  return f;
}
}  // namespace

MergedRun merge_shards(const std::vector<fs::path>& files) {
  if (files.empty()) throw InputError("bench merge: no shard files given");
  std::vector<ShardFile> shards;
  std::map<int, std::string> seen;  // k -> file
  for (const fs::path& p : files) {
    ShardFile f = read_shard(p);
    const std::string name = display_name(p);
    if (!shards.empty()) {
      const ShardFile& first = shards.front();
      if (f.spec.n != first.spec.n)
        throw InputError(fmt::format("{}: shard {}/{} is not one of the {} shards of {}", name, f.spec.k, f.spec.n,
                                     first.spec.n, display_name(first.path)));
      for (auto it = first.header.begin(); it != first.header.end(); ++it)
        if (!f.header.contains(it.key()) || f.header[it.key()] != it.value())
          throw InputError(fmt::format("{}: not a shard of the same run as {} (field '{}' differs)", name,
                                       display_name(first.path), it.key()));
    }
    if (const auto it = seen.find(f.spec.k); it != seen.end())
      throw InputError(fmt::format("{}: shard {}/{} given twice (also {})", name, f.spec.k, f.spec.n, it->second));
    seen[f.spec.k] = name;
    // Every (ranker, index) of the shard exactly once.
    std::set<std::pair<std::string, std::size_t>> have;
    for (const auto& [i, r] : f.records) {
      if (std::find(f.run.rankers.begin(), f.run.rankers.end(), r.ranker) == f.run.rankers.end())
        throw InputError(fmt::format("{}: instance {} has ranker '{}', not one of the header's", name, i, r.ranker));
      if (!have.emplace(r.ranker, i).second)
        throw InputError(fmt::format("{}: instance {} (ranker {}) appears twice", name, i, r.ranker));
    }
    const std::size_t expected = shard_size(f.run.total, f.spec) * f.run.rankers.size();
    if (have.size() != expected)
      throw InputError(fmt::format("{}: {} records, shard {}/{} of {} instances needs {} (a truncated file?)", name,
                                   have.size(), f.spec.k, f.spec.n, f.run.total, expected));
    shards.push_back(std::move(f));
  }
  const int n = shards.front().spec.n;
  std::string missing;
  for (int k = 1; k <= n; ++k)
    if (!seen.count(k)) missing += fmt::format("{}{}/{}", missing.empty() ? "" : ", ", k, n);
  if (!missing.empty()) {
    std::string given;
    for (const auto& [k, name] : seen) given += (given.empty() ? "" : ", ") + name;
    throw InputError(fmt::format("bench merge: shard {} missing (given: {})", missing, given));
  }
  MergedRun m;
  m.run = shards.front().run;
  for (const std::string& ranker : m.run.rankers) {
    std::vector<InstanceResult> all(m.run.total);
    for (const ShardFile& f : shards)
      for (const auto& [i, r] : f.records)
        if (r.ranker == ranker) all[i] = r;
    m.by_ranker.emplace_back(ranker, std::move(all));
  }
  return m;
}

}  // namespace jig::bench
