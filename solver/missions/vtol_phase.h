#pragma once

#include <memory>
#include <string>
#include <vector>

#include "solver/missions/vtol_constraints.h"
#include "solver/missions/vtol_procedure.h"
#include "solver/models/tiltwing.h"
#include "solver/ocp/phase.h"

namespace vertiplan::missions {

// A soft end condition: a penalty weight * (violation / scale)^2 on the
// final value of a state (state >= 0) or of the airspeed |V_b| (state ==
// kAirspeed), violation = distance to [lower, upper].
struct VtolEndTarget {
  static constexpr int kAirspeed = -1;
  int state = 0;
  double lower = 0.0, upper = 0.0;
  double scale = 1.0;
};

// One tilt-wing phase of a VTOL mission: what the phase needs beyond the
// common Table 4-6 limits, and its end conditions, both as hard bounds
// (full problem) and as soft targets (phase solved alone from a flown guess,
// where the flight may have missed them).
struct VtolPhaseDefinition {
  std::string name;
  VtolPhaseRows rows;
  ocp::Duration duration;
  double z_min_m = -1e4;  // lowest admissible Z (highest point), e.g. -41.2
  ocp::BoundaryCondition final;  // on the 19 states; NaN-free, +-inf free
  std::vector<VtolEndTarget> end_targets;  // the same end conditions, soft
};

// The phase with the tilt-wing model, P_el as running cost, Table 4 box
// bounds (body velocity, rates, attitude), Table 5 actuator positions and
// rates, Z <= 0 (ground), and the TiltwingPathConstraint rows. Initial
// condition free; the caller sets it.
// rate_penalty_w: see TiltwingElectricPower (rates scaled by
// VtolControlScale()). envelope_backoff: see VtolTable4Envelope;
// row_backoff: see TiltwingPathConstraint::certified_lower.
ocp::Phase MakeVtolPhase(std::shared_ptr<const models::TiltwingModel> model,
                         const models::TiltwingLimits& limits,
                         const VtolProcedureVolume& volume,
                         const VtolPhaseDefinition& def,
                         double rate_penalty_w = 0.0,
                         double body_rate_penalty_w = 0.0,
                         double envelope_backoff = 0.0,
                         const VtolRowBackoff& row_backoff = {});

// Table 5 rate limits on the controls, as the certificate checks them
// (MakeVtolPhase scales them by 1 - row_backoff.rate_fraction).
void VtolTable5Rates(const models::TiltwingLimits& limits,
                     Eigen::VectorXd& lower, Eigen::VectorXd& upper);

// Table 4: bounds on [u, v, w, p, q, r, phi, theta, psi] (states 0-8), as
// the certificate checks them. MakeVtolPhase tightens each finite bound b by
// envelope_backoff * |b|: the collocation points then stay that far inside,
// so that the flown states between them keep the sharp bound (a refined
// take-off overshot theta <= 10 deg by 0.04 deg and, once theta was backed
// off, w <= 6 m/s by 0.012 m/s between points).
struct VtolEnvelope {
  double lower[9];
  double upper[9];
};
VtolEnvelope VtolTable4Envelope();

// Characteristic magnitudes per state (floors for the scales taken from a
// guess) and per control.
Eigen::VectorXd VtolStateScaleFloor();
Eigen::VectorXd VtolControlScale();

}  // namespace vertiplan::missions
