#include "solver/transcription/hermite_simpson.h"

namespace vertiplan::transcription {

SchemeStencil HermiteSimpsonStencil() {
  SchemeStencil s;
  s.points_per_interval = 2;
  s.point_position = {0.0, 0.5, 1.0};
  s.blocks = {
      DefectBlock{{{0, -1.0}, {2, 1.0}},
                  {{0, -1.0 / 6.0}, {1, -4.0 / 6.0}, {2, -1.0 / 6.0}}},
      DefectBlock{{{0, -0.5}, {1, 1.0}, {2, -0.5}},
                  {{0, -1.0 / 8.0}, {2, 1.0 / 8.0}}},
  };
  s.quadrature = {{0, 1.0 / 6.0}, {1, 4.0 / 6.0}, {2, 1.0 / 6.0}};
  s.order = 4;
  return s;
}

void InterpolateHermiteSimpson(double h, double s, const Eigen::MatrixXd& x,
                               const Eigen::MatrixXd& f,
                               const Eigen::MatrixXd& u,
                               Eigen::Ref<Eigen::VectorXd> x_out,
                               Eigen::Ref<Eigen::VectorXd> u_out) {
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
  const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  x_out =
      h00 * x.col(0) + h10 * h * f.col(0) + h01 * x.col(2) + h11 * h * f.col(2);
  if (u.rows() > 0) {
    const double l0 = 2 * (s - 0.5) * (s - 1.0), l1 = -4 * s * (s - 1.0),
                 l2 = 2 * s * (s - 0.5);
    u_out = l0 * u.col(0) + l1 * u.col(1) + l2 * u.col(2);
  }
}

}  // namespace vertiplan::transcription
