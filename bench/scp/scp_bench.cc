// End-to-end cruise/descent solves (build, SCP, verification) for both
// scenarios and both convexifications, with time by stage as counters, and
// the paper-mode loop (fixed iteration count) as the in-run baseline.
//   ./build/test/bench/scp/scp_bench --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>

#include "bench/scp/ipopt_conic.h"
#include "solver/conic/solver.h"
#include "solver/missions/cruise_descent_solve.h"
#include "solver/scp/subproblem.h"
#include "solver/transcription/first_order_hold.h"
#include "solver/verify/certificate.h"

namespace {

using vertiplan::missions::Convexification;
using vertiplan::missions::CruiseDescentSolveOptions;
using vertiplan::missions::CruiseDescentSpec;
using vertiplan::missions::SolveCruiseDescent;

// The engine's options for a built mission: its trust region and the
// stopping tolerances (65), all else default.
vertiplan::scp::Options EngineOptions(
    const vertiplan::missions::CruiseDescentSetup& setup) {
  vertiplan::scp::Options o;
  o.trust_region_state = setup.trust_region_state;
  o.trust_region_duration = setup.trust_region_duration;
  o.tolerance_state = setup.tolerance_state;
  o.tolerance_duration = setup.tolerance_duration;
  return o;
}

// main_endgame: the endgame before 2e-5 / 0.15 (endgame_defect 1e-5,
// endgame_safety 0.25), an in-run baseline of the iteration policy.
void Run(benchmark::State& state, int scenario, Convexification conv,
         vertiplan::scp::Mode mode, bool exact_subproblems = false,
         bool main_endgame = false) {
  CruiseDescentSpec spec = scenario == 1 ? CruiseDescentSpec::Scenario1()
                                         : CruiseDescentSpec::Scenario2();
  spec.convexification = conv;
  CruiseDescentSolveOptions opt;
  opt.mode = mode;
  opt.exact_subproblems = exact_subproblems;
  if (main_endgame) {
    opt.adjust_engine = [](vertiplan::scp::Options* o) {
      o->endgame_defect = 1e-5;
      o->endgame_safety = 0.25;
    };
  }
  if (mode == vertiplan::scp::Mode::kPaper) opt.max_iterations = 30;
  double assemble = 0, setup = 0, solve = 0, eval = 0, scp_total = 0;
  int iterations = 0, ipm = 0;
  bool ok = true;
  for (auto _ : state) {
    const auto out = SolveCruiseDescent(spec, opt);
    const auto& t = out.scp.timings;
    ipm = 0;
    for (const auto& h : out.scp.history) ipm += h.subproblem_iterations;
    assemble += t.linearize_assemble_s;
    setup += t.conic_setup_s;
    solve += t.conic_solve_s;
    eval += t.evaluate_s;
    scp_total += t.total_s;
    iterations = out.scp.iterations;
    ok = ok && (mode == vertiplan::scp::Mode::kPaper || out.certified);
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["scp_iterations"] = iterations;
  state.counters["conic_ipm_iterations"] = ipm;
  state.counters["linearize_assemble_ms"] = 1e3 * assemble / n;
  state.counters["conic_setup_update_ms"] = 1e3 * setup / n;
  state.counters["conic_solve_ms"] = 1e3 * solve / n;
  state.counters["evaluate_ms"] = 1e3 * eval / n;
  state.counters["scp_loop_ms"] = 1e3 * scp_total / n;
  state.counters["conic_ms_per_subproblem"] =
      iterations ? 1e3 * solve / n / iterations : 0.0;
  if (!ok) state.SkipWithError("robust solve not certified");
}

void BM_Scenario1Quadratic(benchmark::State& s) {
  Run(s, 1, Convexification::kQuadratic, vertiplan::scp::Mode::kRobust);
}
void BM_Scenario1Relaxed(benchmark::State& s) {
  Run(s, 1, Convexification::kRelaxed, vertiplan::scp::Mode::kRobust);
}
void BM_Scenario2Quadratic(benchmark::State& s) {
  Run(s, 2, Convexification::kQuadratic, vertiplan::scp::Mode::kRobust);
}
void BM_Scenario2Relaxed(benchmark::State& s) {
  Run(s, 2, Convexification::kRelaxed, vertiplan::scp::Mode::kRobust);
}
// In-run baselines: every subproblem solved in full, hard subproblems run to
// their iteration limit (the loop before the inexact subproblems).
void BM_Scenario1QuadraticExact(benchmark::State& s) {
  Run(s, 1, Convexification::kQuadratic, vertiplan::scp::Mode::kRobust, true);
}
void BM_Scenario1RelaxedExact(benchmark::State& s) {
  Run(s, 1, Convexification::kRelaxed, vertiplan::scp::Mode::kRobust, true);
}
void BM_Scenario2QuadraticExact(benchmark::State& s) {
  Run(s, 2, Convexification::kQuadratic, vertiplan::scp::Mode::kRobust, true);
}
void BM_Scenario2RelaxedExact(benchmark::State& s) {
  Run(s, 2, Convexification::kRelaxed, vertiplan::scp::Mode::kRobust, true);
}
void BM_Scenario1QuadraticMainEndgame(benchmark::State& s) {
  Run(s, 1, Convexification::kQuadratic, vertiplan::scp::Mode::kRobust, false,
      true);
}
void BM_Scenario1RelaxedMainEndgame(benchmark::State& s) {
  Run(s, 1, Convexification::kRelaxed, vertiplan::scp::Mode::kRobust, false,
      true);
}
void BM_Scenario1QuadraticPaper30(benchmark::State& s) {
  Run(s, 1, Convexification::kQuadratic, vertiplan::scp::Mode::kPaper);
}

// Baselines in the same run: scenario 1, Problem 5, robust, build + SCP +
// verification on the full problem (control bounds included), with earlier
// defaults restored through the options. Main: the engine options before
// the speed-up (every defect and path row with its slack from the first
// subproblem, a rejected step halves the radius, min radius 1e-4).
// Previous: additionally the older bound rows on the squared violation
// without margin, grow on rho >= 0.7, no endgame radius. What the options
// cannot restore (the subproblem's merged bound and trust-region rows, the
// fixed-size FOH kernel, one propagation per candidate) is in both.
void RunWithOptions(benchmark::State& state, bool previous) {
  const auto setup =
      vertiplan::missions::BuildCruiseDescent(CruiseDescentSpec::Scenario1());
  vertiplan::transcription::FirstOrderHoldOptions fo;
  vertiplan::scp::Options o = EngineOptions(setup);
  o.virtual_control_on_demand = false;
  o.path_slack_on_demand = false;
  o.rejection_exponent = 0.0;
  o.min_radius_factor = 1e-4;
  o.inexact_defect_fraction = 0.0;
  o.nearly_infeasible_min_iterations = 0;
  if (previous) {
    fo.ctcs_root = false;
    fo.ctcs_margin_fraction = 0.0;
    o.rho2 = 0.7;
    o.endgame_defect = 0.0;
  }
  int iterations = 0, ipm = 0;
  bool ok = true;
  double solve = 0.0;
  for (auto _ : state) {
    const auto s =
        vertiplan::missions::BuildCruiseDescent(CruiseDescentSpec::Scenario1());
    vertiplan::transcription::FirstOrderHold tr(s.problem, s.mesh, fo);
    const auto r = vertiplan::scp::Solve(tr, tr.FromTrajectory(s.guess), o);
    const auto c = vertiplan::verify::Verify(s.problem, r.trajectory, {});
    iterations = r.iterations;
    ipm = 0;
    for (const auto& h : r.history) ipm += h.subproblem_iterations;
    solve += r.timings.conic_solve_s;
    ok = ok && r.status == vertiplan::scp::Status::kConverged && c.passed;
  }
  state.counters["scp_iterations"] = iterations;
  state.counters["conic_ipm_iterations"] = ipm;
  state.counters["conic_solve_ms"] =
      1e3 * solve / static_cast<double>(state.iterations());
  if (!ok) state.SkipWithError("baseline defaults: not converged/certified");
}
void BM_Scenario1QuadraticMainDefaults(benchmark::State& s) {
  RunWithOptions(s, false);
}
void BM_Scenario1QuadraticPreviousDefaults(benchmark::State& s) {
  RunWithOptions(s, true);
}

BENCHMARK(BM_Scenario1QuadraticPreviousDefaults)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK(BM_Scenario1QuadraticMainDefaults)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK(BM_Scenario1QuadraticExact)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK(BM_Scenario1QuadraticMainEndgame)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK(BM_Scenario1Quadratic)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Scenario1RelaxedMainEndgame)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK(BM_Scenario1RelaxedExact)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK(BM_Scenario1Relaxed)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Scenario2QuadraticExact)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK(BM_Scenario2Quadratic)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Scenario2RelaxedExact)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK(BM_Scenario2Relaxed)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Scenario1QuadraticPaper30)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

