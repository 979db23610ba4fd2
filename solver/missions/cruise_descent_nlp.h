#pragma once

#include <string>

#include "solver/missions/cruise_descent.h"
#include "solver/nlp/mesh_refinement.h"
#include "solver/nlp/settings.h"
#include "solver/ocp/multi_phase_problem.h"
#include "solver/ocp/trajectory.h"
#include "solver/verify/certificate.h"

namespace vertiplan::missions {

// Problem 1 of the cruise/descent paper in its original controls u = (T,
// theta):
//   Vx' = (T sin(theta) - Dx)/m, Vz' = (T cos(theta) - Dz)/m - g,
//   0 <= T <= Tmax, |theta| <= theta_max, |V| <= Vmax, J = int 1/2 T^2 dt,
// with the same boundary conditions, linkage and arrival time as the SCP
// problem that BuildCruiseDescent makes, and the same drag law.
ocp::MultiPhaseProblem BuildCruiseDescentThrustPitch(
    const CruiseDescentSpec& spec);

// (u1, u2) = (T sin, T cos) -> (T, theta), node by node (u_mid too).
ocp::Trajectory ToThrustPitch(const ocp::Trajectory& u1u2);

// int T^2 dt over all phases (Table 9's measure) by composite Simpson on 16
// sub-steps per node interval of the trajectory's control interpolant.
// Controls are (T, theta) if thrust_pitch, else (u1, u2) with T^2 = u1^2 +
// u2^2.
double ThrustSquaredIntegral(const ocp::Trajectory& trajectory,
                             bool thrust_pitch);

struct CruiseDescentNlpOptions {
  nlp::Settings settings;            // scheme, Ipopt tolerances, cancel
  nlp::MeshRefinementSettings mesh;  // tolerance 1e-4 by default
  bool refine = true;                // false: one solve on the initial mesh
  int cruise_intervals = 10;         // initial mesh, per phase
  int descent_intervals = 10;
  // Start from this trajectory instead of the straight line, e.g. an SCP
  // solution; controls (u1, u2) unless warm_start_thrust_pitch.
  const ocp::Trajectory* warm_start = nullptr;
  bool warm_start_thrust_pitch = false;
  verify::VerifyOptions verify;  // the certificate every result carries

  std::string Validate() const;
};

struct CruiseDescentNlpResult {
  nlp::RefinementResult refinement;
  ocp::Trajectory trajectory;  // controls (T, theta), mesh points as nodes
  double half_thrust_squared = 0.0;      // NLP objective int 1/2 T^2 dt
  double thrust_squared_integral = 0.0;  // int T^2 dt by ThrustSquaredIntegral
  double transition_time = 0.0;          // duration of the cruise phase
  // Re-integration of the (T, theta) controls from the initial state through
  // both phases, constraints checked on a dense grid (solver/verify).
  verify::Certificate certificate;
  bool is_solved() const { return refinement.is_solved(); }
};

// The "method": "nlp" path for cruise_descent: straight-line guess (or the
// warm start), Ipopt on Hermite-Simpson (or trapezoidal) collocation, mesh
// refinement to options.mesh.tolerance. Never throws.
CruiseDescentNlpResult SolveCruiseDescentNlp(
    const CruiseDescentSpec& spec, const CruiseDescentNlpOptions& options);

}  // namespace vertiplan::missions
