#include "solver/models/rcam_trim.h"

#include <cmath>

namespace vertiplan::models {
namespace {

using I = RcamIndex;

void Build(double V, double gamma, const Eigen::Vector3d& z, Eigen::VectorXd& x,
           Eigen::VectorXd& u) {
  x.setZero(I::kNumStates);
  u.setZero(I::kNumControls);
  x[I::kU] = V * std::cos(z[0]);
  x[I::kW] = V * std::sin(z[0]);
  x[I::kTheta] = z[0] + gamma;
  x[I::kDeltaT] = z[2];
  u[I::kElevator] = z[1];
  u[I::kThrottleCmd] = z[2];
}

Eigen::Vector3d Residual(const Rcam& m, double V, double gamma,
                         const Eigen::Vector3d& z) {
  Eigen::VectorXd x, u, f(I::kNumStates);
  Build(V, gamma, z, x, u);
  m.Evaluate(x, u, Eigen::VectorXd(0), f);
  return {f[I::kU], f[I::kW], 100.0 * f[I::kQ]};
}

}  // namespace

RcamTrim TrimWingsLevel(const Rcam& model, double V, double gamma) {
  RcamTrim t;
  Eigen::Vector3d z(0.05, -0.1, 0.08);
  for (t.iterations = 0; t.iterations < 50; ++t.iterations) {
    const Eigen::Vector3d r0 = Residual(model, V, gamma, z);
    Eigen::Matrix3d J;
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d zp = z;
      const double h = 1e-7 * std::max(1.0, std::abs(z[j]));
      zp[j] += h;
      J.col(j) = (Residual(model, V, gamma, zp) - r0) / h;
    }
    const Eigen::Vector3d dz = J.partialPivLu().solve(-r0);
    z += dz;
    if (dz.cwiseAbs().maxCoeff() < 1e-13) {
      t.converged = true;
      break;
    }
  }
  Build(V, gamma, z, t.x, t.u);
  Eigen::VectorXd f(I::kNumStates);
  model.Evaluate(t.x, t.u, Eigen::VectorXd(0), f);
  t.max_residual = f.segment(I::kU, 3).cwiseAbs().maxCoeff();
  t.max_residual =
      std::max(t.max_residual, f.segment(I::kP, 3).cwiseAbs().maxCoeff());
  t.alpha = z[0];
  t.elevator = z[1];
  t.throttle = z[2];
  t.converged = t.converged && t.max_residual < 1e-8;
  return t;
}

}  // namespace vertiplan::models
