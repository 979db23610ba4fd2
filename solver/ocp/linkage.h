#pragma once

#include <vector>

namespace vertiplan::ocp {

// State continuity between phases: x_to(t0)[i] == x_from(tf)[i] for i in
// states (eq. 14 of the cruise/descent paper). Time continuity (eq. 15) is
// structural: phases are consecutive, phase p+1 starts when phase p ends.
struct Linkage {
  int from_phase = 0;
  int to_phase = 1;
  std::vector<int> states;  // empty: none
};

}  // namespace vertiplan::ocp
