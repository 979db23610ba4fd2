#pragma once

#include <Eigen/Dense>
#include <unsupported/Eigen/AutoDiff>

namespace vertiplan::ocp {

// Forward-mode scalars. Models write their equations once, as templates on the
// scalar, and instantiate them for these: Ad1 gives exact first derivatives,
// Ad2 (Ad1 nested) exact second derivatives for the NLP Hessian.
using Ad1 = Eigen::AutoDiffScalar<Eigen::VectorXd>;
using Ad1Vector = Eigen::Matrix<Ad1, Eigen::Dynamic, 1>;
using Ad2 = Eigen::AutoDiffScalar<Ad1Vector>;
using Ad2Vector = Eigen::Matrix<Ad2, Eigen::Dynamic, 1>;

}  // namespace vertiplan::ocp
