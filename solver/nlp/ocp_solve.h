#pragma once

#include <memory>
#include <string>
#include <vector>

#include "solver/nlp/mesh_refinement.h"
#include "solver/nlp/settings.h"
#include "solver/ocp/multi_phase_problem.h"
#include "solver/ocp/trajectory.h"
#include "solver/transcription/collocation_functions.h"
#include "solver/verify/certificate.h"

namespace vertiplan::nlp {

// The NLP method on any engine problem: transcribe, solve with Ipopt, refine
// the mesh, certify by re-integration.
struct OcpSolveOptions {
  Settings settings;
  MeshRefinementSettings mesh;
  bool refine = true;                  // false: one solve on the initial mesh
  std::vector<int> initial_intervals;  // per phase; empty: 10 each
  bool near_solution = false;          // the guess is close to a solution
  verify::VerifyOptions verify;
  // Empty, or one entry per phase (null: none): smooth endpoint terms
  // phi([x0; xf; duration]) added to that phase's cost, beyond what
  // ocp::MayerCost (linear) can express, e.g. soft end conditions.
  std::vector<std::shared_ptr<const transcription::EndpointFunction>>
      endpoint_costs;

  std::string Validate(int num_phases) const;
};

struct OcpSolveResult {
  RefinementResult refinement;
  ocp::Trajectory trajectory;       // mesh points as nodes, problem time
  verify::Certificate certificate;  // of `trajectory`
  bool is_solved() const { return refinement.is_solved(); }
};

// `guess` may be any trajectory of the problem (straight line, SCP solution,
// cached plan); it is sampled onto the collocation points. Never throws.
OcpSolveResult SolveOcp(const ocp::MultiPhaseProblem& problem,
                        const ocp::Trajectory& guess,
                        const OcpSolveOptions& options);

}  // namespace vertiplan::nlp
