// `vertiplan study ...`: the cruise/descent paper's studies (trust-region
// size, Monte Carlo robustness, stopping tolerance) over the SCP engine.
// Tables go to stdout as Markdown; --json FILE also writes the raw rows.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "service/app/commands.h"
#include "service/app/study_rcam.h"
#include "solver/missions/cruise_descent_solve.h"

namespace vertiplan::app {
namespace {

using missions::CruiseDescentOutcome;
using missions::CruiseDescentSolveOptions;
using missions::CruiseDescentSpec;
using nlohmann::json;

struct Common {
  int scenario = 1;
  std::string mode = "both";  // paper | robust | both
  std::string convexification = "quadratic";
  std::string json_path;
  int max_iterations = 50;
};

struct Sweep {
  Common c;
  std::vector<double> values;
};

struct MonteCarlo {
  Common c;
  int runs = 300;
  std::vector<double> spreads{0.05, 0.10};
  unsigned seed = 1;
  int threads = 0;  // 0: all cores
};

CruiseDescentSpec BaseSpec(const Common& c) {
  CruiseDescentSpec s = c.scenario == 2 ? CruiseDescentSpec::Scenario2()
                                        : CruiseDescentSpec::Scenario1();
  s.convexification = c.convexification == "relaxed"
                          ? missions::Convexification::kRelaxed
                          : missions::Convexification::kQuadratic;
  return s;
}

std::vector<scp::Mode> Modes(const Common& c) {
  if (c.mode == "paper") return {scp::Mode::kPaper};
  if (c.mode == "robust") return {scp::Mode::kRobust};
  return {scp::Mode::kPaper, scp::Mode::kRobust};
}

// Success: converged (and, for the table, certified separately).
json Row(const CruiseDescentOutcome& o, double seconds) {
  return {{"status", std::string(scp::ToString(o.scp.status))},
          {"converged", o.scp.status == scp::Status::kConverged},
          {"certified", o.certified},
          {"iterations", o.scp.iterations},
          {"objective", std::isfinite(o.scp.cost) ? json(o.scp.cost) : json()},
          {"time_s", seconds}};
}

CruiseDescentOutcome Timed(const CruiseDescentSpec& s,
                           const CruiseDescentSolveOptions& o, double* secs) {
  const auto t0 = std::chrono::steady_clock::now();
  CruiseDescentOutcome out = missions::SolveCruiseDescent(s, o);
  *secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
              .count();
  return out;
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  const double f = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

void WriteJson(const std::string& path, const json& j) {
  if (path.empty()) return;
  std::ofstream f(path);
  f << j.dump(2) << "\n";
}

// Table 4: trust region size (as a multiple of the paper's baseline delta).
int RunTrustRegion(const Sweep& a) {
  json rows = json::array();
  std::cout << "## Trust-region sweep, scenario " << a.c.scenario << ", "
            << a.c.convexification << " convexification\n\n"
            << "| size (x baseline) | mode | status | iterations | certified "
               "| objective J |\n|---|---|---|---|---|---|\n";
  for (scp::Mode m : Modes(a.c)) {
    for (double f : a.values) {
      CruiseDescentSolveOptions o;
      o.mode = m;
      o.max_iterations = a.c.max_iterations;
      o.radius_factor = f;
      double secs = 0.0;
      const auto out = Timed(BaseSpec(a.c), o, &secs);
      json r = Row(out, secs);
      r["factor"] = f;
      r["mode"] = std::string(scp::ToString(m));
      rows.push_back(r);
      std::cout << "| " << f << " | " << scp::ToString(m) << " | "
                << scp::ToString(out.scp.status) << " | " << out.scp.iterations
                << " | " << (out.certified ? "yes" : "no") << " | "
                << out.scp.cost << " |\n";
    }
  }
  WriteJson(a.c.json_path, rows);
  return 0;
}

// Tables 6/8: time against the stopping tolerance, median of `repeats`.
int RunTolerance(const Sweep& a, int repeats) {
  json rows = json::array();
  std::cout << "## Tolerance sweep, scenario " << a.c.scenario << ", "
            << a.c.convexification
            << " convexification (every component of epsilon set to the "
               "tolerance; time: median of "
            << repeats << " runs, and as a ratio to the robust default)\n\n"
            << "| tolerance | mode | status | iterations | certified | "
               "median time s | time / default |\n"
            << "|---|---|---|---|---|---|---|\n";
  // Baseline in the same run: the robust default with the paper's epsilon.
  std::vector<double> base_t;
  for (int r = 0; r < repeats; ++r) {
    double s = 0.0;
    Timed(BaseSpec(a.c), {}, &s);
    base_t.push_back(s);
  }
  const double base = Quantile(base_t, 0.5);
  for (scp::Mode m : Modes(a.c)) {
    for (double tol : a.values) {
      CruiseDescentSolveOptions o;
      o.mode = m;
      o.max_iterations = a.c.max_iterations;
      o.tolerance = tol;
      std::vector<double> ts;
      CruiseDescentOutcome out;
      for (int r = 0; r < repeats; ++r) {
        double s = 0.0;
        out = Timed(BaseSpec(a.c), o, &s);
        ts.push_back(s);
      }
      const double med = Quantile(ts, 0.5);
      json row = Row(out, med);
      row["tolerance"] = tol;
      row["mode"] = std::string(scp::ToString(m));
      row["ratio_to_default"] = med / base;
      rows.push_back(row);
      std::cout << "| " << tol << " | " << scp::ToString(m) << " | "
                << scp::ToString(out.scp.status) << " | " << out.scp.iterations
                << " | " << (out.certified ? "yes" : "no") << " | " << med
                << " | " << med / base << " |\n";
    }
  }
  std::cout << "\nbaseline (robust default) median time: " << base << " s\n";
  WriteJson(a.c.json_path, {{"baseline_time_s", base}, {"rows", rows}});
  return 0;
}

// Table 10: initial altitude, initial speed and mass each scaled by a
// factor drawn uniformly in [1 - spread, 1 + spread] (seeded). The cruise
// stays level: the top of descent takes the perturbed altitude and z_max is
// raised to it when needed.
int RunMonteCarlo(const MonteCarlo& a) {
  json all = json::array();
  const int threads =
      a.threads > 0
          ? a.threads
          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::cout << "## Monte Carlo, scenario " << a.c.scenario << ", "
            << a.c.convexification << " convexification, " << a.runs
            << " runs per spread, seed " << a.seed << ", " << threads
            << " threads\n\n"
            << "| spread | mode | converged | certified | infeasible | other "
               "| iterations min/median/p90/max (converged) | time s "
               "median/p90/max (converged) |\n"
            << "|---|---|---|---|---|---|---|---|\n";
  for (double spread : a.spreads) {
    for (scp::Mode m : Modes(a.c)) {
      // Draws first (the same sequence whatever the thread count).
      std::mt19937 rng(a.seed);
      std::uniform_real_distribution<double> U(1.0 - spread, 1.0 + spread);
      std::vector<std::array<double, 3>> f(a.runs);
      for (auto& x : f) x = {U(rng), U(rng), U(rng)};
      std::vector<CruiseDescentOutcome> outs(a.runs);
      std::vector<double> secs(a.runs, 0.0);
      std::atomic<int> next{0};
      auto work = [&] {
        for (int k = next++; k < a.runs; k = next++) {
          CruiseDescentSpec s = BaseSpec(a.c);
          s.initial_state[1] *= f[k][0];
          s.tod_z_m = s.initial_state[1];
          s.z_max_m = std::max(s.z_max_m, s.initial_state[1]);
          s.initial_state[2] *= f[k][1];
          s.vehicle.mass_kg *= f[k][2];
          CruiseDescentSolveOptions o;
          o.mode = m;
          o.max_iterations = a.c.max_iterations;
          outs[k] = Timed(s, o, &secs[k]);
          outs[k].scp.history.clear();  // keep memory flat over many runs
        }
      };
      std::vector<std::thread> pool;
      for (int t = 1; t < threads; ++t) pool.emplace_back(work);
      work();
      for (auto& t : pool) t.join();
      int conv = 0, cert = 0, infeasible = 0, other = 0;
      std::vector<double> its, ts;
      json rows = json::array();
      for (int k = 0; k < a.runs; ++k) {
        const CruiseDescentOutcome& out = outs[k];
        const bool c = out.scp.status == scp::Status::kConverged;
        conv += c;
        cert += c && out.certified;
        if (c) {
          its.push_back(out.scp.iterations);
          ts.push_back(secs[k]);
        } else if (scp::IsInfeasible(out.scp.status)) {
          ++infeasible;
        } else {
          ++other;
        }
        json r = Row(out, secs[k]);
        r["altitude_factor"] = f[k][0];
        r["speed_factor"] = f[k][1];
        r["mass_factor"] = f[k][2];
        r["max_defect"] = out.scp.max_defect;
        rows.push_back(r);
      }
      std::ostringstream line;
      line << "| +-" << spread * 100 << "% | " << scp::ToString(m) << " | "
           << conv << "/" << a.runs << " | " << cert << "/" << a.runs << " | "
           << infeasible << " | " << other << " | ";
      if (its.empty()) {
        line << "- | - |";
      } else {
        line << *std::min_element(its.begin(), its.end()) << "/"
             << Quantile(its, 0.5) << "/" << Quantile(its, 0.9) << "/"
             << *std::max_element(its.begin(), its.end()) << " | "
             << Quantile(ts, 0.5) << "/" << Quantile(ts, 0.9) << "/"
             << *std::max_element(ts.begin(), ts.end()) << " |";
      }
      std::cout << line.str() << "\n" << std::flush;
      all.push_back({{"spread", spread},
                     {"mode", std::string(scp::ToString(m))},
                     {"runs", rows}});
    }
  }
  WriteJson(a.c.json_path, all);
  return 0;
}

void AddCommon(CLI::App* s, Common* c) {
  s->add_option("--scenario", c->scenario, "1 or 2")
      ->check(CLI::IsMember({1, 2}));
  s->add_option("--mode", c->mode, "paper, robust or both")
      ->check(CLI::IsMember({"paper", "robust", "both"}));
  s->add_option("--convexification", c->convexification,
                "quadratic (Problem 5) or relaxed (Problem 4)")
      ->check(CLI::IsMember({"quadratic", "relaxed"}));
  s->add_option("--json", c->json_path, "also write the rows as JSON");
  s->add_option("--max-iterations", c->max_iterations, "SCP iteration limit")
      ->check(CLI::Range(1, 10000));
}

}  // namespace

void RegisterStudyCommand(CLI::App& app, CommandRegistry& registry) {
  auto* sub = app.add_subcommand(
      "study",
      "studies: cruise/descent SCP trust-region, monte-carlo, "
      "tolerance; RCAM rcam-monte-carlo (Markdown tables on stdout)");
  sub->require_subcommand(1);

  auto* tr =
      sub->add_subcommand("trust-region", "Table 4: trust-region size sweep");
  auto* tra = new Sweep{};
  tra->values = {0.03, 0.05, 0.07, 0.1, 0.2, 0.4, 0.6, 0.8, 1.0, 1.5, 2.0};
  AddCommon(tr, &tra->c);
  tr->add_option("--factors", tra->values, "multiples of the baseline delta");
  registry.Add(tr, [tra] { return RunTrustRegion(*tra); });

  auto* mc =
      sub->add_subcommand("monte-carlo", "Table 10: seeded perturbation runs");
  auto* mca = new MonteCarlo{};
  AddCommon(mc, &mca->c);
  mc->add_option("--runs", mca->runs, "runs per spread")
      ->check(CLI::Range(1, 100000));
  mc->add_option("--spreads", mca->spreads, "relative spreads, e.g. 0.05 0.1");
  mc->add_option("--seed", mca->seed, "random seed");
  mc->add_option("--threads", mca->threads, "worker threads (0: all cores)")
      ->check(CLI::Range(0, 1024));
  registry.Add(mc, [mca] { return RunMonteCarlo(*mca); });

  auto* tol =
      sub->add_subcommand("tolerance", "Tables 6/8: time against tolerance");
  auto* tola = new Sweep{};
  tola->values = {1.0, 0.1, 0.01, 0.001};
  auto* repeats = new int(3);
  AddCommon(tol, &tola->c);
  tol->add_option("--tolerances", tola->values, "stopping tolerances");
  tol->add_option("--repeats", *repeats, "timing repeats (median)")
      ->check(CLI::Range(1, 1000));
  registry.Add(tol, [tola, repeats] { return RunTolerance(*tola, *repeats); });

  auto* rc = sub->add_subcommand(
      "rcam-monte-carlo",
      "landing paper, Algorithm 2 / Table 4: RCAM runway-landing Monte Carlo "
      "over the extrapolation factor");
  struct Rcam {
    int samples = 100;
    unsigned long long seed = 1;
    std::vector<double> gammas{1.0, 1.2, 1.4, 1.6};
    int threads = 0;
    std::string rules = "paper_then_robust";
  };
  auto* rca = new Rcam{};
  rc->add_option("--samples", rca->samples, "samples around each of A, B, C")
      ->check(CLI::Range(1, 100000));
  rc->add_option("--seed", rca->seed, "random seed");
  rc->add_option("--gammas", rca->gammas, "extrapolation factors");
  rc->add_option("--threads", rca->threads, "worker threads (0: all cores)")
      ->check(CLI::Range(0, 1024));
  rc->add_option("--rules", rca->rules,
                 "xPTR rules: paper_then_robust (default), robust, paper")
      ->check(CLI::IsMember({"paper_then_robust", "robust", "paper"}));
  registry.Add(rc, [rca] {
    return RunRcamMonteCarlo(rca->samples, rca->seed, rca->gammas, rca->threads,
                             rca->rules);
  });
}

}  // namespace vertiplan::app
