#include "solver/nlp/ocp_solve.h"

#include <exception>

#include "solver/nlp/ocp_adapter.h"

namespace vertiplan::nlp {
namespace {

// a(e) + b(e): a phase's linear Mayer term plus an extra endpoint cost.
class SumEndpoint final : public transcription::EndpointFunction {
 public:
  SumEndpoint(std::shared_ptr<const transcription::EndpointFunction> a,
              std::shared_ptr<const transcription::EndpointFunction> b)
      : a_(std::move(a)), b_(std::move(b)) {}
  int num_states() const override { return a_->num_states(); }
  double Evaluate(const Eigen::VectorXd& e) const override {
    return a_->Evaluate(e) + b_->Evaluate(e);
  }
  ocp::Ad1 Evaluate(const ocp::Ad1Vector& e) const override {
    return a_->Evaluate(e) + b_->Evaluate(e);
  }
  ocp::Ad2 Evaluate(const ocp::Ad2Vector& e) const override {
    return a_->Evaluate(e) + b_->Evaluate(e);
  }

 private:
  std::shared_ptr<const transcription::EndpointFunction> a_, b_;
};

}  // namespace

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
  if (!endpoint_costs.empty() &&
      static_cast<int>(endpoint_costs.size()) != num_phases) {
    return "endpoint_costs: empty or one entry per phase";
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
    for (size_t p = 0; p < options.endpoint_costs.size(); ++p) {
      const auto& extra = options.endpoint_costs[p];
      if (!extra) continue;
      auto& ph = cp.phases[p];
      if (extra->num_states() != ph.num_states()) {
        return fail(Status::kInvalidInput,
                    "options.endpoint_costs[" + std::to_string(p) +
                        "]: num_states must equal the phase's");
      }
      ph.mayer =
          ph.mayer ? std::make_shared<SumEndpoint>(ph.mayer, extra) : extra;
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
