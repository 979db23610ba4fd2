#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "solver/models/ehang184.h"
#include "solver/ocp/multi_phase_problem.h"
#include "solver/ocp/trajectory.h"
#include "solver/transcription/mesh.h"

namespace vertiplan::missions {

// Which convex reformulation of the controls (cruise/descent paper, III.A-B).
enum class Convexification {
  kRelaxed,    // Problem 4: (u1, u2, u3), u1^2 + u2^2 <= u3 <= Tmax^2, SOCP
  kQuadratic,  // Problem 5: (u1, u2), u1^2 + u2^2 <= Tmax^2, cost ½|u|^2
};

// Two-phase EHang 184 cruise then descent/landing with a fixed arrival time
// (Tables 1-3 of the paper as defaults; scenario 1).
struct CruiseDescentSpec {
  models::Ehang184Parameters vehicle;
  double x_max_m = 20000.0;
  double z_max_m = 500.0;
  double v_max_mps = 27.78;
  double thrust_max_n = 4800.0;
  double pitch_max_deg = 6.0;
  double rta_s = 1500.0;  // required time of arrival (total time)
  Eigen::Vector4d initial_state{0.0, 500.0, 13.83, 0.0};  // x, z, Vx, Vz
  Eigen::Vector4d final_state{20000.0, 0.0, 0.0, 0.0};
  double tod_x_m = 20000.0;  // top of descent = end of the cruise phase
  double tod_z_m = 500.0;
  int cruise_segments = 50;
  int descent_segments = 50;
  Convexification convexification = Convexification::kQuadratic;

  static CruiseDescentSpec Scenario1();  // vertical descent above the port
  static CruiseDescentSpec Scenario2();  // top of descent halfway, N = 50/70
  // Empty when valid; otherwise "<field> = <value>: <rule>".
  std::string Validate() const;
};

// Built problem with the paper's trapezoidal mesh, straight-line guess,
// trust-region baseline delta and stopping tolerance epsilon (section IV).
struct CruiseDescentSetup {
  ocp::MultiPhaseProblem problem;
  transcription::Mesh mesh;
  ocp::Trajectory guess;
  std::vector<Eigen::VectorXd> trust_region_state;  // per phase, per state
  std::vector<double> trust_region_duration;        // per phase
  std::vector<Eigen::VectorXd> tolerance_state;
  std::vector<double> tolerance_duration;
};

CruiseDescentSetup BuildCruiseDescent(const CruiseDescentSpec& spec);

// Largest (u3 - u1^2 - u2^2) / Tmax^2 over the nodes of a kRelaxed
// trajectory: 0 when the relaxation is lossless.
double RelaxationGap(const ocp::Trajectory& trajectory, double thrust_max_n);

}  // namespace vertiplan::missions
