#include <gtest/gtest.h>

#include <cmath>

#include "solver/models/tiltwing.h"
#include "solver/models/tiltwing_trim.h"

namespace vertiplan::models {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kDeg = M_PI / 180.0;

// States spread over the envelope: hover, slow post-stall transition, fast
// wing-borne, near-rest with idling rotors, and a rolled/yawed turn.
std::vector<std::pair<VectorXd, VectorXd>> SamplePoints() {
  std::vector<std::pair<VectorXd, VectorXd>> pts;
  auto make = [&](std::initializer_list<double> xs,
                  std::initializer_list<double> us) {
    VectorXd x(kNumTiltwingStates), u(kNumActuators);
    int i = 0;
    for (double v : xs) x[i++] = v;
    i = 0;
    for (double v : us) u[i++] = v;
    pts.emplace_back(x, u);
  };
  make({0.1, 0.0, -0.2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 232, 232,
        218, 218, 89 * kDeg, 0.0, 0.0},
       {5.0, -3.0, 2.0, 1.0, -0.1, 0.2, 0.1});
  make({11.0, 0.5, -1.5, 0.05, -0.1, 0.02, 0.05, -0.03, 0.1, 20.0, 1.0, -30.0,
        227, 225, 214, 213, 60 * kDeg, 3 * kDeg, -2 * kDeg},
       {-20.0, 10.0, 5.0, 0.0, -0.3, 0.5, -0.4});
  make({46.0, -1.0, 2.0, -0.1, 0.05, 0.1, 0.3, 0.05, 1.2, 800.0, 200.0, -300.0,
        169, 170, 168, 171, 7 * kDeg, -5 * kDeg, -1 * kDeg},
       {1.0, 2.0, 3.0, 4.0, 0.1, 0.2, 0.3});
  make({20.0, 0.0, 3.0, 0.0, 0.0, 0.0, 0.0, 0.1, 0.0, -500.0, 0.0, -80.0, 30,
        30, 25, 25, 40 * kDeg, 0.0, 10 * kDeg},
       {-50.0, -50.0, -40.0, -40.0, 0.8, 0.0, 0.0});
  make({-3.0, 2.0, 4.0, 0.2, -0.3, 0.4, -0.2, 0.1, -0.5, 10.0, -5.0, -3.0, 200,
        190, 205, 180, 85 * kDeg, 15 * kDeg, -15 * kDeg},
       {100.0, -100.0, 50.0, -50.0, -0.5, 1.0, -1.0});
  return pts;
}

TEST(TiltwingModel, ParametersValidate) {
  EXPECT_EQ(TiltwingParameters{}.Validate(), "");
  EXPECT_EQ(TiltwingLimits{}.Validate(), "");
  TiltwingParameters p;
  p.blown_fraction = 1.2;
  EXPECT_NE(p.Validate().find("blown_fraction"), std::string::npos);
  p = {};
  p.mass_kg = -1.0;
  EXPECT_NE(p.Validate().find("mass_kg"), std::string::npos);
}

TEST(TiltwingModel, PolarMatchesReferenceSamples) {
  // tiltwing reference spec section 2 item 4 (script output).
  const TiltwingParameters p;
  const double alpha[] = {0, 10, 15, 20, 30, 45, 90};
  const double cl_ref[] = {0.000, 0.670, 0.932, 0.591, 0.546, 0.630, 0.000};
  const double cd_ref[] = {0.012, 0.036, 0.069, 0.149, 0.327, 0.642, 1.272};
  for (int i = 0; i < 7; ++i) {
    double cl, cd, cm;
    tiltwing_detail::Polar<double>(p, alpha[i] * kDeg, &cl, &cd, &cm);
    EXPECT_NEAR(cl, cl_ref[i], 1.5e-3) << alpha[i];
    EXPECT_NEAR(cd, cd_ref[i], 1.5e-3) << alpha[i];
  }
  // Smooth CL_max = 0.935 near 15.5 deg gives V_s = 35 m/s (Table 3).
  double best = 0.0;
  for (double a = 0.0; a < 0.6; a += 1e-4) {
    double cl, cd, cm;
    tiltwing_detail::Polar<double>(p, a, &cl, &cd, &cm);
    best = std::max(best, cl);
  }
  const double vs =
      std::sqrt(2.0 * p.mass_kg * p.gravity_mps2 /
                (p.air_density_kgpm3 * p.reference_area_m2() * best));
  EXPECT_NEAR(best, 0.935, 2e-3);
  EXPECT_NEAR(vs, 35.0, 0.1);
}

TEST(TiltwingModel, StaticPropellerAtMaxSpeedHitsTorqueAndPowerLimits) {
  // Table 6 limits come out of the calibration: 1198 N, 101.9 Nm, 29.9 kW.
  TiltwingParameters p;
  p.allow_regeneration = true;
  const TiltwingModel m(p);
  VectorXd x = VectorXd::Zero(kNumTiltwingStates);
  const double wmax = TiltwingLimits{}.omega_max_radps;
  for (int g = 0; g < 4; ++g) x[kActuator0 + g] = wmax;
  x[kActuator0 + kTilt] = 0.0;
  const TiltwingLoads<double> l =
      m.Loads<double>(x, VectorXd::Zero(kNumActuators));
  EXPECT_NEAR(l.thrust[0], 1198.0, 1.0);
  EXPECT_NEAR(l.motor_torque[0], 101.9, 0.1);
  EXPECT_NEAR(l.motor_power[0], 29.9e3, 0.1e3);
  EXPECT_NEAR(8 * l.thrust[0] / (p.mass_kg * p.gravity_mps2), 1.70, 0.01);
}

TEST(TiltwingModel, HoverTrimReproducesReference) {
  const TiltwingModel m;
  const TiltwingTrim t = TrimTiltwing(m, 0.0, TrimMode::kDifferentialThrust,
                                      {M_PI / 2, 225.0, 225.0});
  // Tilt is not an unknown in hover (it is fixed at 90 deg by the guess, and
  // Fx = 0 by symmetry); Newton handles the singular column via full LU.
  ASSERT_TRUE(t.converged) << t.residual;
  EXPECT_NEAR(t.actuators[kOmega12], 232.3, 0.15);
  EXPECT_NEAR(t.actuators[kOmega56], 218.2, 0.15);
  EXPECT_NEAR(t.front_thrust_n, 752.0, 1.0);
  EXPECT_NEAR(t.rear_thrust_n, 663.0, 1.0);
  EXPECT_NEAR(t.electric_power_w, 127.8e3, 0.2e3);
  // The dynamics at the trim are an equilibrium.
  VectorXd x = TrimState(0.0, 0.0, t.actuators);
  VectorXd f(kNumTiltwingStates);
  m.Evaluate(x, VectorXd::Zero(7), VectorXd(0), f);
  EXPECT_LT(f.head(6).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(TiltwingModel, CruiseTrimAt46ReproducesReference) {
  const TiltwingModel m;
  const TiltwingTrim t =
      TrimTiltwing(m, 46.0, TrimMode::kElevator, {8 * kDeg, 170.0, 0.0});
  ASSERT_TRUE(t.converged) << t.residual;
  EXPECT_NEAR(t.actuators[kTilt] / kDeg, 7.3, 0.06);
  EXPECT_NEAR(t.actuators[kOmega12], 169.1, 0.15);
  EXPECT_NEAR(t.actuators[kElevator] / kDeg, -0.87, 0.01);
  EXPECT_NEAR(t.front_thrust_n, 97.0, 1.0);
  EXPECT_NEAR(t.blown_alpha_rad / kDeg, 7.6, 0.06);
  EXPECT_NEAR(t.electric_power_w, 54.5e3, 0.1e3);
  // Thrust-borne branch at 11 m/s: wing post-stall (26 deg), 129.4 kW.
  const TiltwingTrim s = TrimTiltwing(m, 11.0, TrimMode::kDifferentialThrust,
                                      {75 * kDeg, 227.0, 214.0});
  ASSERT_TRUE(s.converged) << s.residual;
  EXPECT_NEAR(s.actuators[kTilt] / kDeg, 73.1, 0.1);
  EXPECT_NEAR(s.blown_alpha_rad / kDeg, 26.2, 0.1);
  EXPECT_NEAR(s.electric_power_w, 129.4e3, 0.2e3);
}

void CentralDifferences(const ocp::DynamicsModel& m, const VectorXd& x,
                        const VectorXd& u, MatrixXd* A, MatrixXd* B) {
  const int nx = m.num_states(), nu = m.num_controls();
  A->resize(nx, nx);
  B->resize(nx, nu);
  VectorXd fp(nx), fm(nx);
  for (int j = 0; j < nx + nu; ++j) {
    VectorXd xp = x, xm = x, up = u, um = u;
    const double h = 1e-6 * std::max(1.0, std::abs(j < nx ? x[j] : u[j - nx]));
    (j < nx ? xp[j] : up[j - nx]) += h;
    (j < nx ? xm[j] : um[j - nx]) -= h;
    m.Evaluate(xp, up, VectorXd(0), fp);
    m.Evaluate(xm, um, VectorXd(0), fm);
    (j < nx ? A->col(j) : B->col(j - nx)) = (fp - fm) / (2 * h);
  }
}

TEST(TiltwingModel, JacobianMatchesFiniteDifferencesAndPattern) {
  const TiltwingModel m;
  const int nx = kNumTiltwingStates, nu = kNumActuators;
  Eigen::MatrixXi pa(nx, nx), pb(nx, nu);
  m.JacobianPattern(pa, pb);
  for (const auto& [x, u] : SamplePoints()) {
    VectorXd f(nx);
    MatrixXd A(nx, nx), B(nx, nu), Afd, Bfd;
    m.Linearize(x, u, VectorXd(0), f, A, B);
    CentralDifferences(m, x, u, &Afd, &Bfd);
    VectorXd f2(nx);
    m.Evaluate(x, u, VectorXd(0), f2);
    EXPECT_LT((f - f2).cwiseAbs().maxCoeff(), 1e-12);
    for (int r = 0; r < nx; ++r) {
      for (int c = 0; c < nx; ++c) {
        EXPECT_NEAR(A(r, c), Afd(r, c), 1e-5 * (1.0 + std::abs(A(r, c))))
            << r << "," << c;
        if (pa(r, c) == 0) {
          EXPECT_EQ(A(r, c), 0.0) << r << "," << c;
        }
      }
      for (int c = 0; c < nu; ++c) {
        EXPECT_NEAR(B(r, c), Bfd(r, c), 1e-5 * (1.0 + std::abs(B(r, c))))
            << r << "," << c;
        if (pb(r, c) == 0) {
          EXPECT_EQ(B(r, c), 0.0) << r << "," << c;
        }
      }
    }
  }
}

TEST(TiltwingModel, SecondDerivativesMatchFiniteDifferencesOfAd1) {
  // Ad2 (nested) Hessian of each xdot component against central differences
  // of the Ad1 gradient.
  const TiltwingModel m;
  const int nx = kNumTiltwingStates, nu = kNumActuators, n = nx + nu;
  auto gradient = [&](const VectorXd& z, int row) {
    ocp::Ad1Vector xa(nx), ua(nu), pa(0), out(nx);
    for (int i = 0; i < n; ++i) {
      (i < nx ? xa[i] : ua[i - nx]) = ocp::Ad1(z[i], VectorXd::Unit(n, i));
    }
    m.Evaluate(xa, ua, pa, out);
    return VectorXd(out[row].derivatives());
  };
  for (const auto& [x, u] : SamplePoints()) {
    VectorXd z(n);
    z << x, u;
    ocp::Ad2Vector xa(nx), ua(nu), pa(0), out(nx);
    for (int i = 0; i < n; ++i) {
      ocp::Ad1 inner(z[i], VectorXd::Unit(n, i));
      ocp::Ad1Vector outer(n);
      for (int k = 0; k < n; ++k) {
        outer[k] = ocp::Ad1(k == i ? 1.0 : 0.0, VectorXd::Zero(n));
      }
      (i < nx ? xa[i] : ua[i - nx]) = ocp::Ad2(inner, outer);
    }
    m.Evaluate(xa, ua, pa, out);
    for (int row : {kU, kW, kQ, kR}) {
      MatrixXd H(n, n);
      for (int k = 0; k < n; ++k) {
        H.row(k) = out[row].derivatives()[k].derivatives().transpose();
      }
      for (int k = 0; k < n; ++k) {
        VectorXd zp = z, zm = z;
        const double h = 1e-5 * std::max(1.0, std::abs(z[k]));
        zp[k] += h;
        zm[k] -= h;
        const VectorXd col = (gradient(zp, row) - gradient(zm, row)) / (2 * h);
        for (int r = 0; r < n; ++r) {
          EXPECT_NEAR(H(r, k), col[r], 2e-4 * (1.0 + std::abs(col[r])))
              << "row " << row << " d2/d" << r << "d" << k;
        }
      }
      EXPECT_LT((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-9);
    }
  }
}

// Largest change of any Jacobian entry between neighbouring points of a
// sweep x(s), s in [0, 1], with the given number of steps.
template <class F>
double WorstJacobianJump(const TiltwingModel& m, F state_at, int steps) {
  const int nx = kNumTiltwingStates, nu = kNumActuators;
  MatrixXd A0;
  double worst = 0.0;
  for (int k = 0; k <= steps; ++k) {
    const VectorXd x = state_at(static_cast<double>(k) / steps);
    VectorXd f(nx);
    MatrixXd A(nx, nx), B(nx, nu);
    m.Linearize(x, VectorXd::Zero(nu), VectorXd(0), f, A, B);
    EXPECT_TRUE(A.allFinite());
    if (k > 0) worst = std::max(worst, (A - A0).cwiseAbs().maxCoeff());
    A0 = A;
  }
  return worst;
}

TEST(TiltwingModel, DerivativesAreContinuousThroughStallAndTilt) {
  // C1: along sweeps of tilt (0..90 deg, crossing stall on every strip) and
  // of airspeed through zero at hover, the largest Jacobian change between
  // neighbours halves when the step halves (Lipschitz derivative). A kink
  // would leave an O(1) jump that does not shrink with the step.
  const TiltwingModel m;
  const int nx = kNumTiltwingStates;
  for (double speed : {0.0, 8.0, 20.0}) {
    auto tilt_sweep = [&](double s) {
      VectorXd x = VectorXd::Zero(nx);
      x[kU] = speed;
      x[kW] = 1.0;
      for (int g = 0; g < 4; ++g) x[kActuator0 + g] = 200.0;
      x[kActuator0 + kTilt] = M_PI / 2 * s;
      return x;
    };
    const double coarse = WorstJacobianJump(m, tilt_sweep, 400);
    const double fine = WorstJacobianJump(m, tilt_sweep, 800);
    EXPECT_GT(coarse / fine, 1.6) << "speed " << speed;
  }
  auto speed_sweep = [&](double s) {
    VectorXd x = VectorXd::Zero(nx);
    x[kU] = 2.0 * (s - 0.5);
    x[kW] = 1.2 * (s - 0.5);
    for (int g = 0; g < 4; ++g) x[kActuator0 + g] = 225.0;
    x[kActuator0 + kTilt] = M_PI / 2;
    return x;
  };
  const double coarse = WorstJacobianJump(m, speed_sweep, 400);
  const double fine = WorstJacobianJump(m, speed_sweep, 800);
  EXPECT_GT(coarse / fine, 1.6);
}

}  // namespace
}  // namespace vertiplan::models
