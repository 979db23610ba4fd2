#pragma once

#include <Eigen/Dense>

#include "solver/transcription/collocation_scheme.h"

namespace vertiplan::transcription {

// Hermite-Simpson, separated form: mesh points k, k+1 and a midpoint m, each
// with its own state and control variables:
//   x_{k+1} - x_k - h/6 (f_k + 4 f_m + f_{k+1}) = 0            (Simpson)
//   x_m - (x_k + x_{k+1})/2 - h/8 (f_k - f_{k+1}) = 0          (Hermite)
// States interpolate as the cubic Hermite spline, controls as the quadratic
// through u_k, u_m, u_{k+1}.
SchemeStencil HermiteSimpsonStencil();

void InterpolateHermiteSimpson(double h, double s, const Eigen::MatrixXd& x,
                               const Eigen::MatrixXd& f,
                               const Eigen::MatrixXd& u,
                               Eigen::Ref<Eigen::VectorXd> x_out,
                               Eigen::Ref<Eigen::VectorXd> u_out);

}  // namespace vertiplan::transcription
