// The `jig` command (../shared/spec/cli.md). Errors become one line on stderr
// and the exit code of the spec: 2 bad input or usage, 3 device failure.
#include <fmt/core.h>

#include <exception>
#include <memory>
#include <vector>

#include "command.hpp"
#include "jig/arm/error.hpp"
#include "jig/core/error.hpp"

namespace jig::app {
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
}  // namespace jig::app

int main(int argc, char** argv) {
  using namespace jig::app;
  CLI::App app{"jig: plans assemblies of flat objects against a support, and runs them on an AX-12 arm"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "jig 0.1.0");
  std::vector<std::pair<CLI::App*, Runner>> runners;
  for (const auto& entry : registry()) {
    CLI::App* sub = app.add_subcommand(entry.name, entry.description);
    runners.emplace_back(sub, entry.setup(*sub));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    fmt::print(stderr, "jig: {} (see jig --help)\n", e.what());
    return 2;
  }
  try {
    for (auto& [sub, run] : runners) {
      if (sub->parsed()) return run();
    }
    return 2;
  } catch (const jig::InputError& e) {
    fmt::print(stderr, "jig: {}\n", e.what());
    return 2;
  } catch (const jig::arm::DeviceError& e) {
    fmt::print(stderr, "jig: device failure: {}\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    // Every expected failure is an InputError or DeviceError: anything else is
    // a bug (spec: "any other code is a bug"); say so rather than crash.
    fmt::print(stderr, "jig: internal error (a bug, please report it): {}\n", e.what());
    return 4;
  }
}
