#pragma once

#include <string>
#include <vector>

#include "solver/ocp/duration_constraint.h"
#include "solver/ocp/linkage.h"
#include "solver/ocp/phase.h"

namespace vertiplan::ocp {

// The problem, not the method: consecutive phases, linkages between them and
// global duration constraints. Cost = sum over phases of the integral of the
// running cost plus the Mayer terms.
struct MultiPhaseProblem {
  std::string name;
  double initial_time = 0.0;
  std::vector<Phase> phases;
  std::vector<Linkage> linkages;
  std::vector<DurationConstraint> duration_constraints;

  int num_phases() const { return static_cast<int>(phases.size()); }
  // Empty when consistent; otherwise names the first bad field and the rule.
  std::string Validate() const;
};

}  // namespace vertiplan::ocp
