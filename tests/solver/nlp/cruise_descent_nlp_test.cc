// Seed 000, Problem 1 in (T, theta) by NLP: both scenarios from the straight
// line, derivatives of this transcription against finite differences, the
// mesh tolerance checked by an independent re-integration, and the two
// schemes against each other.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "solver/missions/cruise_descent_nlp.h"
#include "solver/nlp/ocp_adapter.h"
#include "solver/transcription/collocation.h"

namespace vertiplan::missions {
namespace {

using transcription::CollocationScheme;

// Fixed-step classical RK4 with many steps per interval: independent of the
// adaptive integrator inside the mesh refinement.
double Rk4IntervalError(const transcription::CollocationProblem& cp,
                        const transcription::CollocationSolution& s) {
  double worst = 0.0;
  const int step = transcription::StencilFor(s.scheme).points_per_interval;
  for (size_t p = 0; p < s.phases.size(); ++p) {
    const auto& ph = s.phases[p];
    const auto& fn = *cp.phases[p].functions;
    const Eigen::VectorXd denom =
        Eigen::VectorXd::Ones(4) + ph.x.cwiseAbs().rowwise().maxCoeff();
    Eigen::VectorXd xi(4), ui(2), z(6), out(fn.num_outputs());
    for (int k = 0; k < ph.mesh.num_intervals(); ++k) {
      const double h = ph.duration * ph.mesh.fractions[k];
      auto f = [&](double t, const Eigen::VectorXd& x) {
        s.SampleInterval(static_cast<int>(p), k, std::clamp(t / h, 0.0, 1.0),
                         xi, ui);
        z << x, ui;
        fn.Evaluate(z, out);
        return Eigen::VectorXd(out.head(4));
      };
      constexpr int kSteps = 400;
      const double dt = h / kSteps;
      Eigen::VectorXd x = ph.x.col(k * step);
      for (int i = 0; i < kSteps; ++i) {
        const double t = i * dt;
        const Eigen::VectorXd k1 = f(t, x), k2 = f(t + dt / 2, x + dt / 2 * k1),
                              k3 = f(t + dt / 2, x + dt / 2 * k2),
                              k4 = f(t + dt, x + dt * k3);
        x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
        if ((i + 1) % (kSteps / 4) == 0) {
          s.SampleInterval(static_cast<int>(p), k, (i + 1.0) / kSteps, xi, ui);
          worst = std::max(worst,
                           (xi - x).cwiseAbs().cwiseQuotient(denom).maxCoeff());
        }
      }
    }
  }
  return worst;
}

void ExpectFeasible(const CruiseDescentSpec& spec,
                    const CruiseDescentNlpResult& r) {
  const auto& tr = r.trajectory;
  ASSERT_EQ(tr.num_phases(), 2);
  EXPECT_NEAR((tr.phases[0].x.col(0) - spec.initial_state).norm(), 0.0, 1e-6);
  const auto& last = tr.phases[1];
  EXPECT_NEAR((last.x.col(last.num_nodes() - 1) - spec.final_state).norm(), 0.0,
              1e-6);
  EXPECT_NEAR(tr.phases[0].x(0, tr.phases[0].num_nodes() - 1), spec.tod_x_m,
              1e-6);
  EXPECT_NEAR(tr.phases[0].x(1, tr.phases[0].num_nodes() - 1), spec.tod_z_m,
              1e-6);
  EXPECT_NEAR(last.end_time(), spec.rta_s, 1e-6);
  const double theta_max = spec.pitch_max_deg * std::numbers::pi / 180.0;
  for (const auto& ph : tr.phases) {
    for (int k = 0; k < ph.num_nodes(); ++k) {
      EXPECT_LE(ph.u(0, k), spec.thrust_max_n + 1e-6);
      EXPECT_GE(ph.u(0, k), -1e-6);
      EXPECT_LE(std::abs(ph.u(1, k)), theta_max + 1e-8);
      EXPECT_LE(ph.x.col(k).tail(2).norm(), spec.v_max_mps + 1e-5);
      EXPECT_GE(ph.x(1, k), -1e-6);
    }
  }
}

class CruiseDescentNlp : public ::testing::TestWithParam<int> {
 protected:
  CruiseDescentSpec Spec() const {
    return GetParam() == 1 ? CruiseDescentSpec::Scenario1()
                           : CruiseDescentSpec::Scenario2();
  }
};

TEST_P(CruiseDescentNlp, SolvesFromStraightLineToMeshTolerance) {
  const CruiseDescentSpec spec = Spec();
  CruiseDescentNlpOptions opt;
  opt.mesh.tolerance = 1e-4;
  const CruiseDescentNlpResult r = SolveCruiseDescentNlp(spec, opt);
  ASSERT_TRUE(r.is_solved()) << r.refinement.message;
  EXPECT_GT(r.refinement.passes.size(), 1u);  // the initial mesh was too coarse
  EXPECT_LE(r.refinement.max_error, 1e-4);
  ExpectFeasible(spec, r);
  // The NLP objective is int 1/2 T^2 by the scheme's quadrature; the dense
  // Simpson re-quadrature of int T^2 must agree.
  EXPECT_NEAR(r.thrust_squared_integral, 2.0 * r.half_thrust_squared,
              1e-4 * r.thrust_squared_integral);
  // Independent check of the mesh tolerance: fixed-step RK4 re-integration.
  transcription::CollocationProblem cp;
  const ocp::MultiPhaseProblem problem = BuildCruiseDescentThrustPitch(spec);
  ASSERT_EQ(nlp::ToCollocationProblem(problem, cp), "");
  EXPECT_LE(Rk4IntervalError(cp, r.refinement.final.solution), 1.05e-4);
  // Physically: more than hovering for the whole flight, less than 10% above.
  const double hover = spec.vehicle.mass_kg * spec.vehicle.gravity_mps2;
  EXPECT_GT(r.thrust_squared_integral, hover * hover * spec.rta_s);
  EXPECT_LT(r.thrust_squared_integral, 1.1 * hover * hover * spec.rta_s);
}

TEST_P(CruiseDescentNlp, TrapezoidalAgreesWithHermiteSimpson) {
  const CruiseDescentSpec spec = Spec();
  CruiseDescentNlpOptions hs, tr;
  hs.mesh.tolerance = tr.mesh.tolerance = 1e-3;
  tr.settings.scheme = CollocationScheme::kTrapezoidal;
  const auto a = SolveCruiseDescentNlp(spec, hs);
  const auto b = SolveCruiseDescentNlp(spec, tr);
  ASSERT_TRUE(a.is_solved() && b.is_solved()) << b.refinement.message;
  EXPECT_LE(b.refinement.max_error, 1e-3);
  EXPECT_NEAR(a.thrust_squared_integral, b.thrust_squared_integral,
              2e-3 * a.thrust_squared_integral);
  EXPECT_NEAR(a.transition_time, b.transition_time, 0.01 * spec.rta_s);
}

TEST_P(CruiseDescentNlp, WarmStartFromOwnSolutionIsCheap) {
  const CruiseDescentSpec spec = Spec();
  CruiseDescentNlpOptions opt;
  opt.refine = false;
  opt.cruise_intervals = opt.descent_intervals = 30;
  const auto cold = SolveCruiseDescentNlp(spec, opt);
  ASSERT_TRUE(cold.is_solved()) << cold.refinement.message;
  opt.warm_start = &cold.trajectory;
  opt.warm_start_thrust_pitch = true;
  const auto warm = SolveCruiseDescentNlp(spec, opt);
  ASSERT_TRUE(warm.is_solved());
  EXPECT_LT(warm.refinement.total_iterations, cold.refinement.total_iterations);
  EXPECT_NEAR(warm.half_thrust_squared, cold.half_thrust_squared,
              1e-6 * cold.half_thrust_squared);
}

INSTANTIATE_TEST_SUITE_P(Scenarios, CruiseDescentNlp, ::testing::Values(1, 2),
                         [](const auto& info) {
                           return "scenario" + std::to_string(info.param);
                         });

TEST(CruiseDescentNlpInputs, InvalidOptionsAndWarmStartsAreRejected) {
  CruiseDescentNlpOptions opt;
  opt.cruise_intervals = 0;
  auto r = SolveCruiseDescentNlp(CruiseDescentSpec::Scenario1(), opt);
  EXPECT_EQ(r.refinement.status, nlp::Status::kInvalidInput);
  EXPECT_NE(r.refinement.message.find("intervals"), std::string::npos);
  ocp::Trajectory one_phase;
  one_phase.phases.resize(1);
  opt = CruiseDescentNlpOptions{};
  opt.warm_start = &one_phase;
  r = SolveCruiseDescentNlp(CruiseDescentSpec::Scenario1(), opt);
  EXPECT_EQ(r.refinement.status, nlp::Status::kInvalidInput);
  EXPECT_NE(r.refinement.message.find("guess"), std::string::npos);
  CruiseDescentSpec bad = CruiseDescentSpec::Scenario1();
  bad.rta_s = -1.0;
  EXPECT_EQ(
      SolveCruiseDescentNlp(bad, CruiseDescentNlpOptions{}).refinement.status,
      nlp::Status::kInvalidInput);
}

TEST(CruiseDescentNlpDerivatives, JacobianAndHessianMatchFiniteDifferences) {
  const ocp::MultiPhaseProblem problem =
      BuildCruiseDescentThrustPitch(CruiseDescentSpec{});
  transcription::CollocationProblem cp;
  ASSERT_EQ(nlp::ToCollocationProblem(problem, cp), "");
  for (auto scheme :
       {CollocationScheme::kTrapezoidal, CollocationScheme::kHermiteSimpson}) {
    transcription::Collocation nlp;
    ASSERT_EQ(nlp.Setup(cp,
                        {transcription::PhaseMesh::Uniform(3),
                         transcription::PhaseMesh{{0.5, 0.3, 0.2}}},
                        scheme),
              "");
    // A physically scaled random point.
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> d(-1.0, 1.0);
    Eigen::VectorXd v(nlp.num_variables()), vs, gs;
    nlp.Scales(vs, gs);
    for (int i = 0; i < v.size(); ++i) v[i] = vs[i] * (0.5 + 0.4 * d(rng));
    Eigen::VectorXd lambda(nlp.num_constraints());
    for (int i = 0; i < lambda.size(); ++i) lambda[i] = d(rng) / gs[i];

    auto dense_jac = [&](const Eigen::VectorXd& x) {
      std::vector<int> r(nlp.jacobian_nnz()), c(nlp.jacobian_nnz());
      std::vector<double> val(nlp.jacobian_nnz());
      nlp.JacobianStructure(r.data(), c.data());
      nlp.JacobianValues(x.data(), val.data());
      Eigen::MatrixXd J =
          Eigen::MatrixXd::Zero(nlp.num_constraints(), nlp.num_variables());
      for (size_t k = 0; k < r.size(); ++k) J(r[k], c[k]) += val[k];
      return J;
    };
    auto lag_grad = [&](const Eigen::VectorXd& x) {
      Eigen::VectorXd g(nlp.num_variables());
      nlp.Gradient(x.data(), g.data());
      return Eigen::VectorXd(g + dense_jac(x).transpose() * lambda);
    };
    const Eigen::MatrixXd J = dense_jac(v);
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
    Eigen::VectorXd gp(nlp.num_constraints()), gm(nlp.num_constraints());
    double jac_err = 0.0, hess_err = 0.0;
    for (int i = 0; i < nlp.num_variables(); ++i) {
      const double eps = 1e-6 * vs[i];
      Eigen::VectorXd xp = v, xm = v;
      xp[i] += eps;
      xm[i] -= eps;
      nlp.Constraints(xp.data(), gp.data());
      nlp.Constraints(xm.data(), gm.data());
      // Compare in scaled units: d(g/gs)/d(v/vs).
      const Eigen::VectorXd fdj = (gp - gm) / (2 * eps);
      jac_err = std::max(
          jac_err,
          ((fdj - J.col(i)) * vs[i]).cwiseQuotient(gs).cwiseAbs().maxCoeff());
      // The gradient is large next to its variations: a wider step keeps the
      // rounding error of the difference below the truncation error.
      const double eh = 1e-4 * vs[i];
      xp = v;
      xm = v;
      xp[i] += eh;
      xm[i] -= eh;
      const Eigen::VectorXd fdh = (lag_grad(xp) - lag_grad(xm)) / (2 * eh);
      const Eigen::VectorXd scale =
          (H.col(i).cwiseAbs().array() + 1e-3 * H.cwiseAbs().maxCoeff());
      hess_err =
          std::max(hess_err,
                   (fdh - H.col(i)).cwiseAbs().cwiseQuotient(scale).maxCoeff());
    }
    EXPECT_LT(jac_err, 1e-6) << transcription::ToString(scheme);
    EXPECT_LT(hess_err, 1e-4) << transcription::ToString(scheme);
  }
}

}  // namespace
}  // namespace vertiplan::missions
