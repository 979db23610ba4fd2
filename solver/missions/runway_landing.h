#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "solver/missions/runway_landing_constraints.h"
#include "solver/models/rcam.h"
#include "solver/ocp/multi_phase_problem.h"
#include "solver/scp/ptr.h"
#include "solver/transcription/mesh.h"
#include "solver/verify/runway_certificate.h"

namespace vertiplan::missions {

// How runway alignment is imposed: kTwoPhase: base leg + final approach with
// the cone (17) and h <= h_c on every final-approach node (33), the switch
// time free through the phases' dilations; kStateTriggered: one phase with
// the linearised STC (20)/(36); kNone: no alignment.
enum class AlignmentMode { kTwoPhase, kStateTriggered, kNone };
std::string_view ToString(AlignmentMode mode);

// Which xPTR rules solve the landing. kPaper: Algorithm 1 as published
// (PtrOptions::UsePaperRules). kRobust: the acceptance test, the bounded
// duration step and the growing virtual-control weight (PtrOptions
// defaults). kPaperThenRobust (default): the paper's rules, and when they
// do not converge to a certified plan, the robust ones from the same guess:
// the paper's cost where it succeeds, the robust rules' reach where not.
enum class PtrRules { kPaperThenRobust, kRobust, kPaper };
std::string_view ToString(PtrRules rules);
// The inverse of ToString; false (rules untouched) for any other name.
bool ParsePtrRules(std::string_view name, PtrRules* rules);

struct Obstacle {
  enum class Kind { kEllipsoid, kCylinder };
  Kind kind = Kind::kCylinder;
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();   // NED
  double radius_m = 1000.0;                             // cylinder
  Eigen::Matrix3d shape = Eigen::Matrix3d::Identity();  // ellipsoid H (1/m)
  Eigen::Matrix3d H() const;
};

// Limits, weights and tolerances: Table 2 of the landing paper (SI, rad).
struct RunwayLandingLimits {
  Eigen::Vector3d v_min{80.0, -4.0, -10.0}, v_max{120.0, 4.0, 10.0};
  double roll_max_rad = 15.0 * M_PI / 180.0;
  double pitch_max_rad = 15.0 * M_PI / 180.0;
  double rate_max_radps = 10.0 * M_PI / 180.0;
  double alpha_min_rad = -11.5 * M_PI / 180.0,
         alpha_max_rad = 14.5 * M_PI / 180.0;
  double throttle_min = 0.0, throttle_max = 10.0 * M_PI / 180.0;  // delta_T
  Eigen::Vector4d u_min{-25.0 * M_PI / 180.0, -25.0 * M_PI / 180.0,
                        -30.0 * M_PI / 180.0, 0.0};
  Eigen::Vector4d u_max{25.0 * M_PI / 180.0, 10.0 * M_PI / 180.0,
                        30.0 * M_PI / 180.0, 10.0 * M_PI / 180.0};
  double throttle_rate_max = 0.53 * M_PI / 180.0;  // per second
  Eigen::Vector3d v_final{85.0, 3.0, 3.0};
};

// PtrOptions defaults (max_substep_s = 0.5: RK4 stays accurate; the fastest
// RCAM modes are about 2.5 rad/s, and 1 s steps leave metre-level defects).
scp::PtrOptions DefaultPtrOptions();

struct RunwayLandingSpec {
  // Initial condition (14): NED position, body airspeed, Euler angles, rates.
  Eigen::Vector3d position_m{-50000.0, -30000.0, -5000.0};
  Eigen::Vector3d velocity_mps{100.0, 0.0, 0.0};
  Eigen::Vector3d euler_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d rates_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d wind_ned_mps = Eigen::Vector3d::Zero();
  AlignmentMode alignment = AlignmentMode::kTwoPhase;
  AlignmentCone cone;
  bool continuous_time = false;  // roll and pitch limits between nodes
  // State-triggered only. false (default): the cone itself at the nodes
  // whose reference is below h_c (see StateTriggeredAlignment); C then
  // converges (47 iterations) where (36) cycles between two iterates for
  // ever. true: (36) as published, the linearisation of g with the
  // trigger factor's gradient.
  bool stc_trigger_gradient = false;
  // Two-phase only. false: (33) as published, the switch node anywhere at
  // or below h_c (minimum time then tends to shrink the final approach);
  // true (default): the final approach starts at h_c exactly, which
  // reproduces the paper's Table 3 costs for A and B to 0.4 %.
  bool enter_final_at_trigger_altitude = true;
  std::vector<Obstacle> obstacles;
  RunwayLandingLimits limits;
  // Objective weights (25) and the SCP settings.
  double w_time = 0.02, w_thrust = 10.0, w_rate = 1.0, w_omega = 10.0;
  int base_segments = 20;   // two-phase: base leg; else the first part
  int final_segments = 10;  // two-phase: final approach
  // w_vc, w_tr, gamma, tolerances, I_max.
  scp::PtrOptions ptr = DefaultPtrOptions();
  PtrRules rules = PtrRules::kPaperThenRobust;
  // kPaperThenRobust: the paper-rules run's iteration budget (its certified
  // successes take a median of 16, a 90th percentile of 29 and a 95th of 57 on
  // the Monte Carlo); it also stops when it stalls (J_tr < eps_tr <= J_vc).
  int paper_attempt_iterations = 60;
  models::RcamParameters model;

