#pragma once

#include <cstdint>

#include "solver/conic/problem.h"

namespace vertiplan::conic::bench {

// OCP-shaped SOCP of the kind the SCP engine sends: `nodes` stages with
// states x_k (nx) and controls u_k (nu, k < nodes - 1), banded linear
// dynamics x_{k+1} = A x_k + B u_k + c (A = I + dt * tridiagonal), fixed
// initial state, quadratic tracking cost, a control-magnitude SOC
// ||u_k|| <= u_max at every stage (one cone of dimension nu + 1 per node) and
// bounds |x_{k,i}| <= x_max on the first half of the states. Variables are
// ordered stage-wise (x_0, u_0, x_1, u_1, ...). Feasible by construction
// (u = 0 keeps every constraint satisfied only if the bounds allow it, so
// x_max is chosen from the uncontrolled trajectory).
struct OcpSpec {
  int nodes = 100;
  int nx = 4;
  int nu = 3;
  uint32_t seed = 1;
};

Problem MakeOcpSocp(const OcpSpec& spec);

}  // namespace vertiplan::conic::bench
