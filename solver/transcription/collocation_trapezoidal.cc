#include "solver/transcription/collocation_trapezoidal.h"

namespace vertiplan::transcription {

SchemeStencil TrapezoidalStencil() {
  SchemeStencil s;
  s.points_per_interval = 1;
  s.point_position = {0.0, 1.0};
  s.blocks = {DefectBlock{{{0, -1.0}, {1, 1.0}}, {{0, -0.5}, {1, -0.5}}}};
  s.quadrature = {{0, 0.5}, {1, 0.5}};
  s.order = 2;
  return s;
}

void InterpolateTrapezoidal(double h, double s, const Eigen::MatrixXd& x,
                            const Eigen::MatrixXd& f, const Eigen::MatrixXd& u,
                            Eigen::Ref<Eigen::VectorXd> x_out,
                            Eigen::Ref<Eigen::VectorXd> u_out) {
  x_out = x.col(0) + h * s * f.col(0) + 0.5 * h * s * s * (f.col(1) - f.col(0));
  if (u.rows() > 0) u_out = (1.0 - s) * u.col(0) + s * u.col(1);
}

}  // namespace vertiplan::transcription
