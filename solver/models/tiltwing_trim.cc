#include "solver/models/tiltwing_trim.h"

#include <algorithm>
#include <cmath>

namespace vertiplan::models {
namespace {

std::array<double, kNumActuators> Actuators(TrimMode mode,
                                            const Eigen::Vector3d& z) {
  std::array<double, kNumActuators> a{};
  a[kTilt] = z[0];
  if (mode == TrimMode::kElevator) {
    a[kOmega12] = a[kOmega34] = a[kOmega56] = a[kOmega78] = z[1];
    a[kElevator] = z[2];
  } else {
    a[kOmega12] = a[kOmega34] = z[1];
    a[kOmega56] = a[kOmega78] = z[2];
  }
  return a;
}

}  // namespace

Eigen::VectorXd TrimState(double v, double climb_angle_rad,
                          const std::array<double, kNumActuators>& actuators) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(kNumTiltwingStates);
  x[kU] = v * std::cos(climb_angle_rad);
  x[kW] = -v * std::sin(climb_angle_rad);
  for (int i = 0; i < kNumActuators; ++i) x[kActuator0 + i] = actuators[i];
  return x;
}

TiltwingTrim TrimTiltwing(const TiltwingModel& model, double v, TrimMode mode,
                          const std::array<double, 3>& guess,
                          double climb_angle_rad, int max_iter, double tol) {
  const double weight =
      model.parameters().mass_kg * model.parameters().gravity_mps2;
  const Eigen::VectorXd rates = Eigen::VectorXd::Zero(kNumActuators);
  auto residual = [&](const Eigen::Vector3d& z) {
    const Eigen::VectorXd x = TrimState(v, climb_angle_rad, Actuators(mode, z));
    const TiltwingLoads<double> l = model.Loads<double>(x, rates);
    return Eigen::Vector3d(l.force.x / weight, (l.force.z + weight) / weight,
                           l.moment.y / 1000.0);
  };
  Eigen::Vector3d z(guess[0], guess[1], guess[2]);
  // Step caps: 2 deg of tilt, 10 rad/s, 1 deg of elevator per iteration.
  const Eigen::Vector3d cap(0.035, 10.0,
                            mode == TrimMode::kElevator ? 0.0175 : 10.0);
  TiltwingTrim out;
  for (out.iterations = 0; out.iterations < max_iter; ++out.iterations) {
    const Eigen::Vector3d r = residual(z);
    out.residual = r.cwiseAbs().maxCoeff();
    if (out.residual < tol) {
      out.converged = true;
      break;
    }
    Eigen::Matrix3d J;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d zp = z;
      const double h = 1e-6 * std::max(1.0, std::abs(z[k]));
      zp[k] += h;
      J.col(k) = (residual(zp) - r) / h;
    }
    Eigen::Vector3d dz = J.fullPivLu().solve(-r);
    const double scale = (dz.cwiseAbs().array() / cap.array()).maxCoeff();
    if (scale > 1.0) dz /= scale;
    z += dz;
  }
  out.actuators = Actuators(mode, z);
  const Eigen::VectorXd x = TrimState(v, climb_angle_rad, out.actuators);
  const TiltwingLoads<double> l = model.Loads<double>(x, rates);
  out.electric_power_w = l.electric_power;
  out.front_thrust_n = l.thrust[0];
  out.rear_thrust_n = l.thrust[4];
  out.blown_alpha_rad = l.blown_alpha[1];
  return out;
}

}  // namespace vertiplan::models
