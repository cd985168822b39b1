#include "pipeline/planning/internal/ipopt_cpu_clock.hpp"

#include <sys/resource.h>

#include <chrono>
#include <cmath>

#include <IpUtils.hpp>
#include <gtest/gtest.h>

#include "pipeline/planning/cbf_nmpc.hpp"

namespace pccbf::pipeline::internal {
namespace {

// Spends about `seconds` of CPU time.
double Burn(double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  double sum = 0.0;
  while (std::chrono::steady_clock::now() < end) {
    for (int i = 1; i < 1000; ++i) sum += std::sqrt(static_cast<double>(i));
  }
  return sum;
}

double UserSeconds(const rusage& usage) { return usage.ru_utime.tv_sec + 1e-6 * usage.ru_utime.tv_usec; }

TEST(IpoptCpuClock, IpoptReadsNoCpuClockButEveryoneElseDoes) {
  ASSERT_TRUE(IpoptCpuClockIsStubbed());
  EXPECT_GT(Burn(0.05), 0.0);
  rusage usage{};
  ASSERT_EQ(getrusage(RUSAGE_SELF, &usage), 0);
  EXPECT_GT(UserSeconds(usage), 0.02) << "a caller outside libipopt gets the real usage";
  EXPECT_EQ(Ipopt::CpuTime(), 0.0) << "libipopt's CPU clock makes no system call";

  UseIpoptCpuClock(true);
  EXPECT_FALSE(IpoptCpuClockIsStubbed());
  EXPECT_GT(Ipopt::CpuTime(), 0.02);
  UseIpoptCpuClock(false);
  EXPECT_TRUE(IpoptCpuClockIsStubbed());
}

TEST(IpoptCpuClock, ASolverWithATimeBudgetKeepsTheClockForItsLifetime) {
  SolverConfig budget;
  budget.time_budget_s = 10.0;
  {
    NmpcSolver solver(MpcConfig{}, CbfConfig{}, budget, RobotConfig{});
    EXPECT_FALSE(IpoptCpuClockIsStubbed());
    NmpcSolver moved = std::move(solver);
    EXPECT_FALSE(IpoptCpuClockIsStubbed());
  }
  EXPECT_TRUE(IpoptCpuClockIsStubbed());
  const NmpcSolver without(MpcConfig{}, CbfConfig{}, SolverConfig{}, RobotConfig{});
  EXPECT_TRUE(IpoptCpuClockIsStubbed());
}

TEST(IpoptCpuClock, ATimeBudgetStillStopsTheSolve) {
  SolverConfig budget;
  budget.time_budget_s = 1e-9;  // Spent before the first iteration ends.
  NmpcSolver solver(MpcConfig{}, CbfConfig{}, budget, RobotConfig{});
  NmpcProblem problem;
  problem.goal = {15.0, 0.0, 0.0};
  EXPECT_EQ(solver.Solve(problem, nullptr).status, SolveStatus::kTimeBudget);
}

}  // namespace
}  // namespace pccbf::pipeline::internal
