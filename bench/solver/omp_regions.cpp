// omp_regions: an LD_PRELOAD library that times every OpenMP parallel region (libgomp's
// GOMP_parallel) by the CPU seconds of each thread in it, to measure a 2-thread step's
// critical path on a machine too loaded to time its wall clock (bench/solver/README.md,
// session 8). At exit it writes, to $OMP_REGIONS_OUT (default omp_regions.txt):
//   - the main thread's CPU outside any region (the serial part) and inside;
//   - per region function (its offset in the executable: addr2line -f -C -e EXE 0xOFFSET):
//     calls, wall seconds, the sum over calls of the largest thread CPU, of all threads' CPU;
//   - the estimate "serial + sum of the largest thread CPU per region": the step on idle
//     cores with no wake-up latency and no other load.
//   LD_PRELOAD=build/bench/solver/libomp_regions.so OMP_WAIT_POLICY=PASSIVE build/bench/solver/bench_solver 3 50000 2 3 cg_jacobi auto
// Region bodies run through a trampoline that reads CLOCK_THREAD_CPUTIME_ID around them: a
// few microseconds per region. Regions started from inside a region are not counted apart.
#include <dlfcn.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <mutex>

namespace {

using Body = void (*)(void*);
using Parallel = void (*)(Body, void*, unsigned, unsigned);

double thread_cpu() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1.0e-9 * static_cast<double>(t.tv_nsec);
}

double wall() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + 1.0e-9 * static_cast<double>(t.tv_nsec);
}

constexpr int max_threads = 64, max_functions = 1024;

struct Function {
  Body body = nullptr;
  long calls = 0;
  double wall = 0, largest = 0, all = 0, main = 0;
};
Function functions[max_functions];
int function_count = 0;
std::mutex table_mutex;
thread_local int depth = 0;

struct Call {
  Body body;
  void* data;
  double cpu[max_threads];
};

void trampoline(void* p) {
  auto* call = static_cast<Call*>(p);
  const double start = thread_cpu();
  ++depth;
  call->body(call->data);
  --depth;
  call->cpu[omp_get_thread_num() % max_threads] = thread_cpu() - start;
}

Function* function_of(Body body) {
  for (int k = 0; k < function_count; ++k)
    if (functions[k].body == body) return &functions[k];
  if (function_count == max_functions) return nullptr;
  functions[function_count].body = body;
  return &functions[function_count++];
}

struct Report {
  ~Report() {
    const char* name = std::getenv("OMP_REGIONS_OUT");
    FILE* out = std::fopen(name ? name : "omp_regions.txt", "w");
    if (!out) return;
    double largest = 0, all = 0, main = 0;
    long calls = 0;
    for (int k = 0; k < function_count; ++k) {
      largest += functions[k].largest, all += functions[k].all, main += functions[k].main;
      calls += functions[k].calls;
    }
    const double main_total = thread_cpu();  // the exiting thread: the main one
    std::fprintf(out, "main thread CPU %.4f s: serial (outside regions) %.4f, in %ld regions %.4f\n", main_total,
                 main_total - main, calls, main);
    std::fprintf(out, "regions: largest thread CPU summed %.4f s, all threads %.4f s\n", largest, all);
    std::fprintf(out, "critical path estimate (serial + largest per region) %.4f s\n", main_total - main + largest);
    std::fprintf(out, "# calls wall largest all offset object\n");
    std::sort(functions, functions + function_count, [](const Function& a, const Function& b) { return a.largest > b.largest; });
    for (int k = 0; k < function_count; ++k) {
      Dl_info info{};
      dladdr(reinterpret_cast<void*>(functions[k].body), &info);
      std::fprintf(out, "%8ld %9.4f %9.4f %9.4f 0x%lx %s\n", functions[k].calls, functions[k].wall, functions[k].largest,
                   functions[k].all,
                   static_cast<unsigned long>(reinterpret_cast<char*>(functions[k].body) - static_cast<char*>(info.dli_fbase)),
                   info.dli_fname ? info.dli_fname : "?");
    }
    std::fclose(out);
  }
} report;

}  // namespace

extern "C" void GOMP_parallel(Body body, void* data, unsigned threads, unsigned flags) {
  static const auto real = reinterpret_cast<Parallel>(dlsym(RTLD_NEXT, "GOMP_parallel"));
  if (depth > 0) return real(body, data, threads, flags);  // nested: counted in the outer one
  Call call{body, data, {}};
  const double start = wall();
  real(trampoline, &call, threads, flags);
  const double seconds = wall() - start;
  const double largest = *std::max_element(call.cpu, call.cpu + max_threads);
  double all = 0;
  for (const double c : call.cpu) all += c;
  std::lock_guard<std::mutex> lock(table_mutex);
  if (Function* f = function_of(body)) {
    ++f->calls;
    f->wall += seconds, f->largest += largest, f->all += all, f->main += call.cpu[0];
  }
}
