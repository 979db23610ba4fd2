#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "solver/missions/vtol_certificate.h"
#include "solver/missions/vtol_mission.h"
#include "solver/nlp/mesh_refinement.h"
#include "solver/nlp/result.h"
#include "solver/nlp/status.h"
#include "solver/ocp/trajectory.h"

namespace vertiplan::missions {

// The paper's divide and conquer: each phase alone from its guess at a
// loose tolerance (end conditions the guess misses as soft penalties), the
// phase solutions concatenated as the guess of the full problem, solved at
// the tight tolerance. Hermite-Simpson on a fixed uniform mesh per phase.
struct VtolSolveOptions {
  std::vector<int> intervals;      // per phase; empty: 12 each
  bool divide_and_conquer = true;  // false: full problem from the guess
  // Mesh refinement of the full solve (nlp::SolveWithMeshRefinement):
  // up to this many re-solves on meshes split where the interval
  // re-integration error exceeds mesh_tolerance (relative to 1 + max|x|).
  // 0: the fixed uniform mesh.
  int refine_passes = 0;
  double mesh_tolerance = 1e-3;
  // Refinement passes start from the previous pass's multipliers too
  // (nlp::MeshRefinementSettings::warm_start_duals), with this initial
  // barrier parameter.
  bool refine_warm_start = false;
  double refine_warm_mu_init = 1e-6;
  // The warm-started passes stop on the scaled KKT error and the constraint
  // violation alone (nlp::Settings::warm_start_scaled_termination).
  bool refine_warm_scaled_termination = false;
  double phase_tolerance = 1e-3;  // Ipopt tol and constr_viol_tol
  double full_tolerance = 1e-5;
  int phase_max_iterations = 400;
  int full_max_iterations = 800;
  double penalty_weight = 1e6;  // J per (violation / scale)^2
  // W per (actuator rate / scale)^2 added to P_el (TiltwingElectricPower):
  // keeps the rates from alternating between mesh points and midpoints.
  // The reported energies are P_el alone.
  double rate_penalty_w = 2000.0;
  double body_rate_penalty_w = 1000.0;  // W per (body rate / 0.2 rad/s)^2
  // The NLP keeps the Table 4 states (body velocity, rates, attitude) this
  // fraction of each bound inside it at the collocation points; the
  // certificate checks the sharp bounds on its dense grid.
  double envelope_backoff = 0.01;
  // Likewise path rows (VtolRowBackoff). The certified landing used 0.025 g
  // on the load factors (with rate_penalty_w and body_rate_penalty_w at
  // 8000 W, docs/tiltwing.md), the certified take-off these defaults.
  VtolRowBackoff row_backoff;
  // Keep the Hermite-Simpson interpolants of the actuators inside their
  // Table 5 bounds between the collocation points, not only at them: the
  // rates (quadratic controls, nlp::Settings::bound_control_interpolant) and
  // the positions (cubics, bound_integrator_states). The certificate checks
  // both on its dense grid.
  bool bound_actuator_interpolants = false;
  // Second derivatives (true) or L-BFGS (false), per stage; L-BFGS was
  // measured not to converge on these problems.
  bool phase_exact_hessian = true;
  bool full_exact_hessian = true;
  // With an exact Hessian: by differences of the exact Ad1 gradients (true)
  // or by nested AD (false; the tilt-wing loads on Ad2 cost about 100x their
  // Ad1 Jacobian).
  bool differenced_hessian = true;
  // Exact second derivatives by forward-over-reverse mode instead
  // (nlp::Settings::reverse_mode_hessian; the tilt-wing model, cost and path
  // rows are taped), several times cheaper than the differences per point.
  // Off by default: on the landing the changed rounding leads the iterates
  // elsewhere (docs/tiltwing.md, "Reverse mode"); the take-off API turns it
  // on.
  bool reverse_mode_hessian = false;
  std::string mu_strategy = "adaptive";  // Ipopt's, every stage
  // MUMPS' ordering, every stage (nlp::Settings::mumps_pivot_order): AMF.
  // Ipopt's automatic choice (7) made repeated runs of the refined missions
  // differ from the second mesh pass on; with a fixed one they repeat bit
  // for bit (docs/tiltwing.md).
  int mumps_pivot_order = 2;
  int print_level = 0;
  std::function<bool()> cancel;
  std::optional<std::chrono::steady_clock::time_point> deadline;
  VtolCertificateOptions certificate;

  std::string Validate(int num_phases) const;
};

enum class VtolStatus {
  kSolved,        // full problem solved and certificate passed
  kNotCertified,  // solved, certificate failed
  kNotConverged,  // a stage stopped without converging
  kInvalidInput,
  kCancelled,
  kTimeLimit,
  kFailed,
};
const char* ToString(VtolStatus s);
inline bool IsSolved(VtolStatus s) { return s == VtolStatus::kSolved; }
inline bool HasTrajectory(VtolStatus s) {
  return s == VtolStatus::kSolved || s == VtolStatus::kNotCertified ||
         s == VtolStatus::kNotConverged;
}

// One NLP solve of the pipeline ("phase 1 alone", ..., "full").
struct VtolStage {
  std::string name;
  nlp::Status status = nlp::Status::kNotRun;
  int iterations = 0;
  double objective = 0.0;
  double end_violation = 0.0;  // soft end conditions, worst violation/scale
  double seconds = 0.0;
  int variables = 0, constraints = 0;
};

struct VtolTimes {
  double guess_s = 0.0;   // flying / building the guesses (caller's)
  double phases_s = 0.0;  // all phase-alone solves
  double full_s = 0.0;
  double certificate_s = 0.0;
  double total_s = 0.0;
};

struct VtolResult {
  VtolStatus status = VtolStatus::kFailed;
  std::string message;
  ocp::Trajectory trajectory;  // Hermite-Simpson, mesh points as nodes
  std::vector<VtolPhaseStats> phases;
  VtolCertificate certificate;
  std::vector<VtolStage> stages;
  std::vector<nlp::IterationRecord> history;  // of the full solve
  // Mesh passes of the full solve (one entry on a fixed mesh) and whether
  // the refinement met mesh_tolerance (false on a fixed mesh).
  std::vector<nlp::MeshPass> mesh_passes;
  bool mesh_converged = false;
  VtolTimes times;
  double energy_j = 0.0;
  double guess_energy_j = 0.0;  // of the guess trajectories, P_el integrated
};

// Never throws. `guesses`: one per phase (e.g. INDI flights resampled).
VtolResult SolveVtolMission(const VtolMission& mission,
                            const std::vector<ocp::PhaseTrajectory>& guesses,
                            const VtolSolveOptions& options);

}  // namespace vertiplan::missions
