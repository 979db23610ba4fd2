// Solve() and the Update*() calls must not touch the heap once Setup() has
// run: every global operator new of this test binary is counted.
// GCC cannot see that the replaced operators pair malloc with free.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "bench/conic/ocp_problems.h"
#include "solver/conic/solver.h"
#include "tests/solver/conic/random_problems.h"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t a) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t al = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }

namespace vertiplan::conic {
namespace {

long AllocationsDuring(const std::function<void()>& f) {
  const long before = g_allocations.load();
  f();
  return g_allocations.load() - before;
}

TEST(NoAllocation, CounterWorks) {
  // The counter must see ordinary allocations, or the tests below prove
  // nothing.
  EXPECT_GE(AllocationsDuring([] {
              std::vector<double> v(100);
              v[3] = 1.0;
              EXPECT_EQ(v[3], 1.0);
            }),
            1);
}

void CheckProblem(const Problem& pr, bool eliminate_bounds = false,
                  bool condense_socs = false) {
  Solver solver;
  Settings settings;
  settings.eliminate_bounds = eliminate_bounds;
  settings.condense_socs = condense_socs;
  ASSERT_EQ(solver.Setup(pr, settings), Status::kUnsolved);
  // With elimination the paths below include the bound-row recovery.
  if (eliminate_bounds || condense_socs) {
    EXPECT_GT(solver.info().kkt_eliminated_rows, 0);
  } else {
    EXPECT_EQ(solver.info().kkt_eliminated_rows, 0);
  }
  Status first = Status::kUnsolved, second = Status::kUnsolved;
  EXPECT_EQ(AllocationsDuring([&] { first = solver.Solve(); }), 0);
  EXPECT_EQ(AllocationsDuring([&] { second = solver.Solve(); }), 0);
  EXPECT_EQ(first, Status::kSolved);
  EXPECT_EQ(second, Status::kSolved);
  Eigen::VectorXd q = pr.q * 1.5;
  Eigen::VectorXd h = pr.h.array() + 0.1;
  SparseMatrix P = pr.P * 1.2, A = pr.A, G = pr.G;
  long n = AllocationsDuring([&] {
    EXPECT_EQ(solver.UpdateLinearCost(q), Status::kUnsolved);
    EXPECT_EQ(solver.UpdateConeRhs(h), Status::kUnsolved);
    EXPECT_EQ(solver.UpdateMatrices(P, A, G), Status::kUnsolved);
    solver.Solve();
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(IsSolved(solver.info().status)) << solver.info().message;
  EXPECT_GT(solver.info().iterations, 3);
  // New tolerances and refinement parameters between solves (the SCP's
  // inexact subproblems), within the iteration limit given at Setup().
  Settings loose = settings;
  loose.tol_feas = loose.tol_gap_abs = loose.tol_gap_rel = 1e-6;
  loose.refinement_steps = 4;
  loose.static_regularization = 1e-9;
  n = AllocationsDuring([&] {
    EXPECT_EQ(solver.UpdateSettings(loose), Status::kUnsolved);
    solver.Solve();
    EXPECT_EQ(solver.UpdateSettings(settings), Status::kUnsolved);
    solver.Solve();
  });
  EXPECT_EQ(n, 0);
  // A warm start from the last solution (the SCP's next subproblem).
  const Solution last = solver.solution();
  n = AllocationsDuring([&] {
    EXPECT_EQ(solver.SetWarmStart(last, 0.9), Status::kUnsolved);
    solver.Solve();
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(IsSolved(solver.info().status)) << solver.info().message;
}

TEST(NoAllocation, RandomSocpWithLargeConeSolveAndUpdates) {
  testing::RandomSpec s;
  s.soc = {3, 4, 12};  // the 12-dim cone uses the expanded KKT form
  CheckProblem(testing::RandomFeasible(s).problem);
}

TEST(NoAllocation, OcpShapedSolveAndUpdates) {
  CheckProblem(bench::MakeOcpSocp({60, 6, 3, 1}));
}

TEST(NoAllocation, OcpShapedWithBoundRowsEliminated) {
  CheckProblem(bench::MakeOcpSocp({60, 6, 3, 1}), true);
}

TEST(NoAllocation, OcpShapedWithSocsCondensed) {
  CheckProblem(bench::MakeOcpSocp({60, 6, 3, 1}), false, true);
}

TEST(NoAllocation, CancelCallbackAndInfeasibleExitDoNotAllocate) {
  testing::RandomSpec s;
  const Problem pr = testing::RandomPrimalInfeasible(s);
  Solver solver;
  ASSERT_EQ(solver.Setup(pr, Settings()), Status::kUnsolved);
  int polls = 0;
  solver.SetCancelCallback([&polls] { return ++polls > 1000; });
  Status st = Status::kUnsolved;
  EXPECT_EQ(AllocationsDuring([&] { st = solver.Solve(); }), 0);
  EXPECT_EQ(st, Status::kPrimalInfeasible);
  EXPECT_GT(polls, 0);
}

}  // namespace
}  // namespace vertiplan::conic