// The transcription stages alone, at scenario 1's converged plan (P5,
// robust, FOH; its bound-riding nodes exercise the constraint integrals):
// one linearisation (variational equations of every interval) and one
// candidate evaluation (flow, defects and path rows).
struct ConvergedScenario1 {
  vertiplan::missions::CruiseDescentSetup setup;
  std::unique_ptr<vertiplan::transcription::FirstOrderHold> tr;
  Eigen::VectorXd z;
  ConvergedScenario1() {
    setup =
        vertiplan::missions::BuildCruiseDescent(CruiseDescentSpec::Scenario1());
    tr = std::make_unique<vertiplan::transcription::FirstOrderHold>(
        setup.problem, setup.mesh);
    const vertiplan::scp::Options o = EngineOptions(setup);
    z = vertiplan::scp::Solve(*tr, tr->FromTrajectory(setup.guess), o).z;
  }
};

void BM_Scenario1Linearize(benchmark::State& state) {
  ConvergedScenario1 c;
  for (auto _ : state) c.tr->Linearize(c.z);
}
BENCHMARK(BM_Scenario1Linearize)->Unit(benchmark::kMicrosecond);

void BM_Scenario1Evaluate(benchmark::State& state) {
  ConvergedScenario1 c;
  Eigen::VectorXd d(c.tr->num_defects()), g(c.tr->num_path_rows());
  for (auto _ : state) {
    c.tr->DefectsAndPathRows(c.z, d, g);
    benchmark::DoNotOptimize(d.data());
  }
}
BENCHMARK(BM_Scenario1Evaluate)->Unit(benchmark::kMicrosecond);

