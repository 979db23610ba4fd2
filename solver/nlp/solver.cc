#include "solver/nlp/solver.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <chrono>
#include <exception>

#include "solver/nlp/interpolant_rows.h"
#include "solver/nlp/ipopt_problem.h"

namespace vertiplan::nlp {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

Status MapStatus(Ipopt::ApplicationReturnStatus s, bool cancelled,
                 bool deadline) {
  if (cancelled) return Status::kCancelled;
  if (deadline) return Status::kTimeLimit;
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return Status::kSolved;
    case Ipopt::Solved_To_Acceptable_Level:
      return Status::kSolvedAcceptable;
    case Ipopt::Infeasible_Problem_Detected:
    case Ipopt::Restoration_Failed:
      return Status::kInfeasible;
    case Ipopt::Maximum_Iterations_Exceeded:
      return Status::kMaxIterations;
    case Ipopt::Maximum_CpuTime_Exceeded:
      return Status::kTimeLimit;
    case Ipopt::User_Requested_Stop:
      return Status::kCancelled;
    case Ipopt::Invalid_Option:
    case Ipopt::Invalid_Problem_Definition:
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return Status::kInvalidInput;
    default:
      return Status::kNumericalFailure;
  }
}

Result SolveImpl(const transcription::CollocationProblem& problem,
                 const std::vector<transcription::PhaseMesh>& meshes,
                 const Settings& settings, const InitialGuess& guess) {
  Result result;
  const auto t0 = Clock::now();
  if (std::string msg = settings.Validate(); !msg.empty()) {
    result.status = Status::kInvalidInput;
    result.message = "settings." + msg;
    return result;
  }
  transcription::Collocation nlp;
  if (std::string msg = nlp.Setup(problem, meshes, settings.scheme);
      !msg.empty()) {
    result.status = Status::kInvalidInput;
    result.message = msg;
    return result;
  }
  nlp.set_hessian_mode(
      settings.differenced_hessian
          ? transcription::Collocation::HessianMode::kDifferencedGradient
          : transcription::Collocation::HessianMode::kNestedAd);
  nlp.set_reverse_hessian(settings.reverse_mode_hessian);
  InterpolantRows extra =
      InterpolantRows::Build(problem, nlp, settings.bound_control_interpolant,
                             settings.bound_integrator_states);
  if (std::string msg = extra.Bind(nlp); !msg.empty()) {
    result.status = Status::kInvalidInput;
    result.message = msg;
    return result;
  }
  result.num_variables = nlp.num_variables();
  result.num_constraints = nlp.num_constraints() + extra.size();
  result.jacobian_nnz = nlp.jacobian_nnz() + 3 * extra.size();
  result.hessian_nnz = nlp.hessian_nnz();

  Eigen::VectorXd start;
  bool warm = false;
  if (guess.x.size() != 0) {
    if (guess.x.size() != nlp.num_variables()) {
      result.status = Status::kInvalidInput;
      result.message = "guess.x: size differs from the number of NLP variables";
      return result;
    }
    start = guess.x;
    warm = guess.lambda.size() == nlp.num_constraints() &&
           guess.z_lower.size() == nlp.num_variables() &&
           guess.z_upper.size() == nlp.num_variables();
  } else if (guess.solution != nullptr) {
    if (guess.solution->phases.size() != problem.phases.size()) {
      result.status = Status::kInvalidInput;
      result.message =
          "guess.solution: number of phases differs from the problem";
      return result;
    }
    start = nlp.Pack(*guess.solution);
  } else if (guess.function &&
             guess.durations.size() == problem.phases.size()) {
    start = nlp.Pack(guess.durations, guess.function);
  } else {
    result.status = Status::kInvalidInput;
    result.message =
        "guess: give x, a solution, or a function with one duration per phase";
    return result;
  }
  // Ipopt pushes the start inside the bounds itself; keep it finite.
  if (!start.allFinite()) {
    result.status = Status::kInvalidInput;
    result.message = "guess: contains non-finite values";
    return result;
  }

  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  Ipopt::OptionsList& o = *app->Options();
  o.SetIntegerValue("print_level", settings.print_level);
  o.SetStringValue("sb", "yes");
  o.SetNumericValue("tol", settings.tolerance);
  o.SetNumericValue("constr_viol_tol", settings.constraint_tolerance);
  o.SetNumericValue("acceptable_tol", settings.acceptable_tolerance);
  o.SetIntegerValue("max_iter", settings.max_iterations);
  o.SetNumericValue("max_cpu_time", settings.max_cpu_seconds);
  o.SetStringValue("linear_solver", settings.linear_solver);
  o.SetIntegerValue("mumps_pivot_order", settings.mumps_pivot_order);
  o.SetStringValue("mu_strategy", settings.mu_strategy);
  o.SetStringValue("hessian_approximation",
                   settings.exact_hessian ? "exact" : "limited-memory");
  o.SetStringValue("nlp_scaling_method",
                   settings.user_scaling ? "user-scaling" : "none");
  if (warm) {
    o.SetStringValue("warm_start_init_point", "yes");
    o.SetNumericValue("warm_start_bound_push", 1e-9);
    o.SetNumericValue("warm_start_mult_bound_push", 1e-9);
    o.SetNumericValue("mu_init", settings.warm_start_mu_init);
    if (settings.warm_start_scaled_termination) {
      o.SetNumericValue("dual_inf_tol", 1e20);
      o.SetNumericValue("compl_inf_tol", 1e20);
      o.SetNumericValue("acceptable_compl_inf_tol", 1e20);
    }
  } else if (guess.near_solution) {
    o.SetNumericValue("mu_init", settings.warm_mu_init);
    o.SetNumericValue("bound_push", 1e-6);
    o.SetNumericValue("bound_frac", 1e-6);
  }
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    result.status = Status::kInvalidInput;
    result.message = "ipopt: initialisation failed";
    return result;
  }
  Ipopt::SmartPtr<IpoptProblem> tnlp = new IpoptProblem(
      nlp, settings, start, warm ? guess.lambda : Eigen::VectorXd(),
      warm ? guess.z_lower : Eigen::VectorXd(),
      warm ? guess.z_upper : Eigen::VectorXd(), extra,
      warm ? guess.lambda_interpolant : Eigen::VectorXd(), result);
  const auto t1 = Clock::now();
  result.timings.setup_seconds = Seconds(t0, t1);
  const Ipopt::ApplicationReturnStatus s =
      app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(tnlp));
  const auto t2 = Clock::now();
  result.timings.solve_seconds = Seconds(t1, t2);
  result.status = MapStatus(s, tnlp->cancelled(), tnlp->deadline_passed());
  result.message = "ipopt status " + std::to_string(static_cast<int>(s));
  if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
      IsValid(stats)) {
    result.iterations = stats->IterationCount();
  } else {
    result.iterations = static_cast<int>(result.history.size()) - 1;
  }
  if (result.x.size() == nlp.num_variables())
    result.solution = nlp.Unpack(result.x.data());
  result.timings.total_seconds = Seconds(t0, Clock::now());
  return result;
}

}  // namespace

Result Solve(const transcription::CollocationProblem& problem,
             const std::vector<transcription::PhaseMesh>& meshes,
             const Settings& settings, const InitialGuess& guess) {
  try {
    return SolveImpl(problem, meshes, settings, guess);
  } catch (const std::exception& e) {
    Result r;
    r.status = Status::kNumericalFailure;
    r.message = std::string("exception: ") + e.what();
    return r;
  } catch (...) {
    Result r;
    r.status = Status::kNumericalFailure;
    r.message = "unknown exception";
    return r;
  }
}

}  // namespace vertiplan::nlp
