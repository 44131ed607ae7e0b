// cli/interrupt: SIGINT / SIGTERM only raise the flag the step loop reads (the process
// lives on to checkpoint); a second signal gets the default action; the previous handlers
// come back when the guard goes.
#include "cli/interrupt.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

namespace slidewave::cli {
namespace {

TEST(Interrupt, SignalSetsTheFlagAndTheProcessLivesOn) {
  for (int sig : {SIGINT, SIGTERM}) {
    InterruptGuard guard;
    EXPECT_FALSE(guard.requested());
    ASSERT_EQ(raise(sig), 0);
    EXPECT_EQ(guard.signal(), sig);
    EXPECT_EQ(interrupted_exit_code(guard.signal()), 128 + sig);
  }
  EXPECT_STREQ(InterruptGuard::name(SIGTERM), "SIGTERM");
}

TEST(Interrupt, PreviousHandlersComeBack) {
  struct sigaction before {}, after {};
  sigaction(SIGTERM, nullptr, &before);
  { InterruptGuard guard; }
  sigaction(SIGTERM, nullptr, &after);
  EXPECT_EQ(before.sa_handler, after.sa_handler);
}

TEST(Interrupt, SecondSignalTerminates) {
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    InterruptGuard guard;
    raise(SIGTERM);  // recorded
    raise(SIGTERM);  // default action: the child dies here
    _exit(guard.requested() ? 7 : 8);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status)) << "exit status " << WEXITSTATUS(status);
  if (WIFSIGNALED(status)) {
    EXPECT_EQ(WTERMSIG(status), SIGTERM);
  }
}

}  // namespace
}  // namespace slidewave::cli