// The first subproblem of scenario 1 (robust, FOH), by the conic solver and
// by Ipopt (baseline, same data): time per solve and the objectives.
struct FirstSubproblem {
  vertiplan::missions::CruiseDescentSetup setup;
  std::unique_ptr<vertiplan::transcription::FirstOrderHold> tr;
  std::unique_ptr<vertiplan::scp::Subproblem> sub;
  explicit FirstSubproblem(Convexification conv) {
    CruiseDescentSpec spec = CruiseDescentSpec::Scenario1();
    spec.convexification = conv;
    setup = vertiplan::missions::BuildCruiseDescent(spec);
    tr = std::make_unique<vertiplan::transcription::FirstOrderHold>(
        setup.problem, setup.mesh);
    const vertiplan::scp::Options o = EngineOptions(setup);
    const Eigen::VectorXd z = tr->FromTrajectory(setup.guess);
    tr->Linearize(z);
    sub = std::make_unique<vertiplan::scp::Subproblem>(*tr, o);
    sub->Assemble(z, 1.0);
  }
};

// Largest violation of x in the problem's equalities, orthant and cones:
// Ipopt's objective can undercut the conic one only by this much slack
// (its tolerance), which the dual bound of the conic solution rules out.
double MaxViolation(const vertiplan::conic::Problem& p,
                    const Eigen::VectorXd& x) {
  double v = p.b.size() ? (p.A * x - p.b).cwiseAbs().maxCoeff() : 0.0;
  const Eigen::VectorXd s = p.h - p.G * x;
  for (int i = 0; i < p.cones.nonnegative; ++i) v = std::max(v, -s[i]);
  int row = p.cones.nonnegative;
  for (int k : p.cones.soc) {
    v = std::max(v, s.segment(row + 1, k - 1).norm() - s[row]);
    row += k;
  }
  return v;
}

