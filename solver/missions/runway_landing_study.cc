#include "solver/missions/runway_landing_study.h"

#include <time.h>
#include <atomic>
#include <cmath>
#include <random>
#include <thread>

namespace vertiplan::missions {
namespace {

constexpr double kDeg = M_PI / 180.0;

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) +
         1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

std::string_view ToString(StudyOutcome o) {
  switch (o) {
    case StudyOutcome::kSuccess:
      return "success";
    case StudyOutcome::kFailDivergence:
      return "fail_divergence";
    case StudyOutcome::kFailMaxIterations:
      return "fail_max_iterations";
    case StudyOutcome::kInfeasible:
      return "infeasible";
  }
  return "unknown";
}

std::vector<StudyCase> MonteCarloCases(int per_origin, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto sym = [&](double a) { return a * (2.0 * u01(rng) - 1.0); };
  std::vector<StudyCase> out;
  for (char origin : {'A', 'B', 'C'}) {
    for (int i = 0; i < per_origin; ++i) {
      StudyCase c;
      c.index = static_cast<int>(out.size());
      c.origin = origin;
      PaperScenario(std::string(1, origin), &c.spec);
      c.spec.position_m +=
          Eigen::Vector3d(sym(5000.0), sym(5000.0), sym(500.0));
      c.spec.velocity_mps[0] += sym(10.0);
      c.spec.euler_rad +=
          Eigen::Vector3d(sym(15.0 * kDeg), sym(15.0 * kDeg), sym(90.0 * kDeg));
      // Uniform in the ball: direction uniform on the sphere, radius ~ r^3.
      Eigen::Vector3d d;
      do {
        d = Eigen::Vector3d(sym(1.0), sym(1.0), sym(1.0));
      } while (d.norm() > 1.0 || d.norm() < 1e-9);
      c.spec.wind_ned_mps = d.normalized() * 5.0 * std::cbrt(u01(rng));
      out.push_back(c);
    }
  }
  return out;
}

StudyRun RunAlgorithm2(const RunwayLandingSpec& base, double w_vc,
                       double w_tr) {
  StudyRun run;
  RunwayLandingSpec spec = base;
  spec.ptr.virtual_control_weight = w_vc;
  spec.ptr.trust_region_weight = w_tr;
  for (int a = 1; a <= 2; ++a) {
    run.attempts = a;
    const double c0 = ThreadCpuSeconds();
    const RunwayLandingResult r = SolveRunwayLanding(spec);
    run.cpu_s += ThreadCpuSeconds() - c0;
    run.time_s += r.total_time_s;
    if (r.runs == 0 && r.ptr.status == scp::Status::kInfeasible) {
      run.outcome = StudyOutcome::kInfeasible;  // no attempt can succeed
      return run;
    }
    if (r.ptr.status == scp::Status::kConverged) {
      run.outcome = StudyOutcome::kSuccess;
      run.cost = r.ptr.objective;
      run.iterations = r.total_iterations;
      run.certified = r.certificate.passed;
      return run;
    }
    if (r.ptr.status == scp::Status::kMaxIterations) {
      if (r.ptr.virtual_control >= spec.ptr.tolerance_virtual_control) {
        spec.ptr.virtual_control_weight *= 2.0;
      }
      if (r.ptr.trust_region >= spec.ptr.tolerance_trust_region) {
        spec.ptr.trust_region_weight *= 2.0;
      }
      run.outcome = StudyOutcome::kFailMaxIterations;
    } else {
      spec.ptr.trust_region_weight *= 2.0;
      run.outcome = StudyOutcome::kFailDivergence;
    }
  }
  return run;
}

std::vector<StudyRow> RunMonteCarlo(const std::vector<StudyCase>& cases,
                                    const std::vector<double>& gammas,
                                    int threads) {
  std::vector<StudyRow> rows;
  const int n = static_cast<int>(cases.size());
  threads = std::max(1, threads);
  for (double g : gammas) {
    std::vector<StudyRun> runs(n), retry(n);
    std::atomic<int> next{0};
    auto worker = [&] {
      for (int i = next++; i < n; i = next++) {
        RunwayLandingSpec s = cases[i].spec;
        s.ptr.extrapolation = g;
        runs[i] = RunAlgorithm2(s, 1e2, 1.0);
        if (runs[i].outcome != StudyOutcome::kSuccess &&
            runs[i].outcome != StudyOutcome::kInfeasible)
          retry[i] = RunAlgorithm2(s, 1e3, 10.0);
      }
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
    StudyRow row;
    row.gamma = g;
    row.cases = n;
    for (int i = 0; i < n; ++i) {
      const StudyRun& r = runs[i];
      if (r.outcome == StudyOutcome::kInfeasible) {
        ++row.infeasible;
      } else if (r.outcome == StudyOutcome::kSuccess) {
        ++row.success;
        row.first_attempt += r.attempts == 1 ? 1 : 0;
        row.certified += r.certified ? 1 : 0;
        if (!r.certified) row.uncertified.push_back(cases[i].index);
        row.mean_cost += r.cost;
        row.mean_iterations += r.iterations;
        row.mean_time_s += r.time_s;
        row.mean_cpu_s += r.cpu_s;
      } else {
        if (r.outcome == StudyOutcome::kFailDivergence) ++row.fail_divergence;
        if (r.outcome == StudyOutcome::kFailMaxIterations)
          ++row.fail_max_iterations;
        row.failed.push_back(cases[i].index);
        if (retry[i].outcome == StudyOutcome::kSuccess) {
          ++row.resolved_on_retry;
        } else {
          row.unresolved.push_back(cases[i].index);
        }
      }
    }
    if (row.success > 0) {
      row.mean_cost /= row.success;
      row.mean_iterations /= row.success;
      row.mean_time_s /= row.success;
      row.mean_cpu_s /= row.success;
    }
    rows.push_back(row);
  }
  return rows;
}

}  // namespace vertiplan::missions
