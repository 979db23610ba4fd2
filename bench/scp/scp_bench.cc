// End-to-end cruise/descent solves (build, SCP, verification) for both
// scenarios and both convexifications, with time by stage as counters, and
// the paper-mode loop (fixed iteration count) as the in-run baseline.
//   ./build/test/bench/scp/scp_bench --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "solver/missions/cruise_descent_solve.h"

namespace {

using vertiplan::missions::Convexification;
using vertiplan::missions::CruiseDescentSolveOptions;
using vertiplan::missions::CruiseDescentSpec;
using vertiplan::missions::SolveCruiseDescent;

void Run(benchmark::State& state, int scenario, Convexification conv,
         vertiplan::scp::Mode mode) {
  CruiseDescentSpec spec = scenario == 1 ? CruiseDescentSpec::Scenario1()
                                         : CruiseDescentSpec::Scenario2();
  spec.convexification = conv;
  CruiseDescentSolveOptions opt;
  opt.mode = mode;
  if (mode == vertiplan::scp::Mode::kPaper) opt.max_iterations = 30;
  double assemble = 0, setup = 0, solve = 0, eval = 0, scp_total = 0;
  int iterations = 0;
  bool ok = true;
  for (auto _ : state) {
    const auto out = SolveCruiseDescent(spec, opt);
    const auto& t = out.scp.timings;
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
void BM_Scenario1QuadraticPaper30(benchmark::State& s) {
  Run(s, 1, Convexification::kQuadratic, vertiplan::scp::Mode::kPaper);
}

BENCHMARK(BM_Scenario1Quadratic)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Scenario1Relaxed)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Scenario2Quadratic)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Scenario2Relaxed)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Scenario1QuadraticPaper30)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
