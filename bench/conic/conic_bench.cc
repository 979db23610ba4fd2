// Median solve times of our conic solver and of Ipopt (smooth NLP form) on
// the same problems in the same run, printed as a markdown table.
//
//   build/test/bench/conic/conic_bench [--reps N] [--ipopt-reps N]
//                                      [--no-ipopt] [--detail]
//                                      [--filter SUBSTRING]
//                                      [--refinement-fraction F]
//                                      [--kernels] [--bounds on|off|both]
//                                      [--soc-expansion-min-dim K]
//                                      [--static-reg EPS]
//                                      [--refinement-steps K]
//                                      [--step-fraction F] [--verbosity V]
//                                      [--condense on|off]
//
// --bounds both runs every case twice, with the bound rows eliminated from
// the KKT matrix (Settings::eliminate_bounds = true, the default) and
// without (rows marked "[no-elim]"), one after the other, so both are
// measured under the same load; --bounds on / off runs only one of them.
// --condense off: Settings::condense_socs = false (rows "[no-cond]"); with
// --bounds off as well, the full KKT matrix.
//
// Times are per-thread CPU time (the benchmark machine is shared, so wall
// time is noisier; both solvers are single-threaded). Ours: Solve() after one
// Setup() (the SCP usage: analysis once, then solves). Ipopt: OptimizeTNLP.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench/conic/ipopt_socp.h"
#include "bench/conic/kernel_timing.h"
#include "bench/conic/ocp_problems.h"
#include "solver/conic/cbf_reader.h"
#include "solver/conic/qpsoc_reader.h"
#include "solver/conic/solver.h"

