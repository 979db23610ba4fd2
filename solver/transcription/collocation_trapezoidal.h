#pragma once

#include <Eigen/Dense>

#include "solver/transcription/collocation_scheme.h"

namespace vertiplan::transcription {

// Trapezoidal collocation: x1 - x0 - h/2 (f0 + f1) = 0, controls linear,
// states the quadratic whose slope is the linear interpolant of f.
SchemeStencil TrapezoidalStencil();

void InterpolateTrapezoidal(double h, double s, const Eigen::MatrixXd& x,
                            const Eigen::MatrixXd& f, const Eigen::MatrixXd& u,
                            Eigen::Ref<Eigen::VectorXd> x_out,
                            Eigen::Ref<Eigen::VectorXd> u_out);

}  // namespace vertiplan::transcription
