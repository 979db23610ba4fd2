#pragma once

#include <string>

#include "solver/conic/cone_set.h"
#include "solver/conic/problem.h"
#include "solver/conic/solution.h"

namespace vertiplan::conic::testing {

// Distance of x from the cone K (0 when inside): the largest violation of an
// orthant entry or of t - ||u|| over the SOC blocks.
double ConeViolation(const Cones& cones, const Eigen::VectorXd& x);

// Independent KKT check of a claimed optimum on the original data.
struct OptimalityReport {
  double primal_eq = 0, primal_cone = 0, dual = 0;  // relative inf-norms
  double s_violation = 0, z_violation = 0;
  double complementarity = 0;  // |s'z| / max(1, |objective|)
  double objective = 0;        // 1/2 x'Px + q'x + r
};
OptimalityReport CheckOptimality(const Problem& pr, const Solution& sol);

// The solver's own stopping measures (docs/conic.md), recomputed on the
// original data from the returned solution: normwise relative residuals
//   pres = max(||Ax - b||, ||Gx + s - h||) / max(1, max(||b||, ||h||) + ||x||
//          + ||s||)
//   dres = ||Px + q + A'y + G'z|| / max(1, ||q|| + ||x|| + ||(y, z)||)
// and gap_rel = max(|p - d|, |s'z|) / max(1, min(|p|, |d|)) with p, d the
// primal and dual objectives (inf-norms). What Status::kSolved promises is
// each below the tolerances, and kAlmostSolved the same times
// Settings::reduced_tol_factor.
struct StoppingMeasures {
  double pres = 0, dres = 0, gap_rel = 0;
};
StoppingMeasures RecomputeStoppingMeasures(const Problem& pr,
                                           const Solution& sol);

// Farkas certificate (y, z): A'y + G'z = 0, z in K, b'y + h'z < 0.
// Returns "" when ||A'y + G'z||_inf / max(1, ||(y, z)||_inf) <= tol |b'y +
// h'z|.
std::string CheckPrimalCertificate(const Problem& pr, const Solution& sol,
                                   double tol);
// Ray x: Px = 0, Ax = 0, Gx in -K, q'x < 0 (all to tol |q'x| after
// normalising ||x||_inf = 1).
std::string CheckDualCertificate(const Problem& pr, const Solution& sol,
                                 double tol);

// Objective 1/2 x'Px + q'x + r using the upper triangle of P only.
double Objective(const Problem& pr, const Eigen::VectorXd& x);
// Full symmetric P from the stored upper triangle.
SparseMatrix SymmetricP(const Problem& pr);
// -W'W of the current scaling of `cs`, from the dense action of W (the
// independent form of the KKT matrix's cone block).
Eigen::MatrixXd DenseMinusWtW(const ConeSet& cs);

}  // namespace vertiplan::conic::testing
