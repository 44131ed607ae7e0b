#include "cli/progress.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <fmt/format.h>

namespace slidewave::cli {

namespace {

int terminal_columns(int fd) {
  winsize size{};
  if (ioctl(fd, TIOCGWINSZ, &size) == 0 && size.ws_col >= 20) return size.ws_col;
  return 80;
}

}  // namespace

double ProgressReporter::steady_seconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

ProgressReporter ProgressReporter::on_stderr(ProgressMode mode, std::string label) {
  Settings settings;
  settings.mode = mode;
  settings.stream_is_terminal = isatty(STDERR_FILENO) != 0;
  settings.width = terminal_columns(STDERR_FILENO);
  settings.label = std::move(label);
  return ProgressReporter(std::move(settings), std::cerr);
}

ProgressReporter::ProgressReporter(Settings settings, std::ostream& out, Clock clock)
    : settings_(std::move(settings)), out_(&out), clock_(std::move(clock)) {
  switch (settings_.mode) {
    case ProgressMode::never: style_ = Style::none; break;
    // "always" forces the bar even when stderr is not a terminal (an IDE's build console).
    case ProgressMode::always: style_ = Style::bar; break;
    case ProgressMode::automatic:
      style_ = settings_.stream_is_terminal ? Style::bar : Style::lines;
      break;
  }
  start_ = clock_();
}

ProgressReporter::~ProgressReporter() {
  // An exception unwound past us: close the bar so the error message starts on its own line.
  if (bar_open_ && out_ != nullptr) *out_ << '\n' << std::flush;
}

std::function<void(double, std::string_view)> ProgressReporter::callback() {
  return [this](double fraction, std::string_view status) { update(fraction, status); };
}

std::string ProgressReporter::format_duration(double seconds) {
  if (!(seconds >= 0.0) || !std::isfinite(seconds)) return "--:--";
  const long total = std::lround(seconds);
  const long h = total / 3600, m = (total / 60) % 60, s = total % 60;
  return h > 0 ? fmt::format("{}:{:02}:{:02}", h, m, s) : fmt::format("{}:{:02}", m, s);
}

double ProgressReporter::eta(double fraction, double now) const {
  // Linear extrapolation of the wall time so far: PFEM steps cost roughly the same
  // throughout a run (the node count stays constant up to insertions and removals).
  const double elapsed = now - start_;
  if (fraction <= 1.0e-6 || elapsed < 1.0e-3) return -1.0;
  return elapsed * (1.0 - fraction) / fraction;
}

void ProgressReporter::update(double fraction, std::string_view status) {
  if (style_ == Style::none || finished_) return;
  fraction = std::clamp(std::isfinite(fraction) ? fraction : 0.0, 0.0, 1.0);
  last_fraction_ = fraction;
  const double now = clock_();
  const double interval = style_ == Style::bar ? settings_.redraw_interval : settings_.line_interval;
  if (now - last_output_ < interval) return;
  last_output_ = now;
  if (style_ == Style::bar)
    draw_bar(fraction, status, false);
  else
    write_line(fraction, status, false);
}

void ProgressReporter::finish(std::string_view status) {
  if (style_ == Style::none || finished_) return;
  finished_ = true;
  if (style_ == Style::bar)
    draw_bar(last_fraction_, status, true);
  else
    write_line(last_fraction_, status, true);
}

void ProgressReporter::draw_bar(double fraction, std::string_view status, bool final) {
  const double now = clock_();
  const std::string tail = final ? fmt::format(" {:3.0f}% {} in {}", 100.0 * fraction, status,
                                               format_duration(now - start_))
                                 : fmt::format(" {:3.0f}% {} ETA {}", 100.0 * fraction, status,
                                               format_duration(eta(fraction, now)));
  const std::string head = settings_.label.empty() ? "" : settings_.label + " ";
  // The bar takes what the text leaves of the line, at least 10 cells.
  const int cells = std::max(10, settings_.width - 1 - static_cast<int>(head.size() + tail.size()) - 2);
  const int filled = static_cast<int>(std::floor(fraction * cells));
  std::string line = head + "[" + std::string(filled, '#') + std::string(cells - filled, '.') + "]" + tail;
  if (static_cast<int>(line.size()) > settings_.width - 1) line.resize(std::max(0, settings_.width - 1));
  // \r goes back to the start of the line; \033[K clears what a longer previous line left.
  *out_ << '\r' << line << "\033[K";
  if (final) {
    *out_ << '\n';
    bar_open_ = false;
  } else {
    bar_open_ = true;
  }
  *out_ << std::flush;
}

void ProgressReporter::write_line(double fraction, std::string_view status, bool final) {
  const double now = clock_();
  const std::string head = settings_.label.empty() ? "progress" : settings_.label;
  if (final)
    *out_ << fmt::format("{}: {:5.1f}% {} (done in {})\n", head, 100.0 * fraction, status,
                         format_duration(now - start_));
  else
    *out_ << fmt::format("{}: {:5.1f}% {} ETA {}\n", head, 100.0 * fraction, status,
                         format_duration(eta(fraction, now)));
  *out_ << std::flush;
}

}  // namespace slidewave::cli
