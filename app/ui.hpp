#pragma once
// How the `jig` command talks to a person on stderr (cli.md: human text and
// progress go to stderr, machine output to stdout):
//   - verbosity from the global -q/--quiet and -v/--verbose: info() lines are
//     dropped with -q, detail() lines shown only with -v; errors and warnings
//     are always printed by their callers;
//   - colour only on a terminal, never when NO_COLOR is set (any value,
//     https://no-color.org) or TERM=dumb;
//   - Progress: a line redrawn in place ("\r") only on a terminal; on a pipe
//     or a file, plain lines at every further 10% once JIG_PROGRESS_INTERVAL
//     seconds (default 2) have passed since the last one (so a quick run
//     writes none), and none with -q.
#include <fmt/core.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace jig::app {

enum class Verbosity { quiet, normal, verbose };

// Set once by main after parsing the global flags.
void set_verbosity(Verbosity v);
Verbosity verbosity();

// True when stderr is a terminal (the place for redrawn progress and colour).
bool stderr_is_tty();
// True when colour codes may be written to stderr: a terminal, NO_COLOR unset, TERM not "dumb".
bool colour_enabled();

enum class Colour { red, green, yellow, bold };
// `text` wrapped in the ANSI codes of `c` when colour_enabled(), else unchanged.
std::string paint(const std::string& text, Colour c);

// A line of human text on stderr, unless -q.
template <class... A>
void info(fmt::format_string<A...> f, A&&... a) {
  if (verbosity() != Verbosity::quiet) fmt::print(stderr, f, std::forward<A>(a)...);
}
// A line shown only with -v.
template <class... A>
void detail(fmt::format_string<A...> f, A&&... a) {
  if (verbosity() == Verbosity::verbose) fmt::print(stderr, f, std::forward<A>(a)...);
}

// Seconds between plain progress lines off a terminal: JIG_PROGRESS_INTERVAL, default 2.
double line_interval_s();

// Progress of `total` steps. On a terminal: "[#####-----] 3/10 what (1.2 s)"
// redrawn in place, ended with a newline at the last step or by finish(); on
// anything else: "3/10 what (1.2 s)" as a plain line when a further 10% is
// done and line_interval_s() has passed (and the last, once a line was
// written). Nothing with -q.
class Progress {
 public:
  explicit Progress(std::string what);
  // Precondition: done <= total.
  void update(std::size_t done, std::size_t total);
  // Ends a redrawn line (a terminal) if one is open.
  void finish();
  ~Progress() { finish(); }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

 private:
  std::string what_;
  std::chrono::steady_clock::time_point start_, last_line_;
  bool open_ = false;
  std::size_t last_decile_ = 0;
  bool started_ = false;
};

// A status line redrawn in place on a terminal (nothing elsewhere, nothing
// with -q): for work without a known total, e.g. "planning: 4.2 s".
class Status {
 public:
  void show(const std::string& line);
  void clear();  // erases the line (so that the next output starts clean)
  ~Status() { clear(); }

 private:
  bool open_ = false;
};

}  // namespace jig::app
