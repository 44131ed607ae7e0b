// slidewave: the command line of the toolchain (DESIGN.md, "CLI").
#include <unistd.h>

#include <cstdlib>

#include "cli/app.hpp"

namespace {

// OpenMP threads that wait for work spin unless told otherwise (libgomp, OMP_WAIT_POLICY
// unset: some 300 000 spins per wait). On a machine shared with other jobs a spinning thread
// takes the core the working one needs: a 2-thread run of cases/dambreak-2d (1256 nodes, 30
// steps) under a load of 14 took 35-43 s of CPU and 122-134 s of wall time spinning, 1.4-1.7 s
// and 3-4 s waiting passively (1 thread: 1.3 s, 3.7 s). So the executable waits passively
// unless the user chose a policy: OMP_WAIT_POLICY, or a bounded spin with GOMP_SPINCOUNT
// (PASSIVE would override it with no spin). On an idle machine ACTIVE made the 3D step
// 11-17% faster (a passive wake costs ~100 us on this VM); under a load of 6-10 a spin of
// 1000 took 5% more CPU than PASSIVE for the same wall time, 3000 17%, ACTIVE 4.5x
// (bench/solver/README.md, session 8). libgomp reads the variables once, when it is loaded,
// before main: the process starts itself again with the variable set (same pid, same
// arguments); if that fails it goes on as it is.
void wait_passively_unless_told(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr || std::getenv("GOMP_SPINCOUNT") != nullptr) return;
  if (setenv("OMP_WAIT_POLICY", "PASSIVE", 0) != 0) return;
  execv("/proc/self/exe", argv);
}

}  // namespace

int main(int argc, char** argv) {
  wait_passively_unless_told(argv);
  return slidewave::cli::run_command_line(argc, argv);
}
