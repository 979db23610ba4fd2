// Multipliers carried from one mesh to a refined one (TransferDuals) and the
// warm-started mesh refinement that uses them.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "solver/nlp/dual_transfer.h"
#include "solver/nlp/mesh_refinement.h"
#include "solver/nlp/solver.h"
#include "tests/solver/nlp/test_problems.h"

namespace vertiplan::nlp {
namespace {

using transcription::Collocation;
using transcription::CollocationScheme;
using transcription::PhaseMesh;

// Stationarity of the Lagrangian, grad f + J' lambda - z_L + z_U (Ipopt's
// convention), at v, on the variables that are not fixed (Ipopt removes
// those and reports no bound multipliers for them).
Eigen::VectorXd Stationarity(Collocation& nlp, const Eigen::VectorXd& v,
                             const Eigen::VectorXd& lambda,
                             const Eigen::VectorXd& zl,
                             const Eigen::VectorXd& zu) {
  Eigen::VectorXd r(nlp.num_variables());
  nlp.Gradient(v.data(), r.data());
  std::vector<int> rows(nlp.jacobian_nnz()), cols(nlp.jacobian_nnz());
  std::vector<double> val(nlp.jacobian_nnz());
  nlp.JacobianStructure(rows.data(), cols.data());
  nlp.JacobianValues(v.data(), val.data());
  for (size_t k = 0; k < val.size(); ++k)
    r[cols[k]] += val[k] * lambda[rows[k]];
  r += zu - zl;
  Eigen::VectorXd vl, vu, gl, gu;
  nlp.Bounds(vl, vu, gl, gu);
  for (int i = 0; i < r.size(); ++i) {
    if (vl[i] == vu[i]) r[i] = 0.0;
  }
  return r;
}

class DualTransfer : public ::testing::Test {
 protected:
  void SetUp() override {
    problem_ = testing::BrachistochroneProblem(2.0, 1.0);
    solved_ = Solve(problem_, {PhaseMesh::Uniform(6)}, Settings{},
                    testing::BrachistochroneGuess());
    ASSERT_TRUE(solved_.is_solved()) << solved_.message;
    ASSERT_EQ(from_.Setup(problem_, {PhaseMesh::Uniform(6)},
                          CollocationScheme::kHermiteSimpson),
              "");
  }
  transcription::CollocationProblem problem_;
  Result solved_;
  Collocation from_;
};

TEST_F(DualTransfer, SameMeshGivesTheSameMultipliers) {
  Eigen::VectorXd lam, zl, zu;
  ASSERT_TRUE(TransferDuals(from_, solved_.lambda, solved_.z_lower,
                            solved_.z_upper, from_, lam, zl, zu));
  EXPECT_LE((lam - solved_.lambda).cwiseAbs().maxCoeff(),
            1e-12 * (1.0 + solved_.lambda.cwiseAbs().maxCoeff()));
  EXPECT_LE((zl - solved_.z_lower).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LE((zu - solved_.z_upper).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_F(DualTransfer, RefinedMeshKeepsTheUnchangedIntervalsAndNearlyStationary) {
  // Interval 2 in three, interval 4 in two.
  const PhaseMesh refined = PhaseMesh::Uniform(6).Split({1, 1, 3, 1, 2, 1});
  Collocation to;
  ASSERT_EQ(to.Setup(problem_, {refined}, CollocationScheme::kHermiteSimpson),
            "");
  Eigen::VectorXd lam, zl, zu;
  ASSERT_TRUE(TransferDuals(from_, solved_.lambda, solved_.z_lower,
                            solved_.z_upper, to, lam, zl, zu));
  ASSERT_EQ(lam.size(), to.num_constraints());
  ASSERT_EQ(zl.size(), to.num_variables());
  // Old interval 0 and 5 are new intervals 0 and 8: both defect blocks keep
  // their multipliers (their middles and widths are unchanged).
  for (const auto& [old_k, new_k] : {std::pair{0, 0}, std::pair{5, 8}}) {
    for (int blk = 0; blk < 2; ++blk) {
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(
            lam[to.defect_row(0, new_k, blk) + i],
            solved_.lambda[from_.defect_row(0, old_k, blk) + i],
            1e-12 * (1.0 +
                     std::abs(
                         solved_.lambda[from_.defect_row(0, old_k, blk) + i])));
      }
    }
  }
  // An independent check: on the refined mesh the transferred multipliers
  // nearly satisfy the stationarity of the Lagrangian at the interpolated
  // solution, where none (zero) leave the objective gradient.
  const Eigen::VectorXd v = to.Pack(solved_.solution);
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(to.num_constraints());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(to.num_variables());
  const double with =
      Stationarity(to, v, lam, zl, zu).lpNorm<Eigen::Infinity>();
  const double without =
      Stationarity(to, v, none, zero, zero).lpNorm<Eigen::Infinity>();
  EXPECT_GT(without, 0.1);
  EXPECT_LT(with, 0.1 * without);
  // The solution itself, for scale.
  EXPECT_LT(Stationarity(from_, solved_.x, solved_.lambda, solved_.z_lower,
                         solved_.z_upper)
                .lpNorm<Eigen::Infinity>(),
            1e-6);
  // Mismatched inputs are refused, nothing written.
  Eigen::VectorXd short_lambda = solved_.lambda.head(3), out;
  EXPECT_FALSE(TransferDuals(from_, short_lambda, solved_.z_lower,
                             solved_.z_upper, to, out, zl, zu));
  EXPECT_EQ(out.size(), 0);
}

// Iterations of the passes after the first (the warm-started ones).
int LaterPassIterations(const RefinementResult& r) {
  int sum = 0;
  for (size_t i = 1; i < r.passes.size(); ++i)
    sum += r.passes[i].nlp_iterations;
  return sum;
}

TEST(WarmRefinement, SameOptimumInFewerIterationsThanCold) {
  const auto pr = testing::BrachistochroneProblem(2.0, 1.0);
  MeshRefinementSettings m;
  m.tolerance = 1e-7;
  const RefinementResult cold =
      SolveWithMeshRefinement(pr, {PhaseMesh::Uniform(4)}, Settings{}, m,
                              testing::BrachistochroneGuess());
  m.warm_start_duals = true;
  const RefinementResult warm =
      SolveWithMeshRefinement(pr, {PhaseMesh::Uniform(4)}, Settings{}, m,
                              testing::BrachistochroneGuess());
  ASSERT_TRUE(cold.is_solved()) << cold.message;
  ASSERT_TRUE(warm.is_solved()) << warm.message;
  ASSERT_GT(warm.passes.size(), 1u);
  const double exact = testing::BrachistochroneTime(2.0, 1.0, 9.81);
  EXPECT_NEAR(warm.final.objective, exact, 1e-6 * exact);
  EXPECT_LE(warm.max_error, 1e-7);
  // The first pass is the same cold solve; the later ones start from the
  // primal-dual point of the previous.
  EXPECT_EQ(warm.passes[0].nlp_iterations, cold.passes[0].nlp_iterations);
  EXPECT_LT(LaterPassIterations(warm), LaterPassIterations(cold));
}

TEST(WarmRefinement, ScaledTerminationLeavesColdSolvesAloneAndKeepsTheOptimum) {
  const auto pr = testing::BrachistochroneProblem(2.0, 1.0);
  MeshRefinementSettings m;
  m.tolerance = 1e-7;
  m.warm_start_duals = true;
  Settings plain, scaled;
  scaled.warm_start_scaled_termination = true;
  const RefinementResult a = SolveWithMeshRefinement(
      pr, {PhaseMesh::Uniform(4)}, plain, m, testing::BrachistochroneGuess());
  const RefinementResult b = SolveWithMeshRefinement(
      pr, {PhaseMesh::Uniform(4)}, scaled, m, testing::BrachistochroneGuess());
  ASSERT_TRUE(a.is_solved()) << a.message;
  ASSERT_TRUE(b.is_solved()) << b.message;
  ASSERT_GT(b.passes.size(), 1u);
  // The first pass is cold: the option must not reach it.
  EXPECT_EQ(b.passes[0].nlp_iterations, a.passes[0].nlp_iterations);
  EXPECT_EQ(b.passes[0].objective, a.passes[0].objective);
  // Warm passes stop on the scaled error alone: never later, same optimum.
  EXPECT_LE(LaterPassIterations(b), LaterPassIterations(a));
  const double exact = testing::BrachistochroneTime(2.0, 1.0, 9.81);
  EXPECT_NEAR(b.final.objective, exact, 1e-6 * exact);
  EXPECT_LE(b.max_error, 1e-7);
}

}  // namespace
}  // namespace vertiplan::nlp
