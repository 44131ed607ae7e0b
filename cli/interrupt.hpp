// Ctrl-C and SIGTERM during `slidewave run`: stop between two steps, write the checkpoint,
// exit with 128 + the signal number (130 for SIGINT, 143 for SIGTERM).
//
// Why 128 + signal and not 1: it is what a shell reports for a process killed by that
// signal, so make, batch schedulers (SLURM, PBS) and scripts see "interrupted" rather than
// "the solver failed", and `make` does not mistake a stopped run for a numerical failure.
//
// A signal handler may do almost nothing safely (no allocation, no I/O, no locks): here it
// only records the signal number in a flag, and the step loop looks at the flag between two
// steps, where the state is consistent and can be checkpointed. That flag is the one piece
// of process-wide state of the project: a handler receives no pointer to any object, so
// what it writes must be global; it is written only by the handler and only read elsewhere.
// The handler is installed with SA_RESETHAND: a second Ctrl-C, while the checkpoint is
// being written, kills the process the usual way (the atomic writes leave no half file).
#pragma once

namespace slidewave::cli {

class InterruptGuard {
 public:
  InterruptGuard();   // installs the SIGINT and SIGTERM handlers, clears the flag
  ~InterruptGuard();  // restores the previous handlers
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  // The signal received since construction, or 0.
  int signal() const;
  bool requested() const { return signal() != 0; }
  // "SIGINT" / "SIGTERM" for messages.
  static const char* name(int signal);
};

// The exit code of a run stopped by `signal`: 128 + signal.
inline int interrupted_exit_code(int signal) { return 128 + signal; }

}  // namespace slidewave::cli
