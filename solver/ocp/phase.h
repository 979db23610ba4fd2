#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "solver/ocp/boundary_condition.h"
#include "solver/ocp/duration.h"
#include "solver/ocp/dynamics_model.h"
#include "solver/ocp/path_constraint.h"
#include "solver/ocp/running_cost.h"

namespace vertiplan::ocp {

// One phase of a multi-phase optimal-control problem. Box bounds are convex
// path constraints enforced at every node (+-infinity: unbounded).
struct Phase {
  std::string name;
  std::shared_ptr<const DynamicsModel> model;
  Eigen::VectorXd parameters;  // size model->num_parameters()

  Duration duration;
  BoundaryCondition initial;
  BoundaryCondition final;

  Eigen::VectorXd state_lower, state_upper;
  Eigen::VectorXd control_lower, control_upper;
  std::vector<LinearPathConstraint> linear_constraints;
  std::vector<SocPathConstraint> soc_constraints;
  std::vector<std::shared_ptr<const NonconvexPathConstraint>>
      nonconvex_constraints;

  std::shared_ptr<const RunningCost> running_cost;  // may be null
  MayerCost mayer;

  // Characteristic magnitudes (positive) used only to scale the numerics:
  // a variable v is handled as v / scale. Empty: all ones.
  Eigen::VectorXd state_scale, control_scale;
  double duration_scale = 1.0;

  int num_states() const { return model ? model->num_states() : 0; }
  int num_controls() const { return model ? model->num_controls() : 0; }
};

}  // namespace vertiplan::ocp
