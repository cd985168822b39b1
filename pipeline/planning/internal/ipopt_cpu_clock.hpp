#pragma once

// Ipopt 3.11 (Debian 12's) times every part of every iteration with CPU clocks read through
// getrusage(2): about 2,000 system calls per warm solve of the NMPC, 30 % of its wall time on
// the 2-core VM this project is measured on (strace -c, pccbf_planner_benchmark). Ipopt 3.14
// stopped doing this by default (its option timing_statistics); 3.11 has no such option.
//
// pccbf reads no CPU time from Ipopt (solve times are wall clocks). So this file defines
// getrusage for the process: a call made from libipopt's code returns zero usage without a
// system call, every other caller gets the real getrusage. The one Ipopt feature that needs
// its CPU clock, max_cpu_time (solver.time_budget_s), turns the real clock back on through
// UseIpoptCpuClock(true) for as long as any solver asks for it.

namespace pccbf::pipeline::internal {

// Counts solvers that need Ipopt's CPU clock; while the count is above zero, libipopt's
// getrusage calls are real. Thread-safe.
void UseIpoptCpuClock(bool use);

// True when getrusage calls from libipopt are answered without a system call now.
bool IpoptCpuClockIsStubbed();

}  // namespace pccbf::pipeline::internal
