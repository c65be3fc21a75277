#include "ui.hpp"

#include <unistd.h>

#include <cstdlib>
#include <cstring>

namespace jig::app {
namespace {
Verbosity g_verbosity = Verbosity::normal;
}

void set_verbosity(Verbosity v) { g_verbosity = v; }
Verbosity verbosity() { return g_verbosity; }

bool stderr_is_tty() { return ::isatty(fileno(stderr)) == 1; }

bool colour_enabled() {
  const char* no = std::getenv("NO_COLOR");
  if (no && *no) return false;  // no-color.org: set and not empty
  const char* term = std::getenv("TERM");
  if (term && std::strcmp(term, "dumb") == 0) return false;
  return stderr_is_tty();
}

std::string paint(const std::string& text, Colour c) {
  if (!colour_enabled()) return text;
  const char* code = c == Colour::red ? "31" : c == Colour::green ? "32" : c == Colour::yellow ? "33" : "1";
  return fmt::format("\x1b[{}m{}\x1b[0m", code, text);
}

double line_interval_s() {
  static const double s = [] {
    const char* e = std::getenv("JIG_PROGRESS_INTERVAL");
    if (!e || !*e) return 2.0;
    char* end = nullptr;
    const double v = std::strtod(e, &end);
    return end && *end == 0 && v >= 0 && v <= 3600 ? v : 2.0;
  }();
  return s;
}

Progress::Progress(std::string what) : what_(std::move(what)), start_(std::chrono::steady_clock::now()) {}

void Progress::update(std::size_t done, std::size_t total) {
  if (verbosity() == Verbosity::quiet) return;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (stderr_is_tty()) {
    const std::size_t width = 30;
    const std::size_t fill = total ? width * done / total : width;
    fmt::print(stderr, "\r\x1b[K[{}{}] {}/{} {} ({:.1f} s)", std::string(fill, '#'), std::string(width - fill, '-'), done,
               total, what_, s);
    open_ = true;
    if (done >= total) finish();
    std::fflush(stderr);
    return;
  }
  // A log: a line when a further tenth is done and the interval has passed
  // since the last line (a quick run writes none), and the last once any was.
  const std::size_t decile = total ? done * 10 / total : 10;
  const auto now = std::chrono::steady_clock::now();
  const bool due = std::chrono::duration<double>(now - (started_ ? last_line_ : start_)).count() >= line_interval_s();
  if (done >= total ? started_ : decile > last_decile_ && due) {
    fmt::print(stderr, "{}/{} {} ({:.1f} s)\n", done, total, what_, s);
    last_decile_ = decile;
    last_line_ = now;
    started_ = true;
  }
}

void Progress::finish() {
  if (open_) fmt::print(stderr, "\n");
  open_ = false;
}

void Status::show(const std::string& line) {
  if (verbosity() == Verbosity::quiet || !stderr_is_tty()) return;
  fmt::print(stderr, "\r\x1b[K{}", line);
  std::fflush(stderr);
  open_ = true;
}

void Status::clear() {
  if (open_) fmt::print(stderr, "\r\x1b[K");
  open_ = false;
}

}  // namespace jig::app
