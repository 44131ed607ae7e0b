// The progress reporter, with an injected clock and stream: what a terminal user and what
// a log file get, and how often.
#include "cli/progress.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace slidewave::cli {
namespace {

struct FakeClock {
  double now = 100.0;
  ProgressReporter::Clock clock() { return [this] { return now; }; }
};

ProgressReporter::Settings settings(ProgressMode mode, bool terminal) {
  ProgressReporter::Settings s;
  s.mode = mode;
  s.stream_is_terminal = terminal;
  s.line_interval = 10.0;
  s.redraw_interval = 0.1;
  s.width = 80;
  s.label = "run";
  return s;
}

std::size_t count(const std::string& text, std::string_view what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(Progress, LogLinesComeEveryIntervalWithTheStatusAndAnEta) {
  FakeClock time;
  std::ostringstream out;
  ProgressReporter progress(settings(ProgressMode::automatic, false), out, time.clock());
  EXPECT_FALSE(progress.shows_bar());
  // 100 updates over 50 s of wall time: a line at 0 s, 10 s, 20 s, 30 s, 40 s.
  for (int i = 0; i < 100; ++i) {
    time.now = 100.0 + 0.5 * i;
    progress.update(i / 200.0, "t=0.5 s step 10 dt=1e-03 s iter 3");
  }
  const std::string text = out.str();
  EXPECT_EQ(count(text, "\n"), 5u) << text;
  EXPECT_EQ(count(text, "\r"), 0u) << "no bar escapes in a log file";
  EXPECT_NE(text.find("run:"), std::string::npos);
  EXPECT_NE(text.find("t=0.5 s step 10 dt=1e-03 s iter 3"), std::string::npos);
  // At 40 s and 40 % done (update 80, fraction 80/200), the linear ETA is 40 * 0.6 / 0.4 = 60 s.
  EXPECT_NE(text.find(" 40.0% t=0.5 s step 10 dt=1e-03 s iter 3 ETA 1:00"), std::string::npos) << text;
}

TEST(Progress, TerminalGetsOneRedrawnBarThatEndsWithANewline) {
  FakeClock time;
  std::ostringstream out;
  {
    ProgressReporter progress(settings(ProgressMode::automatic, true), out, time.clock());
    EXPECT_TRUE(progress.shows_bar());
    for (int i = 1; i <= 10; ++i) {
      time.now = 100.0 + i;
      progress.update(i / 10.0, "step");
    }
    progress.finish("done");
  }
  const std::string text = out.str();
  EXPECT_EQ(count(text, "\r"), 11u);  // 10 redraws and the final one
  EXPECT_EQ(count(text, "\n"), 1u);   // one line on screen in the end
  EXPECT_NE(text.find("[##########"), std::string::npos);
  EXPECT_NE(text.find("100% done in 0:10"), std::string::npos) << text;
  // Every drawn line fits the terminal width.
  std::istringstream frames(text);
  for (std::string frame; std::getline(frames, frame, '\r');) {
    const auto clear = frame.find("\033[K");
    EXPECT_LE(clear == std::string::npos ? frame.size() : clear, 79u);
  }
}

TEST(Progress, BarRedrawsAreThrottled) {
  FakeClock time;
  std::ostringstream out;
  ProgressReporter progress(settings(ProgressMode::always, false), out, time.clock());
  EXPECT_TRUE(progress.shows_bar()) << "always: a bar even without a terminal";
  for (int i = 0; i < 1000; ++i) {  // 1000 steps within 0.5 s: at most one redraw per 0.1 s
    time.now = 100.0 + 0.0005 * i;
    progress.update(i / 1000.0, "");
  }
  EXPECT_LE(count(out.str(), "\r"), 6u);
}

TEST(Progress, AnUnfinishedBarIsClosedSoTheNextMessageStartsOnItsOwnLine) {
  FakeClock time;
  std::ostringstream out;
  {
    ProgressReporter progress(settings(ProgressMode::automatic, true), out, time.clock());
    progress.update(0.3, "");
  }
  EXPECT_EQ(out.str().back(), '\n');
}

TEST(Progress, NeverPrintsNothingAndCallbackForwards) {
  FakeClock time;
  std::ostringstream silent_out, out;
  ProgressReporter silent(settings(ProgressMode::never, true), silent_out, time.clock());
  silent.update(0.5, "x");
  silent.finish("y");
  EXPECT_TRUE(silent_out.str().empty());

  ProgressReporter progress(settings(ProgressMode::automatic, false), out, time.clock());
  auto callback = progress.callback();
  callback(0.25, "via callback");
  EXPECT_NE(out.str().find(" 25.0% via callback"), std::string::npos) << out.str();
}

TEST(Progress, FractionsAreClampedAndDurationsFormatted) {
  FakeClock time;
  std::ostringstream out;
  ProgressReporter progress(settings(ProgressMode::automatic, false), out, time.clock());
  progress.update(7.0, "over");
  EXPECT_NE(out.str().find("100.0% over"), std::string::npos) << out.str();
  EXPECT_EQ(ProgressReporter::format_duration(5), "0:05");
  EXPECT_EQ(ProgressReporter::format_duration(3725), "1:02:05");
  EXPECT_EQ(ProgressReporter::format_duration(-1), "--:--");
}

}  // namespace
}  // namespace slidewave::cli
