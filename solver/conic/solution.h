#pragma once

#include <Eigen/Dense>

namespace vertiplan::conic {

// Primal x, s; duals y (equalities) and z (cone). When primal infeasible,
// (y, z) is the certificate: A'y + G'z = 0, h'z + b'y < 0, z in K.
// When dual infeasible, x is the ray: Px = 0, Ax = 0, Gx in -K, q'x < 0.
struct Solution {
  Eigen::VectorXd x, y, z, s;
};

}  // namespace vertiplan::conic
