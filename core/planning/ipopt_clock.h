// The clock Ipopt's task timers read (see ipopt_clock.cc).
#pragma once

#include <cstdint>

namespace Ipopt {
// Defined in ipopt_clock.cc in place of libipopt's (as IpUtils.hpp declares them).
double CpuTime();  // s, monotonic clock
double SysTime();  // 0
}  // namespace Ipopt

namespace stylecost {

// How many times Ipopt has read its CPU or system clock in this process (through
// stylecost's definitions; 0 if libipopt binds its own).
uint64_t IpoptClockReads();

}  // namespace stylecost
