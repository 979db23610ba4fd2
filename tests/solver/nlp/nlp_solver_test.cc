// Ipopt solves of problems with known optima: rest-to-rest double integrator
// (J = 12, one and two phases), Brachistochrone (cycloid time), plus status
// mapping, cancellation and warm start.

#include <gtest/gtest.h>

#include <algorithm>

#include "solver/nlp/interval_error.h"
#include "solver/nlp/mesh_refinement.h"
#include "solver/nlp/solver.h"
#include "tests/solver/nlp/test_problems.h"

namespace vertiplan::nlp {
namespace {

using transcription::CollocationScheme;
using transcription::PhaseMesh;

InitialGuess LinearGuess(const transcription::CollocationProblem& pr,
                         std::vector<double> dur) {
  InitialGuess g;
  g.durations = std::move(dur);
  g.function = [&pr](int p, double s, Eigen::Ref<Eigen::VectorXd> x,
                     Eigen::Ref<Eigen::VectorXd> u) {
    // Straight line between the fixed ends of the whole problem, by phase.
    const double n = static_cast<double>(pr.phases.size());
    const double w = (p + s) / n;
    const auto& a = pr.phases.front().x0_lower;
    const auto& b = pr.phases.back().xf_lower;
    x = (1 - w) * a + w * b;
    u.setConstant(0.1);
  };
  return g;
}

TEST(NlpSolver, RestToRestHermiteSimpsonIsExact) {
  const auto pr = testing::RestToRest(1);
  Settings s;
  const Result r =
      Solve(pr, {PhaseMesh::Uniform(10)}, s, LinearGuess(pr, {1.0}));
  ASSERT_TRUE(r.is_solved()) << r.message;
  // The optimal states are cubic and the control linear: Hermite-Simpson is
  // exact.
  EXPECT_NEAR(r.objective, 12.0, 1e-6);
  const auto& ph = r.solution.phases[0];
  for (int j = 0; j < ph.num_points(); ++j) {
    EXPECT_NEAR(ph.u(0, j), 6.0 - 12.0 * ph.t(j), 1e-5);
  }
  EXPECT_GT(r.iterations, 0);
  EXPECT_FALSE(r.history.empty());
}

TEST(NlpSolver, RestToRestTrapezoidalConvergesAtSecondOrder) {
  const auto pr = testing::RestToRest(1);
  Settings s;
  s.scheme = CollocationScheme::kTrapezoidal;
  const Result a =
      Solve(pr, {PhaseMesh::Uniform(10)}, s, LinearGuess(pr, {1.0}));
  const Result b =
      Solve(pr, {PhaseMesh::Uniform(20)}, s, LinearGuess(pr, {1.0}));
  ASSERT_TRUE(a.is_solved() && b.is_solved());
  const double ea = std::abs(a.objective - 12.0),
               eb = std::abs(b.objective - 12.0);
  EXPECT_LT(eb, 0.2);
  EXPECT_GT(ea, 0.0);
  EXPECT_NEAR(ea / eb, 4.0, 0.5);  // halving h divides the error by 4
}

TEST(NlpSolver, TwoPhasesWithFreeSplitAndTotalTime) {
  const auto pr = testing::RestToRest(2);
  for (auto scheme :
       {CollocationScheme::kHermiteSimpson, CollocationScheme::kTrapezoidal}) {
    Settings s;
    s.scheme = scheme;
    const Result r = Solve(pr, {PhaseMesh::Uniform(20), PhaseMesh::Uniform(20)},
                           s, LinearGuess(pr, {0.3, 0.7}));
    ASSERT_TRUE(r.is_solved()) << r.message;
    EXPECT_NEAR(r.objective, 12.0,
                scheme == CollocationScheme::kHermiteSimpson ? 1e-6 : 0.05);
    const auto& p0 = r.solution.phases[0];
    const auto& p1 = r.solution.phases[1];
    EXPECT_NEAR(p0.duration + p1.duration, 1.0, 1e-8);
    EXPECT_NEAR((p0.x.col(p0.num_points() - 1) - p1.x.col(0)).norm(), 0.0,
                1e-8);
    EXPECT_NEAR(p1.t0, p0.duration, 1e-12);
  }
}

TEST(NlpSolver, BrachistochroneMatchesCycloid) {
  const double X = 2.0, Y = 1.0;
  const auto pr = testing::BrachistochroneProblem(X, Y);
  Settings s;
  const InitialGuess g = testing::BrachistochroneGuess(X, Y);
  const Result r = Solve(pr, {PhaseMesh::Uniform(30)}, s, g);
  ASSERT_TRUE(r.is_solved()) << r.message;
  const double exact = testing::BrachistochroneTime(X, Y, 9.81);
  EXPECT_NEAR(r.objective, exact, 1e-5 * exact);
  EXPECT_NEAR(r.solution.phases[0].duration, exact, 1e-5 * exact);
}

TEST(NlpSolver, CancelCallbackStopsTheSolve) {
  const auto pr = testing::BrachistochroneProblem(2.0, 1.0);
  Settings s;
  int calls = 0;
  s.cancel = [&calls] { return ++calls >= 3; };
  const InitialGuess g = testing::BrachistochroneGuess();
  const Result r = Solve(pr, {PhaseMesh::Uniform(30)}, s, g);
  EXPECT_EQ(r.status, Status::kCancelled);
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(r.history.size(), 3u);
}

TEST(NlpSolver, PassedDeadlineStopsAtFirstIteration) {
  const auto pr = testing::BrachistochroneProblem(2.0, 1.0);
  Settings s;
  s.deadline = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  const InitialGuess g = testing::BrachistochroneGuess();
  const Result r = Solve(pr, {PhaseMesh::Uniform(30)}, s, g);
  EXPECT_EQ(r.status, Status::kTimeLimit);
  EXPECT_EQ(r.history.size(), 1u);
}

TEST(MeshRefinement, BrachistochroneMeetsToleranceByReintegration) {
  const auto pr = testing::BrachistochroneProblem(2.0, 1.0);
  const InitialGuess g = testing::BrachistochroneGuess();
  MeshRefinementSettings m;
  m.tolerance = 1e-7;
  const RefinementResult r =
      SolveWithMeshRefinement(pr, {PhaseMesh::Uniform(4)}, Settings{}, m, g);
  ASSERT_TRUE(r.is_solved()) << r.message;
  EXPECT_GT(r.passes.size(), 1u);
  EXPECT_LE(r.max_error, 1e-7);
  EXPECT_LE(MaxError(IntervalErrors(pr, r.final.solution)), 1e-7);
  // Only intervals that missed the tolerance were split: the mesh is not
  // uniform.
  const auto& f = r.final.solution.phases[0].mesh.fractions;
  EXPECT_GT(*std::max_element(f.begin(), f.end()),
            *std::min_element(f.begin(), f.end()));
  const double exact = testing::BrachistochroneTime(2.0, 1.0, 9.81);
  EXPECT_NEAR(r.final.objective, exact, 1e-6 * exact);
  // The error estimate falls pass after pass.
  EXPECT_LT(r.passes.back().max_error, r.passes.front().max_error);

  m.max_passes = 1;
  const RefinementResult one =
      SolveWithMeshRefinement(pr, {PhaseMesh::Uniform(4)}, Settings{}, m, g);
  EXPECT_EQ(one.status, Status::kMeshNotConverged);
  EXPECT_GT(one.max_error, 1e-7);
  m.tolerance = -1.0;
  EXPECT_EQ(
      SolveWithMeshRefinement(pr, {PhaseMesh::Uniform(4)}, Settings{}, m, g)
          .status,
      Status::kInvalidInput);
}

TEST(NlpSolver, InvalidInputsAreReportedNotThrown) {
  const auto pr = testing::RestToRest(1);
  Settings s;
  s.tolerance = -1.0;
  Result r = Solve(pr, {PhaseMesh::Uniform(10)}, s, LinearGuess(pr, {1.0}));
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_NE(r.message.find("tolerance"), std::string::npos);
  r = Solve(pr, {PhaseMesh::Uniform(10), PhaseMesh::Uniform(3)}, Settings{},
            LinearGuess(pr, {1.0}));
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_NE(r.message.find("meshes"), std::string::npos);
  r = Solve(pr, {PhaseMesh::Uniform(10)}, Settings{}, InitialGuess{});
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_FALSE(r.is_solved());
}

TEST(NlpSolver, MaxIterationsIsMapped) {
  const auto pr = testing::BrachistochroneProblem(2.0, 1.0);
  Settings s;
  s.max_iterations = 2;
  const InitialGuess g = testing::BrachistochroneGuess();
  const Result r = Solve(pr, {PhaseMesh::Uniform(30)}, s, g);
  EXPECT_EQ(r.status, Status::kMaxIterations);
}

TEST(NlpSolver, WarmStartWithMultipliersTakesFewerIterations) {
  const auto pr = testing::BrachistochroneProblem(2.0, 1.0);
  Settings s;
  const InitialGuess g = testing::BrachistochroneGuess();
  const Result cold = Solve(pr, {PhaseMesh::Uniform(30)}, s, g);
  ASSERT_TRUE(cold.is_solved());
  InitialGuess warm;
  warm.x = cold.x;
  warm.lambda = cold.lambda;
  warm.z_lower = cold.z_lower;
  warm.z_upper = cold.z_upper;
  const Result again = Solve(pr, {PhaseMesh::Uniform(30)}, s, warm);
  ASSERT_TRUE(again.is_solved()) << again.message;
  EXPECT_LT(again.iterations, cold.iterations);
  EXPECT_NEAR(again.objective, cold.objective, 1e-8);
  // Primal-only warm start from the solution on another mesh.
  InitialGuess interp;
  interp.solution = &cold.solution;
  const Result fine = Solve(pr, {PhaseMesh::Uniform(45)}, s, interp);
  ASSERT_TRUE(fine.is_solved());
  EXPECT_LT(fine.iterations, cold.iterations);
}

}  // namespace
}  // namespace vertiplan::nlp
