#pragma once

#include <Eigen/Dense>

#include "solver/conic/cone_set.h"
#include "solver/conic/problem.h"

namespace vertiplan::conic {

// Diagonal scaling of the problem data: x = D x~, s~ = E s, z = E z~ / c,
// P~ = c D P D, q~ = c D q, Ahat~ = E Ahat D, bhat~ = E bhat.
struct Scaling {
  Eigen::VectorXd d;  // variables (n)
  Eigen::VectorXd e;  // constraint rows (p + m)
  double c = 1.0;     // cost
};

// Modified Ruiz equilibration of [P Ahat'; Ahat 0] (P given as its upper
// triangle): `iterations` passes of inverse square roots of the column
// infinity norms, cumulative factors clipped to [min_scale, max_scale], one
// factor per second-order cone (the mean of its rows), then a cost factor.
// Computes the scaling only; ApplyScaling() writes the scaled data.
Scaling ComputeRuiz(const SparseMatrix& P_upper, const SparseMatrix& Ahat,
                    const Eigen::VectorXd& q, int p, const ConeSet& cones,
                    int iterations, double min_scale = 1e-4,
                    double max_scale = 1e4);

// Identity scaling of the right sizes.
Scaling IdentityScaling(int n, int rows);

// Writes scaled values into P_out / Ahat_out, which must have the patterns of
// the inputs (values only are touched: no allocation).
void ScaleMatrices(const Scaling& sc, const SparseMatrix& P_upper,
                   const SparseMatrix& Ahat, SparseMatrix* P_out,
                   SparseMatrix* Ahat_out);

}  // namespace vertiplan::conic