// The Lagrange dual objective -x'Px/2 - b'y - h'z + c of the solution's
// multipliers and the infinity norm of the dual residual Px + q + A'y + G'z.
// z is in the (self-dual) cone at an interior-point solution.
void DualBound(const vertiplan::conic::Problem& p,
               const vertiplan::conic::Solution& s, double* bound,
               double* residual) {
  const int n = p.num_variables();
  const Eigen::SparseMatrix<double> P =
      p.P.rows()
          ? Eigen::SparseMatrix<double>(p.P.selfadjointView<Eigen::Upper>())
          : Eigen::SparseMatrix<double>(n, n);
  const Eigen::VectorXd Px = P * s.x;
  *residual = (Px + p.q + p.A.transpose() * s.y + p.G.transpose() * s.z)
                  .cwiseAbs()
                  .maxCoeff();
  *bound =
      -0.5 * s.x.dot(Px) - p.b.dot(s.y) - p.h.dot(s.z) + p.objective_constant;
}

void BM_SubproblemConic(benchmark::State& state, Convexification conv) {
  FirstSubproblem f(conv);
  double obj = 0.0, viol = 0.0, dual = 0.0, dual_res = 0.0;
  int its = 0;
  for (auto _ : state) {
    vertiplan::conic::Solver s;
    s.Setup(f.sub->problem(), {});
    const auto st = s.Solve();
    if (!vertiplan::conic::IsSolved(st)) state.SkipWithError("conic failed");
    obj = s.info().objective;  // the QP's objective, as Ipopt reports it
    viol = MaxViolation(f.sub->problem(), s.solution().x);
    DualBound(f.sub->problem(), s.solution(), &dual, &dual_res);
    its = s.info().iterations;
  }
  state.counters["objective"] = obj;
  state.counters["max_violation"] = viol;
  // Recomputed here from x, y, z, not taken from the solver's Info: a lower
  // bound on every feasible point's objective when dual_residual ~ 0.
  state.counters["dual_bound"] = dual;
  state.counters["dual_residual"] = dual_res;
  state.counters["solver_iterations"] = its;
  state.counters["variables"] = f.sub->num_variables();
}

void BM_SubproblemIpopt(benchmark::State& state, Convexification conv) {
  FirstSubproblem f(conv);
  double obj = 0.0, viol = 0.0;
  int its = 0;
  for (auto _ : state) {
    const auto r = vertiplan::bench::SolveWithIpopt(f.sub->problem(), 1e-8);
    if (!r.solved) state.SkipWithError(("ipopt: " + r.status).c_str());
    obj = r.objective;
    viol = MaxViolation(f.sub->problem(), r.x);
    its = r.iterations;
  }
  state.counters["objective"] = obj;
  state.counters["max_violation"] = viol;
  state.counters["solver_iterations"] = its;
}

BENCHMARK_CAPTURE(BM_SubproblemConic, quadratic, Convexification::kQuadratic)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK_CAPTURE(BM_SubproblemIpopt, quadratic, Convexification::kQuadratic)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_SubproblemConic, relaxed, Convexification::kRelaxed)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK_CAPTURE(BM_SubproblemIpopt, relaxed, Convexification::kRelaxed)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
