// `vertiplan conic FILE [--settings JSON]`: solves one QPSOC (.txt) or CBF
// (.cbf, .cbf.gz) file with the conic interior-point solver and prints one
// JSON object (status, objective, iterations, residuals, times).
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "service/app/commands.h"
#include "solver/conic/cbf_reader.h"
#include "solver/conic/qpsoc_reader.h"
#include "solver/conic/solver.h"

namespace vertiplan::app {

namespace {

using nlohmann::json;

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Applies a JSON object of Settings fields; returns "" or an error naming the
// unknown or mistyped key.
std::string ApplySettings(const std::string& text, conic::Settings* s) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    return std::string("--settings: invalid JSON: ") + e.what();
  }
  if (!j.is_object()) return "--settings: expected a JSON object";
  for (const auto& [key, value] : j.items()) {
    try {
      if (key == "max_iterations")
        s->max_iterations = value.get<int>();
      else if (key == "time_limit_s")
        s->time_limit_s = value.get<double>();
      else if (key == "tol_feas")
        s->tol_feas = value.get<double>();
      else if (key == "tol_gap_abs")
        s->tol_gap_abs = value.get<double>();
      else if (key == "tol_gap_rel")
        s->tol_gap_rel = value.get<double>();
      else if (key == "tol_infeas")
        s->tol_infeas = value.get<double>();
      else if (key == "reduced_tol_factor")
        s->reduced_tol_factor = value.get<double>();
      else if (key == "equilibrate")
        s->equilibrate = value.get<bool>();
      else if (key == "equilibrate_iterations")
        s->equilibrate_iterations = value.get<int>();
      else if (key == "static_regularization")
        s->static_regularization = value.get<double>();
      else if (key == "dynamic_regularization_eps")
        s->dynamic_regularization_eps = value.get<double>();
      else if (key == "dynamic_regularization_delta")
        s->dynamic_regularization_delta = value.get<double>();
      else if (key == "refinement_steps")
        s->refinement_steps = value.get<int>();
      else if (key == "refinement_abs_tol")
        s->refinement_abs_tol = value.get<double>();
      else if (key == "refinement_rel_tol")
        s->refinement_rel_tol = value.get<double>();
      else if (key == "refinement_inexact_fraction")
        s->refinement_inexact_fraction = value.get<double>();
      else if (key == "kkt_backend")
        s->kkt_backend = value.get<std::string>();
      else if (key == "verbosity")
        s->verbosity = value.get<int>();
      else if (key == "step_fraction")
        s->step_fraction = value.get<double>();
      else if (key == "min_step")
        s->min_step = value.get<double>();
      else if (key == "soc_expansion_min_dim")
        s->soc_expansion_min_dim = value.get<int>();
      else if (key == "eliminate_bounds")
        s->eliminate_bounds = value.get<bool>();
      else if (key == "condense_socs")
        s->condense_socs = value.get<bool>();
      else
        return "--settings: unknown field \"" + key + "\"";
    } catch (const json::exception&) {
      return "--settings: field \"" + key + "\" has the wrong type";
    }
  }
  return "";
}

json Number(double v) {
  // JSON has no infinities or NaN.
  return std::isfinite(v) ? json(v) : json(nullptr);
}

int RunConic(const std::string& file, const std::string& settings_json) {
  conic::Settings settings;
  json out;
  out["file"] = file;
  if (!settings_json.empty()) {
    const std::string err = ApplySettings(settings_json, &settings);
    if (!err.empty()) {
      out["status"] = "invalid_input";
      out["message"] = err;
      std::cout << out.dump() << "\n";
      return 2;
    }
  }
  conic::CbfFile pf;
  std::string err;
  if (EndsWith(file, ".cbf") || EndsWith(file, ".cbf.gz")) {
    err = conic::ReadCbfFile(file, &pf);
  } else {
    err = conic::ReadQpsocFile(file, &pf);
  }
  if (!err.empty()) {
    out["status"] = "invalid_input";
    out["message"] = err;
    std::cout << out.dump() << "\n";
    return 2;
  }
  conic::Solver solver;
  solver.Setup(pf.problem, settings);
  if (solver.info().status != conic::Status::kInvalidInput) solver.Solve();
  const conic::Info& in = solver.info();
  const double sign = pf.maximize ? -1.0 : 1.0;
  out["name"] = pf.name;
  out["status"] = std::string(conic::ToString(in.status));
  out["message"] = in.message;
  out["objective"] = Number(sign * in.objective);
  out["dual_objective"] = Number(sign * in.dual_objective);
  if (pf.reference_objective)
    out["reference_objective"] = *pf.reference_objective;
  out["iterations"] = in.iterations;
  out["primal_residual"] = Number(in.primal_residual);
  out["dual_residual"] = Number(in.dual_residual);
  out["gap"] = Number(in.gap);
  out["setup_time_s"] = in.setup_time_s;
  out["solve_time_s"] = in.solve_time_s;
  out["kkt_dim"] = in.kkt_dim;
  out["kkt_nnz"] = in.kkt_nnz;
  out["factor_nnz"] = in.factor_nnz;
  out["kkt_eliminated_rows"] = in.kkt_eliminated_rows;
  out["kkt_backend"] = in.kkt_backend;
  std::cout << out.dump() << "\n";
  if (in.status == conic::Status::kInvalidInput) return 2;
  return conic::IsSolved(in.status) || conic::IsInfeasible(in.status) ? 0 : 1;
}

}  // namespace

void RegisterConicCommand(CLI::App& app, CommandRegistry& registry) {
  auto* sub = app.add_subcommand(
      "conic",
      "solve one QPSOC (.txt) or CBF (.cbf, .cbf.gz) file with the conic "
      "interior-point solver; prints one JSON object");
  auto file = std::make_shared<std::string>();
  auto settings = std::make_shared<std::string>();
  sub->add_option("FILE", *file, "problem file")->required();
  sub->add_option("--settings", *settings,
                  "JSON object of solver settings, e.g. "
                  "'{\"tol_feas\": 1e-6, \"kkt_backend\": \"eigen\"}'");
  registry.Add(sub, [file, settings] { return RunConic(*file, *settings); });
}

}  // namespace vertiplan::app
