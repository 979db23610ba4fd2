#include "solver/missions/vtol_phase.h"

#include <cmath>
#include <limits>

namespace vertiplan::missions {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = M_PI / 180.0;
}  // namespace

Eigen::VectorXd VtolStateScaleFloor() {
  Eigen::VectorXd s(models::kNumTiltwingStates);
  s << 10, 2, 2, 0.2, 0.2, 0.2, 0.1, 0.1, 0.5, 10, 10, 10, 200, 200, 200, 200,
      0.5, 0.1, 0.1;
  return s;
}

Eigen::VectorXd VtolControlScale() {
  Eigen::VectorXd s(models::kNumActuators);
  s << 50, 50, 50, 50, 0.3, 0.5, 0.5;
  return s;
}

VtolEnvelope VtolTable4Envelope() {
  const double rate = 30.0 * kDeg;
  return VtolEnvelope{
      {-10, -10, -6, -rate, -rate, -rate, -20 * kDeg, -10 * kDeg, -kInf},
      {60, 10, 6, rate, rate, rate, 20 * kDeg, 10 * kDeg, kInf}};
}

void VtolTable5Rates(const models::TiltwingLimits& limits,
                     Eigen::VectorXd& lower, Eigen::VectorXd& upper) {
  namespace m = models;
  lower.resize(m::kNumActuators);
  upper.resize(m::kNumActuators);
  for (int g = 0; g < 4; ++g) {
    lower[g] = -limits.omega_rate_max;
    upper[g] = limits.omega_rate_max;
  }
  lower[m::kTilt] = -limits.tilt_rate_max;
  upper[m::kTilt] = limits.tilt_rate_max;
  for (int a : {m::kAileron, m::kElevator}) {
    lower[a] = -limits.flap_rate_max;
    upper[a] = limits.flap_rate_max;
  }
}

ocp::Phase MakeVtolPhase(std::shared_ptr<const models::TiltwingModel> model,
                         const models::TiltwingLimits& limits,
                         const VtolProcedureVolume& volume,
                         const VtolPhaseDefinition& def, double rate_penalty_w,
                         double body_rate_penalty_w, double envelope_backoff,
                         const VtolRowBackoff& row_backoff) {
  namespace m = models;
  ocp::Phase ph;
  ph.name = def.name;
  ph.model = model;
  ph.parameters = Eigen::VectorXd(0);
  ph.duration = def.duration;
  const int nx = m::kNumTiltwingStates, nu = m::kNumActuators;
  ph.initial = ocp::BoundaryCondition::Free(nx);
  ph.final = def.final;
  ph.state_lower = Eigen::VectorXd::Constant(nx, -kInf);
  ph.state_upper = Eigen::VectorXd::Constant(nx, kInf);
  const VtolEnvelope env = VtolTable4Envelope();
  for (int i = 0; i < 9; ++i) {
    ph.state_lower[i] = env.lower[i] * (1.0 - envelope_backoff);
    ph.state_upper[i] = env.upper[i] * (1.0 - envelope_backoff);
  }
  ph.state_lower[m::kZ] = def.z_min_m;
  ph.state_upper[m::kZ] = 0.0;  // ground
  // Table 5 positions.
  for (int g = 0; g < 4; ++g) {
    ph.state_lower[m::kActuator0 + g] = 0.0;
    ph.state_upper[m::kActuator0 + g] = limits.omega_max_radps;
  }
  ph.state_lower[m::kActuator0 + m::kTilt] = 0.0;
  ph.state_upper[m::kActuator0 + m::kTilt] = limits.tilt_max_rad;
  for (int a : {m::kAileron, m::kElevator}) {
    ph.state_lower[m::kActuator0 + a] = -limits.flap_max_rad;
    ph.state_upper[m::kActuator0 + a] = limits.flap_max_rad;
  }
  // Table 5 rates (the controls).
  VtolTable5Rates(limits, ph.control_lower, ph.control_upper);
  ph.control_lower *= 1.0 - row_backoff.rate_fraction;
  ph.control_upper *= 1.0 - row_backoff.rate_fraction;
  static_assert(m::kNumActuators == 7);
  (void)nu;
  ph.nonconvex_constraints.push_back(std::make_shared<TiltwingPathConstraint>(
      model, limits, volume, def.rows, row_backoff));
  ph.running_cost = std::make_shared<TiltwingElectricPower>(
      model, rate_penalty_w, VtolControlScale(), body_rate_penalty_w);
  ph.state_scale = VtolStateScaleFloor();
  ph.control_scale = VtolControlScale();
  ph.duration_scale = std::max(1.0, def.duration.guess);
  return ph;
}

}  // namespace vertiplan::missions
