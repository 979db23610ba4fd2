#include "solver/models/ehang184.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/model_finite_differences.h"

namespace vertiplan::models {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

using test_support::ModelFiniteDifferences;

class Ehang184Jacobian
    : public ::testing::TestWithParam<std::tuple<DragLaw, bool>> {};

TEST_P(Ehang184Jacobian, AnalyticMatchesFiniteDifferencesAndAd) {
  Ehang184Parameters prm;
  prm.drag_law = std::get<0>(GetParam());
  const Ehang184 m(prm, std::get<1>(GetParam()));
  const int nx = m.num_states(), nu = m.num_controls();
  const VectorXd p(0);
  for (int trial = 0; trial < 5; ++trial) {
    VectorXd x(4);
    x << 100.0 * trial, 300.0, 13.8 - 4.0 * trial, -3.0 + 1.7 * trial;
    VectorXd u(nu);
    u.head(2) << 120.0 - 50.0 * trial, 2300.0 + 10.0 * trial;
    if (nu == 3) u[2] = 5.6e6;
    VectorXd f(nx);
    MatrixXd A(nx, nx), B(nx, nu), Afd, Bfd;
    m.Linearize(x, u, p, f, A, B);
    ModelFiniteDifferences(m, x, u, &Afd, &Bfd);
    EXPECT_LT((A - Afd).cwiseAbs().maxCoeff(), 1e-6) << A << "\n" << Afd;
    EXPECT_LT((B - Bfd).cwiseAbs().maxCoeff(), 1e-8);
    // The Ad1 path (the base-class default) gives the same Jacobians.
    MatrixXd Aad(nx, nx), Bad(nx, nu);
    VectorXd fad(nx);
    m.ocp::DynamicsModel::Linearize(x, u, p, fad, Aad, Bad);
    EXPECT_LT((A - Aad).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((B - Bad).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((f - fad).cwiseAbs().maxCoeff(), 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(
    DragAndControls, Ehang184Jacobian,
    ::testing::Combine(::testing::Values(DragLaw::kPaper, DragLaw::kOpposing),
                       ::testing::Bool()));

TEST(Ehang184, EquationsOfThePaper) {
  const Ehang184 m;
  VectorXd x(4), u(2), f(4);
  x << 5.0, 500.0, 13.83, -2.0;
  u << 100.0, 2400.0;
  m.Evaluate(x, u, VectorXd(0), f);
  const double kx = 0.5 * 1.225 * 1.0 * 2.11, kz = 0.5 * 1.225 * 1.47;
  EXPECT_DOUBLE_EQ(f[0], 13.83);
  EXPECT_DOUBLE_EQ(f[1], -2.0);
  EXPECT_NEAR(f[2], (100.0 - kx * 13.83 * 13.83) / 240.0, 1e-14);
  // Paper's drag law subtracts rho V^2 C_D S / 2 whatever the sign of V.
  EXPECT_NEAR(f[3], (2400.0 - kz * 4.0) / 240.0 - 9.81, 1e-14);
  Ehang184Parameters opp;
  opp.drag_law = DragLaw::kOpposing;
  Ehang184(opp).Evaluate(x, u, VectorXd(0), f);
  EXPECT_NEAR(f[3], (2400.0 + kz * 4.0) / 240.0 - 9.81, 1e-14);
}

TEST(Ehang184, SecondDerivativesByAd2) {
  const Ehang184 m;
  // d2(Vxdot)/dVx^2 = -2 kx / m (paper drag law).
  const int n = 6;
  ocp::Ad2Vector x(4), u(2), p(0), out(4);
  const double vals[6] = {1.0, 2.0, 13.0, -1.0, 10.0, 2000.0};
  for (int i = 0; i < n; ++i) {
    ocp::Ad1 inner(vals[i], Eigen::VectorXd::Unit(n, i));
    ocp::Ad1Vector d(n);
    for (int j = 0; j < n; ++j) {
      d[j] = ocp::Ad1(i == j ? 1.0 : 0.0, Eigen::VectorXd::Zero(n));
    }
    (i < 4 ? x[i] : u[i - 4]) = ocp::Ad2(inner, d);
  }
  m.Evaluate(x, u, p, out);
  const double kx = 0.5 * 1.225 * 2.11;
  EXPECT_NEAR(out[2].derivatives()[2].derivatives()[2], -2.0 * kx / 240.0,
              1e-14);
  EXPECT_NEAR(out[2].derivatives()[4].value(), 1.0 / 240.0, 1e-14);
}

TEST(Ehang184Parameters, ValidateNamesTheField) {
  Ehang184Parameters p;
  EXPECT_EQ(p.Validate(), "");
  p.mass_kg = -1.0;
  EXPECT_NE(p.Validate().find("mass_kg"), std::string::npos);
}

}  // namespace
}  // namespace vertiplan::models
