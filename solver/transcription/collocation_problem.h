#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "solver/transcription/collocation_functions.h"

namespace vertiplan::transcription {

// Bounds use +-infinity for "none". Equal lower and upper bounds fix a value.
struct CollocationPhase {
  std::string name;
  std::shared_ptr<const NodeFunctions> functions;  // required
  std::shared_ptr<const EndpointFunction> mayer;   // optional
  Eigen::VectorXd x_lower, x_upper;                // on the whole phase (nx)
  Eigen::VectorXd u_lower, u_upper;                // (nu)
  Eigen::VectorXd g_lower, g_upper;                // path constraints (ng)
  Eigen::VectorXd x0_lower, x0_upper;              // at the phase start (nx)
  Eigen::VectorXd xf_lower, xf_upper;              // at the phase end (nx)
  double duration_lower = 0.0;
  double duration_upper = 0.0;
  // Typical magnitudes used to scale the NLP; empty means "from the bounds".
  Eigen::VectorXd x_scale, u_scale, g_scale;

  int num_states() const { return functions ? functions->num_states() : 0; }
  int num_controls() const { return functions ? functions->num_controls() : 0; }
  int num_path() const { return functions ? functions->num_path() : 0; }
};

// x_from(tf)[i] == x_to(t0)[i] for each i in states.
struct StateLinkage {
  int from_phase = 0;
  int to_phase = 1;
  std::vector<int> states;
};

// lower <= sum_p coefficients[p] * duration_p <= upper.
struct DurationRow {
  std::vector<double> coefficients;  // one per phase
  double lower = 0.0;
  double upper = 0.0;
};

// Phases run one after another (phase p+1 starts when p ends).
struct CollocationProblem {
  std::vector<CollocationPhase> phases;
  std::vector<StateLinkage> linkages;
  std::vector<DurationRow> duration_rows;
  // Every consecutive pair linked on all states (the usual case).
  void LinkAllStates();

  // "" if consistent, else a message naming the bad field and the rule.
  std::string Validate() const;
};

}  // namespace vertiplan::transcription
