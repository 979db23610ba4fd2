#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "solver/ocp/multi_phase_problem.h"
#include "solver/ocp/trajectory.h"
#include "solver/verify/certificate.h"

namespace vertiplan::verify {

// What a runway-landing plan must satisfy beyond the generic bounds.
struct RunwayChecks {
  // Where the alignment cone must hold: kFinalPhase: on the whole last phase
  // (two-phase formulation); kBelowTrigger: wherever the altitude is below
  // trigger_altitude_m (state-triggered); kNowhere: reported only.
  enum class Region { kFinalPhase, kBelowTrigger, kNowhere };
  Region region = Region::kFinalPhase;
  double lat_min_rad = 0.0, lat_max_rad = 0.0, ver_min_rad = 0.0,
         ver_max_rad = 0.0;
  double trigger_altitude_m = 500.0;
  struct Obstacle {
    Eigen::Matrix3d H;
    Eigen::Vector3d center;
  };
  std::vector<Obstacle> obstacles;
  // Roll and pitch state indices, their limits taken from the phase bounds;
  // enforced (fail) only when attitude_continuous is set.
  int roll_index = 6, pitch_index = 7;
  bool attitude_continuous = false;
  // The down position's index: the plan must stay above the runway's plane
  // (p_D <= 0) everywhere, not only at the nodes where (8) is imposed.
  int down_index = 2;
};

struct RunwayCertificateOptions {
  VerifyOptions reintegration;    // single shot from the initial state
  int samples_per_interval = 16;  // dense grid of the per-interval flights
  double attitude_tolerance_rad = 1e-3;
  double alignment_tolerance_m = 1.0;
  double obstacle_tolerance = 1e-3;  // on ||H (p - r)|| - 1
  double ground_tolerance_m = 0.1;   // on the dense grid's largest p_D
  double defect_tolerance = 1e-3;    // max |node defect| / state scale
};

// Runway landing certificate: the generic single-shot re-integration with
// the returned first-order-hold controls, plus, on an RK45 flight of every
// node interval from its node (the multiple-shooting defect), roll and pitch
// against their limits, the alignment cone and obstacle clearance on a
// dense time grid. It passes when the plan flies (terminal error, interval
// defect) and holds what its formulation claims: roll and pitch on the dense
// grid when attitude_continuous, else at the nodes; the alignment cone and
// obstacles at the nodes; the altitude above the runway's plane on the dense
// grid. Inter-sample figures are always reported.
struct RunwayCertificate {
  bool passed = false;
  std::string message = "not verified";
  Certificate reintegration;
  double max_interval_defect = 0.0;  // max |flown - next node| / state scale
  double max_interval_defect_position_m = 0.0;
  double max_roll_excess_rad = 0.0;  // beyond the limit, dense grid
  double max_pitch_excess_rad = 0.0;
  double max_roll_excess_nodes_rad = 0.0;  // at the nodes only
  double max_alignment_violation_m = 0.0;  // max of c(p) where required
  double max_alignment_violation_nodes_m = 0.0;
  double min_obstacle_clearance = 0.0;  // min ||H (p - r)|| - 1 (inf: none)
  double min_obstacle_clearance_nodes = 0.0;
  // Largest depth below the runway's plane (max p_D, 0 when above) on the
  // dense grid.
  double max_below_ground_m = 0.0;
  int dense_points = 0;
};

RunwayCertificate VerifyRunwayLanding(const ocp::MultiPhaseProblem& problem,
                                      const ocp::Trajectory& trajectory,
                                      const RunwayChecks& checks,
                                      const RunwayCertificateOptions& options);

}  // namespace vertiplan::verify
