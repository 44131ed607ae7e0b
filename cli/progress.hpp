// Progress of a long stage (mostly `slidewave run`), reported the way command-line users
// expect: an updating bar with an ETA on a terminal, and plain periodic lines when the output
// goes to a log file or a pipe (make -j, CI, nohup), where a bar would be unreadable noise.
//
// The solver knows nothing of terminals: it calls a std::function<void(double, std::string_view)>
// (see callback()) with the fraction done and a short status such as
// "t=1.25 s step 1250 dt=1.0e-03 s iter 4". Call from one thread.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <string_view>

#include "cli/commands.hpp"

namespace slidewave::cli {

class ProgressReporter {
 public:
  using Clock = std::function<double()>;  // seconds since an arbitrary origin

  struct Settings {
    ProgressMode mode = ProgressMode::automatic;
    bool stream_is_terminal = false;  // decides bar or lines in automatic mode
    double line_interval = 10.0;      // s of wall time between two plain lines
    double redraw_interval = 0.1;     // s of wall time between two redraws of the bar
    int width = 80;                   // terminal columns for the bar
    std::string label;                // e.g. "run"
  };

  // Progress of `label` on standard error (terminal detection and width from stderr).
  static ProgressReporter on_stderr(ProgressMode mode, std::string label);

  ProgressReporter(Settings settings, std::ostream& out, Clock clock = steady_seconds);
  ~ProgressReporter();
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;
  // Not movable either: callback() hands out `this`. on_stderr() relies on guaranteed elision.
  ProgressReporter(ProgressReporter&&) = delete;
  ProgressReporter& operator=(ProgressReporter&&) = delete;

  // fraction in [0, 1] (clamped); status is shown as is. Cheap when nothing is due.
  void update(double fraction, std::string_view status);
  // The last line: 100 % (or where it stopped), total wall time, then a newline for the bar.
  void finish(std::string_view status);

  // For the solver: forwards to update() of this reporter, which must outlive the callback.
  std::function<void(double, std::string_view)> callback();

  bool shows_bar() const { return style_ == Style::bar; }
  bool silent() const { return style_ == Style::none; }

  // "1:02:03", "4:05" or "--:--" when not yet known (negative).
  static std::string format_duration(double seconds);

  static double steady_seconds();

 private:
  enum class Style { none, bar, lines };
  void draw_bar(double fraction, std::string_view status, bool final);
  void write_line(double fraction, std::string_view status, bool final);
  double eta(double fraction, double now) const;

  Settings settings_;
  std::ostream* out_;
  Clock clock_;
  Style style_;
  double start_ = 0.0;
  double last_output_ = -1.0e300;
  double last_fraction_ = 0.0;
  bool bar_open_ = false;  // a bar is on screen without its final newline
  bool finished_ = false;
};

}  // namespace slidewave::cli
