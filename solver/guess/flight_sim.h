#pragma once

#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

#include "solver/guess/indi_controller.h"
#include "solver/models/tiltwing.h"
#include "solver/ocp/trajectory.h"

namespace vertiplan::guess {

// Pilot: command as a function of time since phase start and plant state.
using PilotLaw =
    std::function<PilotCommand(double t, const Eigen::VectorXd& x)>;
// Phase end condition on (time since start, state).
using EndCondition = std::function<bool(double t, const Eigen::VectorXd& x)>;

enum class FlightStatus {
  kReachedEnd,  // end condition met
  kTimedOut,    // max_duration_s without meeting it
  kDiverged,    // non-finite state or attitude beyond 60 deg
};
const char* ToString(FlightStatus s);

struct FlightSimOptions {
  IndiOptions indi;
  double max_duration_s = 120.0;
  std::string Validate() const;
};

// Time histories of one flown phase at the controller rate: states (19 x N),
// actuator rates (7 x N, the NLP controls, held over each step), the pilot
// command and the velocity reference (3 x N, control frame), electric power.
struct FlightRecord {
  FlightStatus status = FlightStatus::kTimedOut;
  Eigen::VectorXd t;
  Eigen::MatrixXd x, u, command, reference;
  Eigen::VectorXd electric_power_w;
  double energy_j = 0.0;
  int saturated_steps = 0;

  int num_samples() const { return static_cast<int>(t.size()); }
  Eigen::VectorXd final_state() const { return x.col(x.cols() - 1); }
};

// Flies the plant (RK4 at the controller step, first-order rate-limited
// actuators) from x0 under the INDI controller and the pilot law until the
// end condition holds. t in the record starts at t0.
FlightRecord FlyPhase(const models::TiltwingModel& model,
                      const Eigen::VectorXd& x0, const PilotLaw& pilot,
                      const EndCondition& end, const FlightSimOptions& options,
                      double t0 = 0.0);

// Resamples a record on `nodes` uniform nodes (states and controls linear).
ocp::PhaseTrajectory Resample(const FlightRecord& record, int nodes);

}  // namespace vertiplan::guess
