#pragma once

#include <string>
#include <vector>

#include "solver/missions/vtol_mission.h"
#include "solver/ocp/multi_phase_problem.h"
#include "solver/transcription/collocation_solution.h"

namespace vertiplan::missions {

struct VtolCertificateOptions {
  int samples_per_interval = 6;
  double rtol = 1e-9;  // re-integration
  // Pass thresholds: interval re-integration defect (|dx| / state scale) and
  // constraint violation (normalised rows; bounds relative to max(|b|, scale)).
  double defect_tolerance = 2e-2;
  double violation_tolerance = 2e-3;
  std::string Validate() const;
};

// Per phase: duration, electric energy, power, wing angle of attack.
struct VtolPhaseStats {
  std::string name;
  double t0_s = 0.0, tf_s = 0.0;
  double energy_j = 0.0;        // NLP quadrature
  double energy_flown_j = 0.0;  // re-integrated along the flown states
  double average_power_w = 0.0, peak_power_w = 0.0;
  // Free-stream wing angle of attack atan2(w, u) + dw (airspeed >= 5 m/s)
  // and the largest blown-strip angle; seconds with the wing beyond stall.
  double max_wing_alpha_rad = 0.0, max_blown_alpha_rad = 0.0;
  double stall_seconds = 0.0;
  double duration_s() const { return tf_s - t0_s; }
  double energy_kwh() const { return energy_j / 3.6e6; }
};

// Each interval re-integrated from its collocated start state with the
// Hermite-Simpson control interpolant; on the dense grid of flown states
// every box bound, every path row (Tables 4 and 6, T_min, phase rows) and
// the sharp MOC-2 volume (not the smoothed one the NLP uses) are checked;
// the end conditions on the plan.
struct VtolCertificate {
  bool passed = false;
  std::string message = "not verified";
  double max_defect = 0.0;  // scaled, over all intervals
  std::string worst_defect;
  double max_violation = 0.0;  // relative
  std::string worst_violation;
  double max_volume_violation_m = 0.0;  // sharp volume, metres
  std::string worst_volume;
  double max_end_violation = 0.0;  // end conditions, relative
  std::string worst_end;
  double stall_alpha_rad = 0.0;  // the polar's CL maximum
  int dense_points = 0;
};

// Certifies `solution` of `problem` (built by BuildVtolProblem from
// `mission`) and fills the per-phase statistics.
VtolCertificate CertifyVtol(const VtolMission& mission,
                            const ocp::MultiPhaseProblem& problem,
                            const transcription::CollocationSolution& solution,
                            const VtolCertificateOptions& options,
                            std::vector<VtolPhaseStats>* stats);

// Stall angle of the vehicle's wing polar (argmax of C_L).
double TiltwingStallAlpha(const models::TiltwingParameters& p);

}  // namespace vertiplan::missions
