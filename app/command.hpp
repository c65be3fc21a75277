#pragma once
// Subcommand registry: each app/cmd_*.cpp registers its subcommand with a
// static `add_command(...)`, so modules add commands without touching main.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace jig::app {

// Runs the parsed subcommand; returns the exit code (cli.md: 0, 1, 2, 3).
using Runner = std::function<int()>;
// Declares options on `sub` (bound to state the runner owns) and returns the runner.
using Setup = std::function<Runner(CLI::App& sub)>;

// Registers a subcommand. Returns true (for use in a static initialiser).
bool add_command(std::string name, std::string description, Setup setup);

}  // namespace jig::app
