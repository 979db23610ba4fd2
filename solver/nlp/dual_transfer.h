#pragma once

#include <Eigen/Dense>

#include "solver/transcription/collocation.h"

namespace vertiplan::nlp {

// Multipliers of a solved collocation NLP carried over to the same problem on
// another mesh (a refinement pass), so that Ipopt can be warm-started there.
// Each multiplier is treated as a sample of a continuous density:
// - continuity defect rows (x_end - x_start - h ...: the costate) keep their
//   value, interpolated between interval middles;
// - other defect rows (Hermite-Simpson's midpoint rows), path rows and bound
//   multipliers of the grid variables scale with the interval width or the
//   point's quadrature weight: value / weight is interpolated in tau and
//   multiplied by the new weight;
// - bound multipliers of a phase's first and last point (they carry the
//   boundary conditions' multipliers), the durations', linkage and duration
//   rows are copied.
// Where the new mesh keeps an old interval and its neighbours, the values are
// the old ones exactly. Both objects must be set up on the same problem and
// scheme; sizes are checked (false and nothing written on a mismatch).
bool TransferDuals(const transcription::Collocation& from,
                   const Eigen::VectorXd& lambda,
                   const Eigen::VectorXd& z_lower,
                   const Eigen::VectorXd& z_upper,
                   const transcription::Collocation& to,
                   Eigen::VectorXd& lambda_out, Eigen::VectorXd& z_lower_out,
                   Eigen::VectorXd& z_upper_out);

}  // namespace vertiplan::nlp
