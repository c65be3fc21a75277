// The `jig` command (../shared/spec/cli.md). Errors become one line on stderr
// and the exit code of the spec: 2 bad input or usage, 3 device failure.
#include <fmt/core.h>

#include <algorithm>
#include <csignal>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <vector>

#include "command.hpp"
#include "jig/arm/error.hpp"
#include "jig/core/error.hpp"
#include "ui.hpp"

namespace jig::app {
extern const char* const kCommit;  // generated at build time (cmake/JigVersion.cmake)

namespace {
struct Entry {
  std::string name, description;
  Setup setup;
};
std::vector<Entry>& registry() {
  static std::vector<Entry> entries;
  return entries;
}
}  // namespace

bool add_command(std::string name, std::string description, Setup setup) {
  registry().push_back({std::move(name), std::move(description), std::move(setup)});
  return true;
}

std::string version_line() { return fmt::format("jig {} (commit {})", JIG_VERSION, kCommit); }

namespace {
// Standard output is where `--json` and `-o -` go: a failed write there (a
// full disk, a closed pipe) must not end in exit 0. Returns `rc`, or 2 after
// printing one line when stdout could not be written.
int finish_stdout(int rc) {
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    fmt::print(stderr, "jig: stdout: write failed ({})\n", std::strerror(errno));
    return rc == 0 || rc == 1 ? 2 : rc;
  }
  return rc;
}

// Edit distance (insert, delete, substitute, swap of neighbours) for "did you
// mean": CLI11 2.1 has no suggestions of its own.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}
}  // namespace

// The closest subcommand names of `app` to `word` (distance at most 2, or a prefix).
std::vector<std::string> suggestions(const CLI::App& app, const std::string& word) {
  std::vector<std::pair<std::size_t, std::string>> scored;
  for (const CLI::App* sub : app.get_subcommands({})) {
    const std::string& name = sub->get_name();
    const std::size_t d = edit_distance(word, name);
    if (d <= 2 || (word.size() >= 2 && name.rfind(word, 0) == 0)) scored.emplace_back(d, name);
  }
  std::sort(scored.begin(), scored.end());
  std::vector<std::string> out;
  for (const auto& [d, n] : scored) out.push_back(n);
  return out;
}

namespace {
// After a parse error: the first word (not an option) that names no
// subcommand of a command that needs one, with the command path; empty when
// the error is about something else.
struct Unknown {
  std::string word, path;
  const CLI::App* at = nullptr;
};
Unknown unknown_subcommand(const CLI::App& app, const std::vector<std::string>& args) {
  const CLI::App* node = &app;
  std::string path = "jig";
  for (const std::string& a : args) {
    if (a.empty() || a[0] == '-') continue;
    if (node->get_subcommands({}).empty()) return {};
    const CLI::App* next = nullptr;
    for (const CLI::App* s : node->get_subcommands({}))
      if (s->check_name(a)) next = s;
    if (!next) {
      if (node->get_require_subcommand_min() == 0) return {};
      return {a, path, node};
    }
    node = next;
    path += " " + next->get_name();
  }
  return {};
}
}  // namespace

}  // namespace jig::app

int main(int argc, char** argv) {
  // A closed pipe on stdout is a write error (EPIPE, reported), not a signal.
  std::signal(SIGPIPE, SIG_IGN);
  using namespace jig::app;
  std::vector<std::string> args(argv + 1, argv + argc);
  // `jig help [COMMAND...]` is `jig [COMMAND...] --help`.
  if (!args.empty() && args[0] == "help") {
    args.erase(args.begin());
    args.push_back("--help");
  }
  CLI::App app{"jig: plans assemblies of flat objects against a support, and runs them on an AX-12 arm"};
  app.name("jig");
  app.require_subcommand(1);
  // -q/-v are global and may also follow the subcommand (`jig plan S -o P -q`).
  app.fallthrough();
  app.set_version_flag("--version", version_line());
  bool quiet = false, verbose = false;
  app.add_flag("-q,--quiet", quiet, "Only errors and warnings on stderr (no progress, no summaries)");
  app.add_flag("-v,--verbose", verbose, "More detail on stderr");
  app.footer(
      "`jig help COMMAND` or `jig COMMAND --help` for one command; `jig completion bash|zsh` for shell completion; "
      "`jig man` for the manual page.\n`-` as a file argument is stdin or stdout. --json prints one JSON object on stdout.\n"
      "Exit codes: 0 success, 1 a negative answer (infeasible, invalid, check failed), 2 bad input or usage, "
      "3 device or bus failure, 130 interrupted.\nNO_COLOR (set, non-empty) turns colour off.");
  std::vector<std::pair<CLI::App*, Runner>> runners;
  for (const auto& entry : registry()) {
    CLI::App* sub = app.add_subcommand(entry.name, entry.description);
    runners.emplace_back(sub, entry.setup(*sub));
  }
  try {
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
    app.parse(reversed);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    const Unknown u = unknown_subcommand(app, args);
    if (u.at) {
      const auto near = suggestions(*u.at, u.word);
      std::string hint;
      for (std::size_t i = 0; i < near.size() && i < 3; ++i)
        hint += fmt::format("{}'{}'", i == 0 ? "; did you mean " : " or ", near[i]);
      if (!hint.empty()) hint += "?";
      fmt::print(stderr, "jig: unknown subcommand '{}' for '{}'{} (see {} --help)\n", u.word, u.path, hint, u.path);
      return 2;
    }
    // The help to see is the deepest command named on the line.
    std::string path = "jig";
    const CLI::App* node = &app;
    for (const std::string& a : args)
      for (const CLI::App* s : node->get_subcommands({}))
        if (s->check_name(a)) {
          node = s, path += " " + s->get_name();
          break;
        }
    if (args.empty())
      fmt::print(stderr, "jig: a command is required, one of:{} (see jig --help)\n", [&] {
        std::string names;
        for (const CLI::App* s : app.get_subcommands({})) names += " " + s->get_name();
        return names;
      }());
    else
      fmt::print(stderr, "jig: {} (see {} --help)\n", e.what(), path);
    return 2;
  }
  set_verbosity(quiet ? Verbosity::quiet : verbose ? Verbosity::verbose : Verbosity::normal);
  try {
    for (auto& [sub, run] : runners) {
      if (sub->parsed()) return finish_stdout(run());
    }
    return 2;
  } catch (const jig::InputError& e) {
    fmt::print(stderr, "jig: {}\n", e.what());
    return 2;
  } catch (const jig::arm::DeviceError& e) {
    fmt::print(stderr, "jig: {}: {}\n", paint("device failure", Colour::red), e.what());
    return 3;
  } catch (const std::exception& e) {
    // Every expected failure is an InputError or DeviceError: anything else is
    // a bug (spec: "any other code is a bug"); say so rather than crash.
    fmt::print(stderr, "jig: internal error (a bug, please report it): {}\n", e.what());
    return 4;
  }
}
