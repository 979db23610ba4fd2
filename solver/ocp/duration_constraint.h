#pragma once

#include <string>
#include <vector>

namespace vertiplan::ocp {

// A global constraint spanning phases: lower <= sum_p c_p * duration_p <=
// upper. Total time == required time of arrival is c = 1, lower = upper = RTA.
struct DurationConstraint {
  std::string name;
  std::vector<double> coefficients;  // one per phase
  double lower = 0.0;
  double upper = 0.0;
};

}  // namespace vertiplan::ocp
