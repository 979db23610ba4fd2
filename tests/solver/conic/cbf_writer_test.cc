// CBF writer: write -> read round trips (exact data for P = 0, the same
// optimum through the epigraph cone for P != 0).
#include <gtest/gtest.h>

#include <cmath>

#include "solver/conic/cbf_reader.h"
#include "solver/conic/cbf_writer.h"
#include "solver/conic/solver.h"
#include "tests/solver/conic/random_problems.h"
#include "tests/solver/conic/test_support.h"

namespace vertiplan::conic {
namespace {

Eigen::MatrixXd Dense(const SparseMatrix& m) { return Eigen::MatrixXd(m); }

CbfFile RoundTrip(const Problem& pr) {
  std::string text;
  EXPECT_EQ(WriteCbf(pr, &text), "");
  CbfFile f;
  EXPECT_EQ(ReadCbf(text, &f), "");
  return f;
}

double SolveObjective(const Problem& pr) {
  Solver s;
  Settings st;
  st.tol_feas = st.tol_gap_abs = st.tol_gap_rel = 1e-10;
  s.Setup(pr, st);
  EXPECT_TRUE(IsSolved(s.Solve())) << s.info().message;
  return s.info().objective;
}

TEST(CbfWriter, LinearObjectiveRoundTripIsExact) {
  for (uint32_t seed : {1u, 2u, 3u}) {
    testing::RandomSpec spec;
    spec.p_density = 0.0;
    spec.seed = seed;
    Problem pr = testing::RandomFeasible(spec).problem;
    pr.objective_constant = 0.1 * seed;
    const CbfFile f = RoundTrip(pr);
    const Problem& r = f.problem;
    EXPECT_FALSE(f.maximize);
    ASSERT_EQ(r.num_variables(), pr.num_variables());
    EXPECT_EQ(r.cones.nonnegative, pr.cones.nonnegative);
    EXPECT_EQ(r.cones.soc, pr.cones.soc);
    EXPECT_EQ(r.q, pr.q);
    EXPECT_EQ(r.b, pr.b);
    EXPECT_EQ(r.h, pr.h);
    EXPECT_EQ(Dense(r.A), Dense(pr.A));
    EXPECT_EQ(Dense(r.G), Dense(pr.G));
    EXPECT_EQ(r.objective_constant, pr.objective_constant);
    EXPECT_EQ(r.P.nonZeros(), 0);
  }
}

TEST(CbfWriter, QuadraticObjectiveBecomesAnEpigraphWithTheSameOptimum) {
  for (uint32_t seed : {4u, 5u}) {
    testing::RandomSpec spec;
    spec.seed = seed;
    const testing::Constructed c = testing::RandomFeasible(spec);
    ASSERT_GT(c.problem.P.nonZeros(), 0);
    // Non-diagonal P: the dense LDL' path.
    const CbfFile f = RoundTrip(c.problem);
    EXPECT_EQ(f.problem.num_variables(), c.problem.num_variables() + 1);
    EXPECT_EQ(f.problem.cones.soc.size(), c.problem.cones.soc.size() + 1);
    const double ref = c.objective;
    EXPECT_NEAR(SolveObjective(f.problem), ref,
                1e-6 * std::max(1.0, std::abs(ref)));
    // Diagonal P: the square-root path.
    Problem d = c.problem;
    SparseMatrix diag(d.num_variables(), d.num_variables());
    for (int i = 0; i < d.num_variables(); ++i) {
      diag.insert(i, i) = 0.5 + 0.1 * (i % 3);
    }
    diag.makeCompressed();
    d.P = diag;
    const double direct = SolveObjective(d);
    const CbfFile g = RoundTrip(d);
    EXPECT_NEAR(SolveObjective(g.problem), direct,
                1e-6 * std::max(1.0, std::abs(direct)));
  }
}

TEST(CbfWriter, RefusesAnIndefiniteP) {
  testing::RandomSpec spec;
  Problem pr = testing::RandomFeasible(spec).problem;
  SparseMatrix p(pr.num_variables(), pr.num_variables());
  p.insert(0, 0) = 1.0;
  p.insert(0, 1) = 3.0;
  p.insert(1, 1) = 1.0;
  p.makeCompressed();
  pr.P = p;
  std::string text;
  EXPECT_NE(WriteCbf(pr, &text).find("positive semidefinite"),
            std::string::npos);
}

}  // namespace
}  // namespace vertiplan::conic
