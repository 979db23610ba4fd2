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

// Phases run one after another. If link_states, x_p(tf) = x_{p+1}(t0) for every
// consecutive pair (time continuity is implicit: phase p+1 starts when p ends).
struct CollocationProblem {
  std::vector<CollocationPhase> phases;
  bool link_states = true;
  // Bounds on the sum of the phase durations (e.g. equal: required arrival
  // time).
  double total_duration_lower = -std::numeric_limits<double>::infinity();
  double total_duration_upper = std::numeric_limits<double>::infinity();
  // Typical magnitude of the objective (scales the NLP); <= 0 means automatic.
  double objective_scale = 0.0;

  // "" if consistent, else a message naming the bad field and the rule.
  std::string Validate() const;
};

}  // namespace vertiplan::transcription
