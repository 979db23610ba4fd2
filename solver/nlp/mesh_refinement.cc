#include "solver/nlp/mesh_refinement.h"

#include <chrono>
#include <cmath>

#include "solver/nlp/dual_transfer.h"
#include "solver/nlp/interpolant_rows.h"
#include "solver/nlp/interval_error.h"

namespace vertiplan::nlp {
namespace {

// The primal point of `solved` interpolated onto `meshes` with its
// multipliers carried over (TransferDuals); `guess` is left as it is when
// either transcription or the transfer fails.
void WarmStart(const transcription::CollocationProblem& problem,
               const std::vector<transcription::PhaseMesh>& old_meshes,
               const std::vector<transcription::PhaseMesh>& meshes,
               const Settings& settings, const Result& solved,
               InitialGuess& guess) {
  transcription::Collocation from, to;
  if (!from.Setup(problem, old_meshes, settings.scheme).empty() ||
      !to.Setup(problem, meshes, settings.scheme).empty() ||
      solved.x.size() != from.num_variables()) {
    return;
  }
  InitialGuess g;
  if (!TransferDuals(from, solved.lambda, solved.z_lower, solved.z_upper, to,
                     g.lambda, g.z_lower, g.z_upper)) {
    return;
  }
  const InterpolantRows rows_from =
      InterpolantRows::Build(problem, from, settings.bound_control_interpolant,
                             settings.bound_integrator_states);
  const InterpolantRows rows_to =
      InterpolantRows::Build(problem, to, settings.bound_control_interpolant,
                             settings.bound_integrator_states);
  if (rows_from.size() > 0 &&
      !TransferInterpolantDuals(from, rows_from, solved.lambda_interpolant, to,
                                rows_to, g.lambda_interpolant)) {
    return;
  }
  g.x = to.Pack(solved.solution);
  guess = std::move(g);
}

}  // namespace

RefinementResult SolveWithMeshRefinement(
    const transcription::CollocationProblem& problem,
    std::vector<transcription::PhaseMesh> meshes, const Settings& settings,
    const MeshRefinementSettings& mesh, const InitialGuess& guess) {
  RefinementResult out;
  const auto t0 = std::chrono::steady_clock::now();
  if (std::string msg = mesh.Validate(); !msg.empty()) {
    out.status = Status::kInvalidInput;
    out.message = msg;
    return out;
  }
  const int order = transcription::StencilFor(settings.scheme).order;
  InitialGuess current = guess;
  transcription::CollocationSolution previous;
  for (int pass = 1; pass <= mesh.max_passes; ++pass) {
    Result r = Solve(problem, meshes, settings, current);
    MeshPass rec;
    rec.pass = pass;
    for (const auto& m : meshes) rec.intervals.push_back(m.num_intervals());
    rec.nlp_iterations = std::max(0, r.iterations);
    rec.objective = r.objective;
    rec.solve_seconds = r.timings.total_seconds;
    rec.status = r.status;
    out.total_iterations += rec.nlp_iterations;
    if (!r.is_solved()) {
      out.status = r.status;
      out.message = "pass " + std::to_string(pass) + ": " + r.message;
      out.final = std::move(r);
      out.passes.push_back(rec);
      break;
    }
    out.errors = IntervalErrors(problem, r.solution);
    out.max_error = rec.max_error = MaxError(out.errors);
    out.passes.push_back(rec);
    out.final = std::move(r);
    if (out.max_error <= mesh.tolerance) {
      out.status = Status::kSolved;
      break;
    }
    const std::vector<transcription::PhaseMesh> old_meshes = meshes;
    bool grew = false;
    for (size_t p = 0; p < meshes.size(); ++p) {
      std::vector<int> pieces(meshes[p].num_intervals(), 1);
      int total = 0;
      for (int k = 0; k < meshes[p].num_intervals(); ++k) {
        const double e = out.errors[p][k];
        if (e > mesh.tolerance) {
          const double want =
              std::ceil(std::pow(e / mesh.tolerance, 1.0 / (order + 1)));
          pieces[k] = static_cast<int>(
              std::clamp(std::isfinite(want) ? want : 1e9, 2.0,
                         static_cast<double>(mesh.max_pieces)));
        }
        total += pieces[k];
      }
      if (total > mesh.max_intervals_per_phase) continue;
      if (total > meshes[p].num_intervals()) grew = true;
      meshes[p] = meshes[p].Split(pieces);
    }
    out.status = Status::kMeshNotConverged;
    out.message =
        "mesh tolerance not met after " + std::to_string(pass) + " passes";
    if (!grew) {
      out.message = "mesh tolerance not met: interval limit reached";
      break;
    }
    previous = out.final.solution;
    current = InitialGuess{};
    // Without multipliers a small initial barrier (near_solution) was
    // measured to cost more iterations here than Ipopt's default, so it is
    // not used.
    current.solution = &previous;
    if (mesh.warm_start_duals)
      WarmStart(problem, old_meshes, meshes, settings, out.final, current);
  }
  out.total_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
          .count();
  return out;
}

}  // namespace vertiplan::nlp
