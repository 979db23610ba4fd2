// Exact sparse Jacobian and Hessian of the transcription against central
// finite differences, for both schemes, on a nonlinear two-phase problem.

#include <gtest/gtest.h>

#include <map>
#include <random>

#include "solver/transcription/collocation.h"
#include "tests/solver/nlp/test_problems.h"

namespace vertiplan::nlp {
namespace {

using transcription::Collocation;
using transcription::CollocationScheme;
using transcription::PhaseMesh;

Eigen::VectorXd RandomPoint(const Collocation& nlp, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  Eigen::VectorXd v(nlp.num_variables());
  for (int i = 0; i < v.size(); ++i) v[i] = d(rng);
  for (size_t p = 0; p < nlp.meshes().size(); ++p)
    v[nlp.duration_index(p)] = 0.8 + 0.2 * p;
  return v;
}

Eigen::MatrixXd DenseJacobian(Collocation& nlp, const Eigen::VectorXd& v) {
  std::vector<int> r(nlp.jacobian_nnz()), c(nlp.jacobian_nnz());
  std::vector<double> val(nlp.jacobian_nnz());
  nlp.JacobianStructure(r.data(), c.data());
  nlp.JacobianValues(v.data(), val.data());
  Eigen::MatrixXd J =
      Eigen::MatrixXd::Zero(nlp.num_constraints(), nlp.num_variables());
  for (size_t k = 0; k < r.size(); ++k) J(r[k], c[k]) += val[k];
  return J;
}

// Gradient of obj_factor * f + lambda' g.
Eigen::VectorXd LagrangianGradient(Collocation& nlp, const Eigen::VectorXd& v,
                                   double sf, const Eigen::VectorXd& lambda) {
  Eigen::VectorXd g(nlp.num_variables());
  nlp.Gradient(v.data(), g.data());
  return sf * g + DenseJacobian(nlp, v).transpose() * lambda;
}

class DerivativeTest : public ::testing::TestWithParam<CollocationScheme> {};

TEST_P(DerivativeTest, JacobianMatchesFiniteDifferences) {
  const auto problem = testing::ContrivedProblem();
  Collocation nlp;
  ASSERT_EQ(
      nlp.Setup(problem, {PhaseMesh::Uniform(3), PhaseMesh{{0.2, 0.5, 0.3}}},
                GetParam()),
      "");
  const Eigen::VectorXd v = RandomPoint(nlp, 7);
  const Eigen::MatrixXd J = DenseJacobian(nlp, v);
  const double eps = 1e-6;
  Eigen::VectorXd gp(nlp.num_constraints()), gm(nlp.num_constraints());
  double worst = 0.0;
  for (int i = 0; i < nlp.num_variables(); ++i) {
    Eigen::VectorXd vp = v, vm = v;
    vp[i] += eps;
    vm[i] -= eps;
    nlp.Constraints(vp.data(), gp.data());
    nlp.Constraints(vm.data(), gm.data());
    const Eigen::VectorXd fd = (gp - gm) / (2 * eps);
    worst = std::max(worst, (fd - J.col(i)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-6);
  // The structure is sparse: far fewer entries than the dense matrix.
  EXPECT_LT(nlp.jacobian_nnz(),
            nlp.num_constraints() * nlp.num_variables() / 4);
}

TEST_P(DerivativeTest, ObjectiveGradientMatchesFiniteDifferences) {
  const auto problem = testing::ContrivedProblem();
  Collocation nlp;
  ASSERT_EQ(nlp.Setup(problem, {PhaseMesh::Uniform(2), PhaseMesh::Uniform(3)},
                      GetParam()),
            "");
  const Eigen::VectorXd v = RandomPoint(nlp, 11);
  Eigen::VectorXd g(nlp.num_variables());
  nlp.Gradient(v.data(), g.data());
  const double eps = 1e-6;
  for (int i = 0; i < nlp.num_variables(); ++i) {
    Eigen::VectorXd vp = v, vm = v;
    vp[i] += eps;
    vm[i] -= eps;
    const double fd =
        (nlp.Objective(vp.data()) - nlp.Objective(vm.data())) / (2 * eps);
    EXPECT_NEAR(g[i], fd, 1e-6 * (1 + std::abs(fd))) << "variable " << i;
  }
}

TEST_P(DerivativeTest, HessianOfLagrangianMatchesFiniteDifferences) {
  const auto problem = testing::ContrivedProblem();
  Collocation nlp;
  ASSERT_EQ(nlp.Setup(problem, {PhaseMesh::Uniform(2), PhaseMesh{{0.6, 0.4}}},
                      GetParam()),
            "");
  const Eigen::VectorXd v = RandomPoint(nlp, 3);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  Eigen::VectorXd lambda(nlp.num_constraints());
  for (int i = 0; i < lambda.size(); ++i) lambda[i] = d(rng);
  const double sf = 0.7;

  std::vector<int> r(nlp.hessian_nnz()), c(nlp.hessian_nnz());
  std::vector<double> val(nlp.hessian_nnz());
  nlp.HessianStructure(r.data(), c.data());
  nlp.HessianValues(v.data(), sf, lambda.data(), val.data());
  Eigen::MatrixXd H =
      Eigen::MatrixXd::Zero(nlp.num_variables(), nlp.num_variables());
  for (size_t k = 0; k < r.size(); ++k) {
    ASSERT_GE(r[k], c[k]) << "Hessian entries must be in the lower triangle";
    H(r[k], c[k]) += val[k];
    if (r[k] != c[k]) H(c[k], r[k]) += val[k];
  }
  const double eps = 1e-6;
  double worst = 0.0;
  for (int i = 0; i < nlp.num_variables(); ++i) {
    Eigen::VectorXd vp = v, vm = v;
    vp[i] += eps;
    vm[i] -= eps;
    const Eigen::VectorXd fd = (LagrangianGradient(nlp, vp, sf, lambda) -
                                LagrangianGradient(nlp, vm, sf, lambda)) /
                               (2 * eps);
    worst = std::max(worst, (fd - H.col(i)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-5);
}

TEST_P(DerivativeTest, BrachistochroneHessianMatchesFiniteDifferences) {
  const auto problem = testing::BrachistochroneProblem(2.0, 1.0);
  Collocation nlp;
  ASSERT_EQ(nlp.Setup(problem, {PhaseMesh::Uniform(3)}, GetParam()), "");
  Eigen::VectorXd v = RandomPoint(nlp, 3);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  Eigen::VectorXd lambda(nlp.num_constraints());
  for (int i = 0; i < lambda.size(); ++i) lambda[i] = d(rng);
  std::vector<int> r(nlp.hessian_nnz()), c(nlp.hessian_nnz());
  std::vector<double> val(nlp.hessian_nnz());
  nlp.HessianStructure(r.data(), c.data());
  nlp.HessianValues(v.data(), 1.0, lambda.data(), val.data());
  Eigen::MatrixXd H =
      Eigen::MatrixXd::Zero(nlp.num_variables(), nlp.num_variables());
  for (size_t k = 0; k < r.size(); ++k) {
    H(r[k], c[k]) += val[k];
    if (r[k] != c[k]) H(c[k], r[k]) += val[k];
  }
  const double eps = 1e-6;
  double worst = 0.0;
  for (int i = 0; i < nlp.num_variables(); ++i) {
    Eigen::VectorXd vp = v, vm = v;
    vp[i] += eps;
    vm[i] -= eps;
    const Eigen::VectorXd fd = (LagrangianGradient(nlp, vp, 1.0, lambda) -
                                LagrangianGradient(nlp, vm, 1.0, lambda)) /
                               (2 * eps);
    worst = std::max(worst, (fd - H.col(i)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-5);
}

INSTANTIATE_TEST_SUITE_P(Schemes, DerivativeTest,
                         ::testing::Values(CollocationScheme::kTrapezoidal,
                                           CollocationScheme::kHermiteSimpson),
                         [](const auto& info) {
                           return transcription::ToString(info.param);
                         });

}  // namespace
}  // namespace vertiplan::nlp
