// Ipopt 3.11 times every task it runs (each function evaluation, KKT solve and line search)
// with Ipopt::CpuTime() and Ipopt::SysTime(), one getrusage system call each, at both ends.
// On this project's VM a getrusage costs ~1.1 us, and they took ~13% of a T = 10 plan (perf).
// libipopt calls both through its PLT, so these definitions in the program take their place:
// CpuTime reads the monotonic clock (vDSO, ~30 ns) and SysTime reports 0. What changes:
// Ipopt's max_cpu_time (PlannerOptions::max_cpu_time_s) and the CPU seconds it prints count
// wall-clock seconds. CMake pulls this file into every program that plans (--undefined).
#include "core/planning/ipopt_clock.h"

#include <time.h>

#include <atomic>

namespace {
std::atomic<uint64_t> reads{0};
}  // namespace

namespace Ipopt {

double CpuTime() {
  reads.fetch_add(1, std::memory_order_relaxed);
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double SysTime() {
  reads.fetch_add(1, std::memory_order_relaxed);
  return 0.0;
}

}  // namespace Ipopt

namespace stylecost {

uint64_t IpoptClockReads() { return reads.load(std::memory_order_relaxed); }

}  // namespace stylecost