  std::string Validate() const;
};

// Paper scenarios: "A", "B", "C" (53), "ct" (54), "wind+" / "wind-" (55),
// "obstacles" (A with two cylinders). Unknown names give an empty name.
bool PaperScenario(const std::string& name, RunwayLandingSpec* spec);

struct RunwayLandingProblem {
  ocp::MultiPhaseProblem problem;
  transcription::Mesh mesh;
  Eigen::VectorXd z0;  // straight-line guess (51)-(52)
  scp::PtrOptions options;
  std::shared_ptr<const models::Rcam> model;
};

// Builds the problem; spec must be valid.
RunwayLandingProblem BuildRunwayLanding(const RunwayLandingSpec& spec);

// The checks and tolerances of the landing certificate: terminal error of
// the single-shot re-integration within 20 m (10 minutes open loop amplify
// the sub-metre interval defects), 0.5 m/s, 0.01 rad, 0.01 rad/s,
// 0.01 in delta_T; generic bounds within 5 % of their scale (node-wise
// formulations may exceed them between nodes; roll and pitch are judged
// separately, and strictly when continuous_time is set).
verify::RunwayChecks RunwayChecksFor(const RunwayLandingSpec& spec);
verify::RunwayCertificateOptions RunwayCertificateOptionsFor(
    const RunwayLandingSpec& spec);

struct RunwayLandingResult {
  scp::PtrResult ptr;
  verify::RunwayCertificate certificate;
  double switch_time_s = 0.0;  // start of the final approach (two-phase)
  std::string error;           // non-empty: the spec was invalid
  // The rules of the returned run, how many xPTR runs were made (2 when
  // kPaperThenRobust fell back) and their summed wall time.
  PtrRules rules_used = PtrRules::kPaper;
  int runs = 0;
  double total_time_s = 0.0;
  int total_iterations = 0;
};

// Empty when a touchdown can exist; otherwise why none can: an updraft
// (-wind_ned_mps[2]) above v_final[2] makes the touchdown at zero attitude
// a climb, reachable only from below the runway.
std::string TouchdownInfeasibility(const RunwayLandingSpec& spec);

// Validate, check TouchdownInfeasibility (status kInfeasible, no solve),
// build, solve by xPTR, certify. Never throws.
RunwayLandingResult SolveRunwayLanding(const RunwayLandingSpec& spec,
                                       const scp::PtrControl& control = {});

}  // namespace vertiplan::missions
