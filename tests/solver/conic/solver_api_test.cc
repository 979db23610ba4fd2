// The public interface: validation, data updates without a new analysis,
// cancellation, iteration and time limits, statuses and history.
#include <gtest/gtest.h>

#include <cmath>

#include "bench/conic/ocp_problems.h"
#include "solver/conic/solver.h"
#include "tests/solver/conic/random_problems.h"
#include "tests/solver/conic/test_support.h"

namespace vertiplan::conic {
namespace {

testing::Constructed Small(uint32_t seed = 2) {
  testing::RandomSpec s;
  s.seed = seed;
  return testing::RandomFeasible(s);
}

TEST(Settings, DefaultsAreValidAndBadFieldsAreNamed) {
  EXPECT_EQ(Settings().Validate(), "");
  Settings s;
  s.tol_feas = -1.0;
  EXPECT_NE(s.Validate().find("Settings.tol_feas"), std::string::npos);
  s = Settings();
  s.max_iterations = 0;
  EXPECT_NE(s.Validate().find("Settings.max_iterations"), std::string::npos);
  s = Settings();
  s.kkt_backend = "qdldl";
  EXPECT_NE(s.Validate().find("Settings.kkt_backend"), std::string::npos);
  s = Settings();
  s.step_fraction = 1.0;
  EXPECT_NE(s.Validate().find("Settings.step_fraction"), std::string::npos);
  s = Settings();
  s.time_limit_s = std::nan("");
  EXPECT_NE(s.Validate().find("Settings.time_limit_s"), std::string::npos);
  s = Settings();
  s.refinement_inexact_fraction = 1.0;
  EXPECT_NE(s.Validate().find("Settings.refinement_inexact_fraction"),
            std::string::npos);
}

// The inexact-Newton bound on the refinement saves refinement steps but
// leaves the iterates' path and the optimum as with full refinement.
TEST(Solver, InexactRefinementKeepsTheOptimum) {
  const Problem pr = bench::MakeOcpSocp({60, 4, 3, 3});
  Settings exact;
  exact.refinement_inexact_fraction = 0.0;
  Solver a, b;
  ASSERT_EQ(a.Setup(pr, exact), Status::kUnsolved);
  ASSERT_EQ(b.Setup(pr, Settings()), Status::kUnsolved);
  ASSERT_EQ(a.Solve(), Status::kSolved);
  ASSERT_EQ(b.Solve(), Status::kSolved);
  EXPECT_EQ(a.info().iterations, b.info().iterations);
  EXPECT_NEAR(a.info().objective, b.info().objective,
              1e-7 * std::max(1.0, std::abs(a.info().objective)));
  EXPECT_LT((a.solution().x - b.solution().x).lpNorm<Eigen::Infinity>(),
            1e-5 * std::max(1.0, a.solution().x.lpNorm<Eigen::Infinity>()));
  int steps_a = 0, steps_b = 0;
  for (const IterationRecord& r : a.info().history)
    steps_a += r.refinement_steps;
  for (const IterationRecord& r : b.info().history)
    steps_b += r.refinement_steps;
  EXPECT_LT(steps_b, steps_a);
  const testing::OptimalityReport rep =
      testing::CheckOptimality(pr, b.solution());
  EXPECT_LT(rep.primal_eq, 1e-7);
  EXPECT_LT(rep.dual, 1e-7);
  EXPECT_LT(rep.complementarity, 1e-7);
}

TEST(Problem, ValidationNamesTheField) {
  Problem pr = Small().problem;
  EXPECT_EQ(pr.Validate(), "");
  Problem bad = pr;
  bad.h.resize(bad.h.size() - 1);
  EXPECT_NE(bad.Validate().find("Problem.h"), std::string::npos);
  bad = pr;
  bad.cones.soc.push_back(2);
  EXPECT_NE(bad.Validate().find("Problem.cones"), std::string::npos);
  bad = pr;
  bad.q[0] = std::numeric_limits<double>::infinity();
  EXPECT_NE(bad.Validate().find("Problem.q"), std::string::npos);
  Solver solver;
  EXPECT_EQ(solver.Setup(bad, Settings()), Status::kInvalidInput);
  EXPECT_NE(solver.info().message.find("Problem.q"), std::string::npos);
  EXPECT_EQ(solver.Solve(), Status::kInvalidInput);
}

TEST(Solver, InfoIsFilled) {
  const auto c = Small();
  Solver solver;
  ASSERT_EQ(solver.Setup(c.problem, Settings()), Status::kUnsolved);
  ASSERT_EQ(solver.Solve(), Status::kSolved);
  const Info& in = solver.info();
  EXPECT_TRUE(IsSolved(in.status));
  EXPECT_FALSE(IsInfeasible(in.status));
  EXPECT_GT(in.iterations, 0);
  EXPECT_EQ(static_cast<int>(in.history.size()), in.iterations + 1);
  EXPECT_LT(in.primal_residual, 1e-8);
  EXPECT_LT(in.dual_residual, 1e-8);
  EXPECT_NEAR(in.objective, in.dual_objective, 1e-6);
  EXPECT_GT(in.kkt_dim, c.problem.num_variables());
  EXPECT_GT(in.kkt_nnz, 0);
  EXPECT_GE(in.factor_nnz, 0);
  EXPECT_EQ(in.kkt_backend, "ldl");
  EXPECT_GT(in.solve_time_s, 0.0);
  EXPECT_GT(in.factor_time_s, 0.0);
  // The duality measure decreases over the run.
  EXPECT_LT(in.history.back().mu, 1e-6 * in.history.front().mu);
}

TEST(Solver, UpdatesMatchAFreshSetup) {
  auto c = Small(4);
  Solver solver;
  ASSERT_EQ(solver.Setup(c.problem, Settings()), Status::kUnsolved);
  ASSERT_EQ(solver.Solve(), Status::kSolved);
  // New data with the same pattern: scaled values, shifted vectors.
  Problem changed = c.problem;
  changed.q *= 1.7;
  changed.h.array() += 0.3;
  changed.b *= 0.5;
  changed.P *= 2.0;
  changed.A *= 1.1;
  changed.G *= 0.9;
  ASSERT_EQ(solver.UpdateLinearCost(changed.q), Status::kUnsolved);
  ASSERT_EQ(solver.UpdateConeRhs(changed.h), Status::kUnsolved);
  ASSERT_EQ(solver.UpdateEqualityRhs(changed.b), Status::kUnsolved);
  ASSERT_EQ(solver.UpdateMatrices(changed.P, changed.A, changed.G),
            Status::kUnsolved)
      << solver.info().message;
  const Status st = solver.Solve();
  Solver fresh;
  ASSERT_EQ(fresh.Setup(changed, Settings()), Status::kUnsolved);
  ASSERT_EQ(fresh.Solve(), st);
  ASSERT_EQ(st, Status::kSolved);
  EXPECT_NEAR(solver.info().objective, fresh.info().objective,
              1e-7 * std::max(1.0, std::abs(fresh.info().objective)));
  const auto rep = testing::CheckOptimality(changed, solver.solution());
  EXPECT_LT(rep.primal_cone, 1e-7);
  EXPECT_LT(rep.dual, 1e-7);
}

TEST(Solver, UpdateWithADifferentPatternIsRefused) {
  auto c = Small(5);
  Solver solver;
  ASSERT_EQ(solver.Setup(c.problem, Settings()), Status::kUnsolved);
  SparseMatrix G = c.problem.G;
  G.coeffRef(0, c.problem.num_variables() - 1) += 1.0;  // may add an entry
  G.coeffRef(1, 0) += 1.0;
  G.makeCompressed();
  if (G.nonZeros() != c.problem.G.nonZeros()) {
    EXPECT_EQ(solver.UpdateMatrices(c.problem.P, c.problem.A, G),
              Status::kInvalidInput);
    EXPECT_NE(solver.info().message.find("pattern"), std::string::npos);
  }
  Eigen::VectorXd q_short(2);
  EXPECT_EQ(solver.UpdateLinearCost(q_short), Status::kInvalidInput);
}

TEST(Solver, CancelCallbackStopsTheIteration) {
  auto c = Small(6);
  Solver solver;
  ASSERT_EQ(solver.Setup(c.problem, Settings()), Status::kUnsolved);
  int polls = 0;
  solver.SetCancelCallback([&polls] { return ++polls >= 3; });
  EXPECT_EQ(solver.Solve(), Status::kCancelled);
  EXPECT_EQ(polls, 3);
  EXPECT_EQ(solver.info().iterations, 2);
  solver.SetCancelCallback(nullptr);
  EXPECT_EQ(solver.Solve(), Status::kSolved);
}

TEST(Solver, IterationAndTimeLimits) {
  auto c = Small(7);
  Settings s;
  s.max_iterations = 2;
  Solver solver;
  ASSERT_EQ(solver.Setup(c.problem, s), Status::kUnsolved);
  EXPECT_EQ(solver.Solve(), Status::kMaxIterations);
  EXPECT_EQ(solver.info().iterations, 2);
  s = Settings();
  s.time_limit_s = 1e-12;  // already exceeded when first checked
  ASSERT_EQ(solver.Setup(c.problem, s), Status::kUnsolved);
  EXPECT_EQ(solver.Solve(), Status::kTimeLimit);
}

TEST(Solver, LoosePresetStopsEarlierButNearTheOptimum) {
  const Problem pr = bench::MakeOcpSocp({40, 6, 3, 3});
  Settings tight, loose;
  loose.tol_feas = loose.tol_gap_abs = loose.tol_gap_rel = 1e-5;
  Solver a, b;
  ASSERT_EQ(a.Setup(pr, tight), Status::kUnsolved);
  ASSERT_EQ(b.Setup(pr, loose), Status::kUnsolved);
  ASSERT_EQ(a.Solve(), Status::kSolved);
  ASSERT_EQ(b.Solve(), Status::kSolved);
  EXPECT_LT(b.info().iterations, a.info().iterations);
  EXPECT_NEAR(a.info().objective, b.info().objective,
              1e-4 * std::abs(a.info().objective));
}

// UpdateSettings() between solves gives what a fresh Setup() with those
// settings gives, to the bit, and going back restores the first solve.
TEST(Solver, UpdateSettingsMatchesAFreshSetup) {
  const Problem pr = bench::MakeOcpSocp({40, 6, 3, 3});
  Settings tight, loose;
  loose.tol_feas = loose.tol_gap_abs = loose.tol_gap_rel = 1e-5;
  loose.max_iterations = 50;
  loose.static_regularization = 1e-9;
  loose.refinement_steps = 3;
  Solver a, fresh;
  ASSERT_EQ(a.Setup(pr, tight), Status::kUnsolved);
  ASSERT_EQ(a.Solve(), Status::kSolved);
  const int it_tight = a.info().iterations;
  const double obj_tight = a.info().objective;
  ASSERT_EQ(a.UpdateSettings(loose), Status::kUnsolved) << a.info().message;
  ASSERT_EQ(a.Solve(), Status::kSolved);
  ASSERT_EQ(fresh.Setup(pr, loose), Status::kUnsolved);
  ASSERT_EQ(fresh.Solve(), Status::kSolved);
  EXPECT_EQ(a.info().iterations, fresh.info().iterations);
  EXPECT_EQ(a.info().objective, fresh.info().objective);
  EXPECT_EQ(a.solution().x, fresh.solution().x);
  EXPECT_LT(a.info().iterations, it_tight);
  ASSERT_EQ(a.UpdateSettings(tight), Status::kUnsolved);
  ASSERT_EQ(a.Solve(), Status::kSolved);
  EXPECT_EQ(a.info().iterations, it_tight);
  EXPECT_EQ(a.info().objective, obj_tight);
}

TEST(Solver, UpdateSettingsRefusesStructuralFieldsAndBadValues) {
  auto c = Small(8);
  Solver solver;
  EXPECT_EQ(solver.UpdateSettings(Settings()), Status::kInvalidInput);
  EXPECT_NE(solver.info().message.find("Setup()"), std::string::npos);
  ASSERT_EQ(solver.Setup(c.problem, Settings()), Status::kUnsolved);
  ASSERT_EQ(solver.Solve(), Status::kSolved);
  const int iterations = solver.info().iterations;
  auto refused = [&solver](const Settings& s, const char* field) {
    EXPECT_EQ(solver.UpdateSettings(s), Status::kInvalidInput) << field;
    EXPECT_NE(solver.info().message.find(field), std::string::npos)
        << solver.info().message;
  };
  Settings s;
  s.eliminate_bounds = !s.eliminate_bounds;
  refused(s, "eliminate_bounds");
  s = Settings();
  s.condense_socs = !s.condense_socs;
  refused(s, "condense_socs");
  s = Settings();
  s.kkt_backend = "eigen";
  refused(s, "kkt_backend");
  s = Settings();
  s.equilibrate = false;
  refused(s, "equilibrate");
  s = Settings();
  s.soc_expansion_min_dim = 5;
  refused(s, "soc_expansion_min_dim");
  s = Settings();
  s.tol_feas = -1.0;
  refused(s, "tol_feas");
  // The refused updates left the settings as they were.
  ASSERT_EQ(solver.Solve(), Status::kSolved);
  EXPECT_EQ(solver.info().iterations, iterations);
  // A larger iteration limit than at Setup() is honoured and recorded.
  s = Settings();
  s.max_iterations = 300;
  ASSERT_EQ(solver.UpdateSettings(s), Status::kUnsolved);
  s.max_iterations = 2;
  ASSERT_EQ(solver.UpdateSettings(s), Status::kUnsolved);
  EXPECT_EQ(solver.Solve(), Status::kMaxIterations);
  EXPECT_EQ(solver.info().iterations, 2);
}

// A warm start from the solution of a nearby problem (the next SCP
// subproblem's situation) reaches the same optimum, checked on the data, in
// fewer iterations; it applies to one Solve() only.
TEST(Solver, WarmStartFromANearbySolutionTakesFewerIterations) {
  const Problem pr = bench::MakeOcpSocp({60, 4, 3, 5});
  Problem near = pr;
  near.q *= 1.01;
  near.h.array() *= 1.005;
  Solver solver, cold;
  ASSERT_EQ(solver.Setup(pr, Settings()), Status::kUnsolved);
  ASSERT_EQ(solver.Solve(), Status::kSolved);
  ASSERT_EQ(cold.Setup(near, Settings()), Status::kUnsolved);
  ASSERT_EQ(cold.Solve(), Status::kSolved);
  ASSERT_EQ(solver.UpdateLinearCost(near.q), Status::kUnsolved);
  ASSERT_EQ(solver.UpdateConeRhs(near.h), Status::kUnsolved);
  const Solution previous = solver.solution();
  ASSERT_EQ(solver.SetWarmStart(previous, 0.99), Status::kUnsolved)
      << solver.info().message;
  ASSERT_EQ(solver.Solve(), Status::kSolved) << solver.info().message;
  const int warm_iterations = solver.info().iterations;
  EXPECT_LT(warm_iterations, cold.info().iterations);
  EXPECT_NEAR(solver.info().objective, cold.info().objective,
              1e-7 * std::max(1.0, std::abs(cold.info().objective)));
  const auto rep = testing::CheckOptimality(near, solver.solution());
  EXPECT_LT(rep.primal_eq, 1e-7);
  EXPECT_LT(rep.primal_cone, 1e-7);
  EXPECT_LT(rep.dual, 1e-7);
  // The next Solve() starts cold again: the cold solver's iterations.
  ASSERT_EQ(solver.Solve(), Status::kSolved);
  EXPECT_EQ(solver.info().iterations, cold.info().iterations);
}

TEST(Solver, WarmStartRefusesBadInput) {
  auto c = Small(9);
  Solver solver;
  Solution empty;
  EXPECT_EQ(solver.SetWarmStart(empty, 0.5), Status::kInvalidInput);
  ASSERT_EQ(solver.Setup(c.problem, Settings()), Status::kUnsolved);
  ASSERT_EQ(solver.Solve(), Status::kSolved);
  Solution start = solver.solution();
  EXPECT_EQ(solver.SetWarmStart(start, 1.0), Status::kInvalidInput);
  EXPECT_NE(solver.info().message.find("weight"), std::string::npos);
  EXPECT_EQ(solver.SetWarmStart(start, -0.1), Status::kInvalidInput);
  EXPECT_EQ(solver.SetWarmStart(empty, 0.5), Status::kInvalidInput);
  EXPECT_NE(solver.info().message.find("sizes"), std::string::npos);
  Solution outside = start;
  outside.s[0] = -1.0;  // an orthant row
  EXPECT_EQ(solver.SetWarmStart(outside, 0.5), Status::kInvalidInput);
  EXPECT_NE(solver.info().message.find("cone"), std::string::npos);
  outside = start;
  outside.x[0] = std::nan("");
  EXPECT_EQ(solver.SetWarmStart(outside, 0.5), Status::kInvalidInput);
  // From its own optimum the solver is solved again, and weight 0 is cold.
  ASSERT_EQ(solver.SetWarmStart(start, 0.9), Status::kUnsolved);
  EXPECT_EQ(solver.Solve(), Status::kSolved);
  const int cold_iterations = [&] {
    Solver fresh;
    fresh.Setup(c.problem, Settings());
    fresh.Solve();
    return fresh.info().iterations;
  }();
  ASSERT_EQ(solver.SetWarmStart(start, 0.0), Status::kUnsolved);
  EXPECT_EQ(solver.Solve(), Status::kSolved);
  EXPECT_EQ(solver.info().iterations, cold_iterations);
}

TEST(Solver, LpWithoutQuadraticAndWithoutConstraints) {
  // min (x - 1)^2 with no constraint at all: m = p = 0.
  Problem pr;
  pr.P.resize(1, 1);
  pr.P.insert(0, 0) = 2.0;
  pr.q = Eigen::VectorXd::Constant(1, -2.0);
  pr.objective_constant = 1.0;
  pr.A.resize(0, 1);
  pr.G.resize(0, 1);
  Solver solver;
  ASSERT_EQ(solver.Setup(pr, Settings()), Status::kUnsolved)
      << solver.info().message;
  ASSERT_EQ(solver.Solve(), Status::kSolved) << solver.info().message;
  EXPECT_NEAR(solver.solution().x[0], 1.0, 1e-8);
  EXPECT_NEAR(solver.info().objective, 0.0, 1e-10);
}

}  // namespace
}  // namespace vertiplan::conic
