#include "solver/nlp/ocp_solve.h"

#include <exception>

#include "solver/nlp/ocp_adapter.h"

namespace vertiplan::nlp {

std::string OcpSolveOptions::Validate(int num_phases) const {
  if (std::string m = settings.Validate(); !m.empty()) return "settings." + m;
  if (std::string m = mesh.Validate(); !m.empty()) return m;
  if (std::string m = verify.Validate(); !m.empty()) return "verify." + m;
  if (!initial_intervals.empty()) {
    if (static_cast<int>(initial_intervals.size()) != num_phases) {
      return "initial_intervals: one entry per phase";
    }
    for (int n : initial_intervals) {
      if (n < 1) return "initial_intervals: every entry must be >= 1";
    }
  }
  return "";
}

OcpSolveResult SolveOcp(const ocp::MultiPhaseProblem& problem,
                        const ocp::Trajectory& guess,
                        const OcpSolveOptions& options) {
  OcpSolveResult out;
  auto fail = [&](Status s, std::string m) {
    out.refinement.status = s;
    out.refinement.message = std::move(m);
    return out;
  };
  try {
    if (std::string m = options.Validate(problem.num_phases()); !m.empty()) {
      return fail(Status::kInvalidInput, "options." + m);
    }
    transcription::CollocationProblem cp;
    if (std::string m = ToCollocationProblem(problem, cp); !m.empty()) {
      return fail(Status::kInvalidInput, m);
    }
    if (std::string m = guess.Validate(problem); !m.empty()) {
      return fail(Status::kInvalidInput, "guess." + m);
    }
    InitialGuess start = GuessFromTrajectory(guess);
    start.near_solution = options.near_solution;
    std::vector<transcription::PhaseMesh> meshes;
    for (int p = 0; p < problem.num_phases(); ++p) {
      meshes.push_back(transcription::PhaseMesh::Uniform(
          options.initial_intervals.empty() ? 10
                                            : options.initial_intervals[p]));
    }
    MeshRefinementSettings mesh = options.mesh;
    if (!options.refine) mesh.max_passes = 1;
    out.refinement =
        SolveWithMeshRefinement(cp, meshes, options.settings, mesh, start);
    if (!options.refine && out.refinement.final.is_solved()) {
      out.refinement.status =
          out.refinement.final.status;  // one mesh: no tolerance to meet
    }
    const auto& sol = out.refinement.final.solution;
    if (!sol.phases.empty()) {
      out.trajectory = ToTrajectory(sol, problem.initial_time);
      out.certificate = verify::Verify(problem, out.trajectory, options.verify);
    }
  } catch (const std::exception& e) {
    return fail(Status::kNumericalFailure,
                std::string("exception: ") + e.what());
  }
  return out;
}

}  // namespace vertiplan::nlp
