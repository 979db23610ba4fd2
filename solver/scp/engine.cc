#include "solver/scp/engine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>
#include <vector>

#include "solver/conic/solver.h"
#include "solver/scp/stop_request.h"
#include "solver/scp/subproblem.h"
#include "solver/scp/subproblem_accuracy.h"

namespace vertiplan::scp {
namespace {

using Clock = std::chrono::steady_clock;

// Interior-point iterations allowed to a subproblem without slacks (virtual
// control on demand); they take about 10 when the subproblem is well posed.
constexpr int kOnDemandMaxConicIterations = 40;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Step sup|z - zbar| per state (max over phases, phases must share nx for the
// summary; a phase with fewer states contributes to its leading entries) and
// per duration; and trust-region activity.
void MeasureStep(const transcription::VariableLayout& lay,
                 const Eigen::VectorXd& z, const Eigen::VectorXd& zbar,
                 const Options& opt, double radius, IterationRecord* rec,
                 bool* within_tolerance, double* box_fraction) {
  double frac = 0.0;  // largest |step| / (radius * delta)
  int nx_max = 0;
  for (int p = 0; p < lay.num_phases(); ++p)
    nx_max = std::max(nx_max, lay.nx(p));
  rec->step_state = Eigen::VectorXd::Zero(nx_max);
  rec->step_duration = Eigen::VectorXd::Zero(lay.num_phases());
  rec->trust_region_active_state = Eigen::VectorXi::Zero(nx_max);
  rec->trust_region_active_duration = Eigen::VectorXi::Zero(lay.num_phases());
  bool ok = true;
  for (int p = 0; p < lay.num_phases(); ++p) {
    for (int j = 0; j < lay.nx(p); ++j) {
      const double d = radius * opt.trust_region_state[p][j];
      double m = 0.0;
      for (int k = 0; k < lay.num_nodes(p); ++k) {
        const int c = lay.state(p, k) + j;
        const double step = std::abs(z[c] - zbar[c]);
        m = std::max(m, step);
        if (std::isfinite(d)) frac = std::max(frac, step / d);
        if (step >= (1.0 - 1e-3) * d) ++rec->trust_region_active_state[j];
      }
      rec->step_state[j] = std::max(rec->step_state[j], m);
      if (m > opt.tolerance_state[p][j]) ok = false;
    }
    const int c = lay.duration(p);
    const double step = std::abs(z[c] - zbar[c]);
    rec->step_duration[p] = step;
    const double dd = radius * opt.trust_region_duration[p];
    if (std::isfinite(dd)) frac = std::max(frac, step / dd);
    if (step >= (1.0 - 1e-3) * dd) {
      ++rec->trust_region_active_duration[p];
    }
    if (step > opt.tolerance_duration[p]) ok = false;
  }
  *within_tolerance = ok;
  *box_fraction = std::min(frac, 1.0);
}

}  // namespace

std::string_view ToString(Status status) {
  switch (status) {
    case Status::kNotRun:
      return "not_run";
    case Status::kConverged:
      return "converged";
    case Status::kMaxIterations:
      return "max_iterations";
    case Status::kSubproblemInfeasible:
      return "subproblem_infeasible";
    case Status::kSubproblemFailed:
      return "subproblem_failed";
    case Status::kTrustRegionCollapsed:
      return "trust_region_collapsed";
    case Status::kInfeasible:
      return "infeasible";
    case Status::kCancelled:
      return "cancelled";
    case Status::kDeadline:
      return "deadline";
    case Status::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

Result Solve(transcription::Transcription& tr, const Eigen::VectorXd& z0,
             const Options& options, const Control& control) {
  Result res;
  const Clock::time_point t_start = Clock::now();
  const auto& prob = tr.problem();
  std::string err = prob.Validate();
  if (err.empty()) err = tr.Validate();
  if (err.empty()) err = options.Validate(prob.num_phases());
  if (err.empty() && z0.size() != tr.num_variables()) {
    err = "z0: size must equal the transcription's variable count";
  }
  if (err.empty() && !z0.allFinite()) err = "z0: must be finite";
  for (const auto& ph : prob.phases) {
    if (err.empty() && !ph.nonconvex_constraints.empty()) {
      err = "phase " + ph.name +
            ": nonconvex path constraints are not supported by SCP yet";
    }
  }
  if (!err.empty()) {
    res.status = Status::kInvalidInput;
    res.message = err;
    return res;
  }

  const bool robust = options.mode == Mode::kRobust;
  const double lambda = options.virtual_control_weight;
  // Robust mode with slacks on demand: a ladder of subproblem forms, from
  // the hardest the options allow (defects as equalities, path rows hard)
  // to all slacks: {hard, hard} -> {hard, soft path rows} -> {soft, soft}.
  // A form whose subproblem is not cleanly solved hands over to the next
  // one for good. Each form has its own conic solver (its own sparsity) and
  // the cost scale of the first.
  std::vector<Subproblem::Soft> ladder;
  if (robust) {
    Subproblem::Soft f{!options.virtual_control_on_demand,
                       !options.path_slack_on_demand};
    ladder.push_back(f);
    if (!f.path_rows) {
      f.path_rows = true;
      ladder.push_back(f);
    }
    if (!f.defects) ladder.push_back(Subproblem::Soft{});
  } else {
    ladder.push_back(Subproblem::Soft{});  // unused by the paper mode
  }
  const int num_forms = static_cast<int>(ladder.size());
  std::vector<std::optional<Subproblem>> forms(num_forms);
  std::vector<conic::Solver> solvers(num_forms);
  std::vector<char> solver_ready(num_forms, 0);
  std::vector<char> warm_ok(num_forms,
                            0);  // its last solution can start the next
  std::vector<conic::Settings> settings(num_forms, options.conic);
  for (int f = 0; f + 1 < num_forms; ++f) {
    // A hard form gets fewer interior-point iterations: one that needs
    // many is nearly infeasible, and the slacks are the cure.
    settings[f].max_iterations =
        std::min(settings[f].max_iterations, kOnDemandMaxConicIterations);
  }
  forms[0].emplace(tr, options, ladder[0]);
  Subproblem* sub = &*forms[0];
  int form = 0;
  // Polled by the conic solver once per interior-point iteration: the
  // caller's cancellation, then the loop's own early stops
  // (subproblem_accuracy.h): an inexact subproblem that meets its loose
  // tolerance, and a form without slacks that turns out nearly infeasible.
  enum class EarlyStop { kNone, kCaller, kInexact, kNearlyInfeasible };
  EarlyStop early = EarlyStop::kNone;
  double loose = 0.0;  // this subproblem's inexact tolerance (0: none)
  for (int f = 0; f < num_forms; ++f) {
    const bool has_next = f + 1 < num_forms;
    solvers[f].SetCancelCallback([&, f, has_next] {
      if (control.should_cancel && control.should_cancel()) {
        early = EarlyStop::kCaller;
        return true;
      }
      const std::vector<conic::IterationRecord>& h = solvers[f].info().history;
      if (h.empty()) return false;
      if (loose > 0.0 && MeetsTolerance(h.back(), loose)) {
        early = EarlyStop::kInexact;
        return true;
      }
      if (has_next && options.nearly_infeasible_min_iterations > 0 &&
          NearlyInfeasible(h, settings[f].tol_feas,
                           options.nearly_infeasible_min_iterations)) {
        early = EarlyStop::kNearlyInfeasible;
        return true;
      }
      return false;
    });
  }
  // Set after an inexact step that met the convergence test: the next
  // subproblem is solved in full, and convergence judged on it.
  bool force_accurate = false;

  Eigen::VectorXd zbar = z0;
  Eigen::VectorXd zc(z0.size());
  Eigen::VectorXd defects(tr.num_defects());
  Eigen::VectorXd path_rows(tr.num_path_rows());
  double r = 1.0;  // radius relative to options.radius_factor * baseline
  double merit_bar = 0.0;
  double l1_bar = 0.0;  // l1 defect of the reference (its merit's penalty)
  double cost_bar = 0.0;
  double maxdef_bar = 0.0;
  double last_dyn = 0.0, last_path = 0.0;  // parts of maxdef_bar
  std::vector<double> merit_history;  // reference merit after each iteration
  merit_history.reserve(options.max_iterations);
  auto stalled = [&] {
    const int w = options.stall_iterations;
    const int n = static_cast<int>(merit_history.size());
    if (w <= 0 || n <= w || maxdef_bar <= options.infeasible_defect) {
      return false;
    }
    const double before = merit_history[n - 1 - w];
    return before - merit_bar <=
           options.stall_tolerance * std::max(1.0, std::abs(before));
  };

  // Cost, l1 of the scaled defects and path-row violations, and their
  // maxima (dynamics defect rows, path rows).
  struct Eval {
    double cost = 0.0, l1 = 0.0, max_dyn = 0.0, max_path = 0.0;
    double max() const { return std::max(max_dyn, max_path); }
  };
  // A candidate's evaluation also linearises it (held back until it is
  // accepted: Transcription::AcceptCandidate), from the same propagation.
  auto evaluate = [&](const Eigen::VectorXd& z, bool candidate) {
    const Clock::time_point t0 = Clock::now();
    Eval e;
    e.cost = tr.Cost(z);
    if (candidate) {
      tr.EvaluateCandidate(z, defects, path_rows);
    } else {
      tr.DefectsAndPathRows(z, defects, path_rows);
    }
    const Eigen::VectorXd& ds = sub->defect_row_scale();
    for (Eigen::Index i = 0; i < defects.size(); ++i) {
      const double d = std::abs(defects[i] * ds[i]);
      e.l1 += d;
      e.max_dyn = std::max(e.max_dyn, d);
    }
    if (path_rows.size()) {
      for (Eigen::Index i = 0; i < path_rows.size(); ++i) {
        const double v = std::max(path_rows[i], 0.0);
        e.l1 += v;
        e.max_path = std::max(e.max_path, v);
      }
    }
    res.timings.evaluate_s += Seconds(t0, Clock::now());
    return e;
  };

  {
    const Clock::time_point t0 = Clock::now();
    tr.Linearize(zbar);
    res.timings.linearize_assemble_s += Seconds(t0, Clock::now());
  }
  bool first = true;
  Status status = Status::kNotRun;
  std::string message;
  for (int it = 1; it <= options.max_iterations; ++it) {
    if (StopRequested(control.should_cancel, control.deadline, it, &status,
                      &message)) {
      break;
    }
    IterationRecord rec;
    rec.iteration = it;
    const double radius = r * options.radius_factor;
    rec.radius_factor = radius;
    Clock::time_point t0 = Clock::now();
    sub->Assemble(zbar, radius);
    rec.assemble_time_s = Seconds(t0, Clock::now());
    res.timings.linearize_assemble_s += rec.assemble_time_s;
    const double js = sub->cost_scale();
    if (first) {
      const Eval e = evaluate(zbar, false);
      cost_bar = e.cost;
      maxdef_bar = e.max();
      last_dyn = e.max_dyn;
      last_path = e.max_path;
      l1_bar = e.l1;
      merit_bar = cost_bar / js + lambda * e.l1;
      first = false;
    }
    rec.soft_defects = sub->soft_defects();
    rec.soft_path_rows = sub->soft_path_rows();
    const conic::Problem& qp = sub->problem();
    conic::Solver& solver = solvers[form];
    t0 = Clock::now();
    conic::Status st;
    if (!solver_ready[form]) {
      st = solver.Setup(qp, settings[form]);
      res.timings.conic_setup_s += Seconds(t0, Clock::now());
      if (st == conic::Status::kInvalidInput) {
        status = Status::kSubproblemFailed;
        message =
            "conic setup rejected the subproblem: " + solver.info().message;
        break;
      }
      solver_ready[form] = true;
    } else {
      solver.UpdateMatrices(qp.P, qp.A, qp.G);
      solver.UpdateLinearCost(qp.q);
      solver.UpdateEqualityRhs(qp.b);
      solver.UpdateConeRhs(qp.h);
      res.timings.conic_setup_s += Seconds(t0, Clock::now());
    }
    early = EarlyStop::kNone;
    // Only without slacks: a form with them runs because a hard subproblem
    // failed, and its penalty merit decides the infeasibility verdict.
    loose = robust && !force_accurate && !sub->virtual_control()
                ? InexactTolerance(options, maxdef_bar)
                : 0.0;
    force_accurate = false;
    t0 = Clock::now();
    // From the previous subproblem of this form if it was solved, to the
    // conic tolerances or to an inexact one (its iterate is interior).
    if (robust && options.warm_start_weight > 0.0 && warm_ok[form]) {
      solver.SetWarmStart(solver.solution(), options.warm_start_weight);
    }
    st = solver.Solve();
    rec.subproblem_time_s = Seconds(t0, Clock::now());
    if (st == conic::Status::kCancelled) {
      if (early == EarlyStop::kInexact) {
        st = conic::Status::kSolved;  // to the loose tolerance asked for
        rec.subproblem_tolerance = loose;
      } else if (early == EarlyStop::kNearlyInfeasible) {
        st = conic::Status::kUnsolved;  // no verdict: the next form decides
        rec.subproblem_abandoned = true;
      }
    }
    warm_ok[form] = conic::IsSolved(st);
    const bool accurate = rec.subproblem_tolerance == 0.0;
    res.timings.conic_solve_s += rec.subproblem_time_s;
    rec.subproblem_status = st;
    rec.subproblem_iterations = solver.info().iterations;
    rec.subproblem_kkt_dim = solver.info().kkt_dim;
    rec.subproblem_kkt_nnz = solver.info().kkt_nnz;
    rec.subproblem_factor_nnz = solver.info().factor_nnz;
    res.iterations = it;

    // Virtual control on demand: a hard subproblem that is not cleanly
    // solved (infeasible, or only to the reduced tolerances, or out of
    // iterations: nearly infeasible) is solved again with the slacks.
    const bool switch_form = form + 1 < num_forms &&
                             st != conic::Status::kSolved &&
                             st != conic::Status::kCancelled;
    if (!conic::IsSolved(st) || switch_form) {
      rec.accepted = false;
      rec.cost = cost_bar;
      res.history.push_back(rec);
      if (control.on_iteration) control.on_iteration(res.history.back());
      if (switch_form) {
        // From now on the next form, at the same reference and radius.
        Options o = options;
        o.cost_scale = forms[0]->cost_scale();
        ++form;
        forms[form].emplace(tr, o, ladder[form]);
        sub = &*forms[form];
        continue;
      }
      if (robust && st != conic::Status::kCancelled &&
          r * options.shrink >= options.min_radius_factor) {
        r *= options.shrink;
        continue;
      }
      status = FromConicStatus(st);
      message = "subproblem " + std::to_string(it) + ": " +
                std::string(conic::ToString(st)) + " (" +
                solver.info().message + ")";
      break;
    }
    const Eigen::VectorXd& x = solver.solution().x;
    sub->Extract(x, zc);
    const double model = sub->Objective(x) - sub->ProximalTerm(x, zbar);
    rec.virtual_control_l1 = sub->VirtualControlL1(x);
    rec.model_objective = (model - lambda * rec.virtual_control_l1) * js;
    bool step_ok = false;
    double box_fraction = 1.0;
    MeasureStep(tr.layout(), zc, zbar, options, radius, &rec, &step_ok,
                &box_fraction);
    const Eval ec = evaluate(zc, true);
    const double cost_c = ec.cost, maxdef_c = ec.max();
    rec.cost = cost_c;
    rec.max_defect = maxdef_c;
    rec.max_dynamics_defect = ec.max_dyn;
    rec.max_path_violation = ec.max_path;
    rec.merit = cost_c / js + lambda * ec.l1;
    if (control.diagnostic) rec.relaxation_gap = control.diagnostic(zc);

    bool converged = false;
    if (!robust) {
      // Paper: always take the step; stop on (65).
      rec.accepted = true;
      converged = step_ok;
    } else {
      const double predicted = merit_bar - model;
      const double actual = merit_bar - rec.merit;
      const double tiny = 1e-12 * std::max(1.0, std::abs(merit_bar));
      rec.rho = predicted > tiny ? actual / predicted
                                 : (actual >= -tiny ? 1.0 : -1.0);
      const bool defect_ok = maxdef_c <= options.defect_tolerance;
      const double flat_tol =
          options.merit_tolerance * std::max(1.0, std::abs(merit_bar));
      // At a reference within the defect tolerance, the penalty on its
      // residual defects is not a decrease a step can realise: the model
      // (linearised defects met to the conic tolerance) predicts their
      // removal, every step leaves defects of the same size, and the ratio
      // is noise. Flat then means that the cost part of the prediction is.
      const bool flat = predicted <= flat_tol ||
                        (maxdef_bar <= options.defect_tolerance &&
                         std::abs(predicted - lambda * l1_bar) <= flat_tol);
      rec.accepted = rec.rho >= options.rho0 || (step_ok && defect_ok);
      converged = rec.accepted && defect_ok && (step_ok || flat);
      if (converged && !accurate) {
        // Judged again on a subproblem solved in full, from this step.
        converged = false;
        force_accurate = true;
      }
      // The model value is only as exact as the conic solve: an increase
      // within its gap tolerance is noise, not a reference off the convex
      // constraints.
      const double gap_abs =
          accurate ? options.conic.tol_gap_abs : rec.subproblem_tolerance;
      const double gap_rel =
          accurate ? options.conic.tol_gap_rel : rec.subproblem_tolerance;
      const double noise =
          10.0 * (gap_abs + gap_rel * std::max(1.0, std::abs(model)));
      if (predicted < -std::max(tiny, noise)) {
        // The reference violates the convex constraints (e.g. a guess off
        // its boundary conditions): any subproblem solution is progress.
        rec.accepted = true;
        rec.rho = 1.0;
        converged = false;
      } else if (!rec.accepted && flat && accurate &&
                 maxdef_bar <= options.defect_tolerance) {
        // The model sees no decrease left at the reference: stop there.
        converged = true;
      }
      if (!rec.accepted || rec.rho < options.rho1) {
        // Shrink from the step actually taken: a step well inside the box
        // would come back unchanged from a box that is merely halved.
        double f = options.shrink;
        if (!rec.accepted && options.rejection_exponent > 0.0 &&
            rec.rho < options.rho0) {
          // The mismatch 1 - rho grows like r^e (second-order error over a
          // first-order decrease): go straight to the radius the model
          // says is accepted instead of halving into it.
          const double m =
              (1.0 - options.rejection_target_rho) / (1.0 - rec.rho);
          f = std::clamp(std::pow(m, 1.0 / options.rejection_exponent), 1e-3,
                         options.shrink);
        }
        r *= f * std::max(box_fraction, 1e-2);
      } else if (rec.rho >= options.rho2) {
        r = std::min(r * options.grow, options.max_radius_factor);
      }
      if (rec.accepted && ec.max_dyn > options.defect_tolerance &&
          maxdef_c <= options.endgame_defect) {
        // Endgame: what defect is left is the second-order error of the
        // step itself (~ c r^2); the next step's Newton part removes it, so
        // a radius with c r^2 below the tolerance lands within it at once,
        // instead of halving r over many iterations at the noise level.
        r = std::min(r, (radius / options.radius_factor) *
                            std::sqrt(options.endgame_safety *
                                      options.defect_tolerance / ec.max_dyn));
        r = std::max(r, 2.0 * options.min_radius_factor);
      }
    }
    if (rec.accepted) {
      zbar.swap(zc);
      cost_bar = cost_c;
      maxdef_bar = maxdef_c;
      last_dyn = ec.max_dyn;
      last_path = ec.max_path;
      merit_bar = rec.merit;
      l1_bar = ec.l1;
      if (!converged) {
        t0 = Clock::now();
        tr.AcceptCandidate();
        res.timings.linearize_assemble_s += Seconds(t0, Clock::now());
      }
    }
    res.history.push_back(rec);
    if (control.on_iteration) control.on_iteration(res.history.back());
    if (converged) {
      status = Status::kConverged;
      message = "converged in " + std::to_string(it) + " iterations";
      break;
    }
    if (robust && r < options.min_radius_factor) {
      status = Status::kTrustRegionCollapsed;
      message = "trust region shrank below min_radius_factor at iteration " +
                std::to_string(it);
      break;
    }
    // Stall with a defect that stays: the reference merit (mostly penalty)
    // no longer falls, so more iterations will not make the plan flyable.
    merit_history.push_back(merit_bar);
    if (robust && stalled()) {
      status = Status::kInfeasible;
      break;
    }
  }
  double vc = 0.0;  // virtual control of the last accepted subproblem
  for (const IterationRecord& h : res.history) {
    if (h.accepted) vc = h.virtual_control_l1;
  }
  // Out of iterations (or radius) with defects that did not vanish and a
  // linearised problem that still needs virtual control: say so, with the
  // evidence, rather than a bare iteration limit.
  const bool exhausted =
      (status == Status::kNotRun || status == Status::kTrustRegionCollapsed) &&
      options.stall_iterations > 0 &&
      res.iterations >= options.stall_iterations &&
      vc > options.infeasible_defect;
  if (robust && maxdef_bar > options.infeasible_defect &&
      (status == Status::kInfeasible || exhausted)) {
    std::ostringstream os;
    os << "infeasible: the virtual control could not be driven to zero in "
       << res.iterations
       << " iterations: the returned iterate has max scaled defect "
       << maxdef_bar << " (dynamics " << last_dyn << ", path " << last_path
       << "; tolerance " << options.defect_tolerance
       << "), last accepted virtual control l1 " << vc
       << "; the constraints (e.g. the required time of arrival) cannot all "
          "be met";
    status = Status::kInfeasible;
    message = os.str();
  }
  if (status == Status::kNotRun) {
    status = Status::kMaxIterations;
    message = "no convergence within " +
              std::to_string(options.max_iterations) + " iterations";
  }
  res.status = status;
  res.message = message;
  res.z = zbar;
  res.trajectory = tr.ToTrajectory(zbar);
  res.cost = cost_bar;
  res.max_defect = maxdef_bar;
  res.timings.total_s = Seconds(t_start, Clock::now());
  return res;
}

}  // namespace vertiplan::scp