namespace {

using namespace vertiplan::conic;

double CpuNow() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Case {
  std::string name;
  std::string group;
  Problem problem;
};

struct Options {
  int reps = 51;
  int ipopt_reps = 3;
  bool ipopt = true;
  bool detail = false;
  std::string filter;
  // Settings::refinement_inexact_fraction; negative: the default. 0 gives the
  // full-refinement baseline of the same build.
  double refinement_fraction = -1.0;
  // Per-call times of the KKT kernels instead of whole solves.
  bool kernels = false;
  // Settings::eliminate_bounds per run: {true} (the default), {false} or
  // {false, true}.
  std::vector<bool> bounds = {true};
  int expansion_min_dim = 3;  // Settings::soc_expansion_min_dim
  // Settings::static_regularization; negative: the default.
  double static_reg = -1.0;
  // Settings::refinement_steps; negative: the default.
  int refinement_steps = -1;
  int verbosity = 0;  // Settings::verbosity (2: one line per iteration)
  double step_fraction = -1.0;  // Settings::step_fraction; negative: default
  bool condense = true;         // Settings::condense_socs
  // --file: benchmark only these problems (.cbf / .cbf.gz, or QPSOC text).
  std::vector<std::string> files;
};

void Run(const Case& c, const Options& o, bool eliminate_bounds) {
  Solver solver;
  Settings settings;
  settings.eliminate_bounds = eliminate_bounds;
  settings.soc_expansion_min_dim = o.expansion_min_dim;
  if (o.static_reg >= 0.0) settings.static_regularization = o.static_reg;
  if (o.refinement_steps >= 0) settings.refinement_steps = o.refinement_steps;
  settings.verbosity = o.verbosity;
  if (o.step_fraction > 0.0) settings.step_fraction = o.step_fraction;
  settings.condense_socs = o.condense;
  const std::string name = c.name + (eliminate_bounds ? "" : " [no-elim]") +
                           (o.condense ? "" : " [no-cond]");
  if (o.refinement_fraction >= 0.0) {
    settings.refinement_inexact_fraction = o.refinement_fraction;
  }
  if (solver.Setup(c.problem, settings) != Status::kUnsolved) {
    std::printf("| %s | %s | setup failed: %s |\n", c.group.c_str(),
                name.c_str(), solver.info().message.c_str());
    return;
  }
  std::vector<double> t;
  for (int r = 0; r < o.reps; ++r) {
    const double t0 = CpuNow();
    solver.Solve();
    t.push_back(CpuNow() - t0);
  }
  const Info& in = solver.info();
  const double ours = Median(t);
  std::string ip_time = "-", ip_obj = "-", ratio = "-", ip_it = "-";
  if (o.ipopt) {
    std::vector<double> ti;
    bench::IpoptResult res;
    for (int r = 0; r < o.ipopt_reps; ++r) {
      const double t0 = CpuNow();
      res = bench::SolveWithIpopt(c.problem);
      ti.push_back(CpuNow() - t0);
    }
    const double ipt = Median(ti);
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.3f", ipt * 1e3);
    ip_time = buf;
    std::snprintf(buf, sizeof(buf), "%.10g%s", res.objective,
                  res.ok ? "" : " (!)");
    ip_obj = buf;
    std::snprintf(buf, sizeof(buf), "%d", res.iterations);
    ip_it = buf;
    std::snprintf(buf, sizeof(buf), "%.0fx", ipt / ours);
    ratio = buf;
  }
  std::printf(
      "| %s | %s | %d | %d | %s | %d | %.10g | %.3f | %s | %s | %s | %s |\n",
      c.group.c_str(), name.c_str(), c.problem.num_variables(), in.kkt_dim,
      std::string(ToString(in.status)).c_str(), in.iterations, in.objective,
      ours * 1e3, ip_it.c_str(), ip_obj.c_str(), ip_time.c_str(),
      ratio.c_str());
  if (o.detail) {
    int refinements = 0, regularised = 0;
    for (const IterationRecord& r : in.history) {
      refinements += r.refinement_steps;
      regularised += r.regularised_pivots;
    }
    std::printf(
        "    KKT nnz %ld, L nnz %ld; last solve: factorisations %.3f ms, "
        "linear solves %.3f ms, total %.3f ms; refinement steps (combined "
        "direction) %d, regularised pivots %d\n",
        in.kkt_nnz, in.factor_nnz, in.factor_time_s * 1e3,
        in.linear_solve_time_s * 1e3, in.solve_time_s * 1e3, refinements,
        regularised);
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--reps") && i + 1 < argc) {
      o.reps = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--ipopt-reps") && i + 1 < argc) {
      o.ipopt_reps = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--no-ipopt")) {
      o.ipopt = false;
    } else if (!std::strcmp(argv[i], "--detail")) {
      o.detail = true;
    } else if (!std::strcmp(argv[i], "--filter") && i + 1 < argc) {
      o.filter = argv[++i];
    } else if (!std::strcmp(argv[i], "--kernels")) {
      o.kernels = true;
    } else if (!std::strcmp(argv[i], "--refinement-fraction") && i + 1 < argc) {
      o.refinement_fraction = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--bounds") && i + 1 < argc) {
      const std::string v = argv[++i];
      if (v == "on") {
        o.bounds = {true};
      } else if (v == "off") {
        o.bounds = {false};
      } else if (v == "both") {
        o.bounds = {false, true};
      } else {
        std::fprintf(stderr, "--bounds takes on, off or both\n");
        return 2;
      }
    } else if (!std::strcmp(argv[i], "--refinement-steps") && i + 1 < argc) {
      o.refinement_steps = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--condense") && i + 1 < argc) {
      const std::string v = argv[++i];
      if (v != "on" && v != "off") {
        std::fprintf(stderr, "--condense takes on or off\n");
        return 2;
      }
      o.condense = v == "on";
    } else if (!std::strcmp(argv[i], "--step-fraction") && i + 1 < argc) {
      o.step_fraction = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--file") && i + 1 < argc) {
      o.files.push_back(argv[++i]);
    } else if (!std::strcmp(argv[i], "--verbosity") && i + 1 < argc) {
      o.verbosity = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--static-reg") && i + 1 < argc) {
      o.static_reg = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--soc-expansion-min-dim") &&
               i + 1 < argc) {
      o.expansion_min_dim = std::max(3, std::atoi(argv[++i]));
    } else {
      std::fprintf(stderr,
                   "usage: conic_bench [--reps N] [--ipopt-reps N] "
                   "[--no-ipopt] [--detail] [--filter SUBSTRING] "
                   "[--refinement-fraction F] [--kernels] "
                   "[--bounds on|off|both] [--soc-expansion-min-dim K] "
                   "[--static-reg EPS] [--refinement-steps K] "
                   "[--step-fraction F] [--verbosity V] [--condense on|off] "
                   "[--file PATH.cbf[.gz]|PATH.txt]...\n");
      return 2;
    }
  }
  std::vector<Case> cases;
  for (const std::string& path : o.files) {
    const bool cbf = path.find(".cbf") != std::string::npos;
    std::string err;
    Problem pr;
    if (cbf) {
      CbfFile cf;
      err = ReadCbfFile(path, &cf);
      pr = cf.problem;
    } else {
      ProblemFile pf;
      err = ReadQpsocFile(path, &pf);
      pr = pf.problem;
    }
    if (!err.empty()) {
      std::fprintf(stderr, "%s: %s\n", path.c_str(), err.c_str());
      return 1;
    }
    const size_t slash = path.find_last_of('/');
    cases.push_back({slash == std::string::npos ? path : path.substr(slash + 1),
                     "file", pr});
  }
  if (o.files.empty()) {
    for (int nodes : {50, 100, 150}) {
      for (auto [nx, nu] : {std::pair{4, 2}, {4, 3}, {6, 3}, {13, 4}}) {
        char name[64];
        std::snprintf(name, sizeof(name), "ocp N=%d nx=%d nu=%d", nodes, nx,
                      nu);
        cases.push_back(
            {name, "ocp-socp", bench::MakeOcpSocp({nodes, nx, nu, 1})});
      }
    }
    const std::string root =
        std::string(VERTIPLAN_TEST_DATA_DIR) + "/testsets/";
    for (const char* f :
         {"ocp_generated/pdg_N20.txt", "ocp_generated/pdg_N50.txt",
          "ocp_generated/pdg_N100.txt", "ocp_generated/oscmass_N50.txt",
          "ocp_generated/oscmass_N100.txt", "socp_unit/qoco_cvxpy_socp_1.txt",
          "socp_unit/qoco_cvxpy_socp_3ax0.txt", "cblib/sambal.qpsoc.txt",
          "maros_meszaros/qpsoc/HS118.txt", "maros_meszaros/qpsoc/CVXQP1_S.txt",
          "maros_meszaros/qpsoc/DUALC1.txt", "maros_meszaros/qpsoc/QAFIRO.txt",
          "maros_meszaros/qpsoc/QSC205.txt", "maros_meszaros/qpsoc/KSIP.txt"}) {
      ProblemFile pf;
      const std::string err = ReadQpsocFile(root + f, &pf);
      if (!err.empty()) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return 1;
      }
      cases.push_back({pf.name, "testset", pf.problem});
    }
    // SCP subproblems of the RCAM Monte Carlo (tests/data/conic/rcam): about
    // 1600 of their 4100 cone rows are trust-region and variable bounds.
    for (const char* f : {"sub_237_it6", "sub_10_it19", "sub_19_it42"}) {
      CbfFile cf;
      const std::string err = ReadCbfFile(
          std::string(VERTIPLAN_TEST_DATA_DIR) + "/conic/rcam/" + f + ".cbf.gz",
          &cf);
      if (!err.empty()) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return 1;
      }
      cases.push_back({std::string("rcam ") + f, "scp", cf.problem});
    }
    // Subproblems of the eVTOL SCP loop (tests/data/conic/scp), scenario 1.
    for (const char* f : {"s1_p5_it1", "s1_p5_it6", "s1_p5_it11"}) {
      ProblemFile pf;
      const std::string err = ReadQpsocFile(
          std::string(VERTIPLAN_TEST_DATA_DIR) + "/conic/scp/" + f + ".txt.gz",
          &pf);
      if (!err.empty()) {
        std::fprintf(stderr, "%s\n", err.c_str());
        return 1;
      }
      cases.push_back({std::string("evtol ") + f, "scp", pf.problem});
    }
  }  // built-in cases
  if (o.kernels) {
    std::printf(
        "| problem | KKT dim | L nnz | supernodes | factor [us] | solve, "
        "refined [us] (steps) | 2 fused solves, refined [us] | solve, no "
        "refinement [us] |\n|---|---|---|---|---|---|---|---|\n");
    for (const Case& c : cases) {
      if (!o.filter.empty() && c.name.find(o.filter) == std::string::npos) {
        continue;
      }
      for (bool eb : o.bounds) {
        const bench::KernelTimes k = bench::TimeKernels(
            c.problem, o.reps, eb, o.expansion_min_dim, o.condense);
        std::printf(
            "| %s%s%s | %d | %ld | %d | %.1f | %.1f (%.0f) | %.1f | %.1f |\n",
            c.name.c_str(), eb ? "" : " [no-elim]",
            o.condense ? "" : " [no-cond]", k.dim, k.factor_nnz, k.supernodes,
            k.factor_us, k.solve_us, k.refinements, k.solve2_us,
            k.solve_norefine_us);
      }
    }
    return 0;
  }
  std::printf(
      "| set | problem | n | KKT dim | status | it | objective | ours "
      "median [ms] | Ipopt it | Ipopt objective | Ipopt median [ms] | "
      "ratio |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Case& c : cases) {
    if (!o.filter.empty() && c.name.find(o.filter) == std::string::npos) {
      continue;
    }
    for (bool eb : o.bounds) Run(c, o, eb);
  }
  return 0;
}
