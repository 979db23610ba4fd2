#include "solver/transcription/collocation_scheme.h"

#include "solver/transcription/collocation_trapezoidal.h"
#include "solver/transcription/hermite_simpson.h"

namespace vertiplan::transcription {

std::string ToString(CollocationScheme scheme) {
  switch (scheme) {
    case CollocationScheme::kTrapezoidal:
      return "trapezoidal";
    case CollocationScheme::kHermiteSimpson:
      return "hermite_simpson";
  }
  return "unknown";
}

const SchemeStencil& StencilFor(CollocationScheme scheme) {
  static const SchemeStencil trapezoidal = TrapezoidalStencil();
  static const SchemeStencil hermite_simpson = HermiteSimpsonStencil();
  return scheme == CollocationScheme::kTrapezoidal ? trapezoidal
                                                   : hermite_simpson;
}

void InterpolateInterval(CollocationScheme scheme, double h, double s,
                         const Eigen::MatrixXd& x, const Eigen::MatrixXd& f,
                         const Eigen::MatrixXd& u,
                         Eigen::Ref<Eigen::VectorXd> x_out,
                         Eigen::Ref<Eigen::VectorXd> u_out) {
  if (scheme == CollocationScheme::kTrapezoidal) {
    InterpolateTrapezoidal(h, s, x, f, u, x_out, u_out);
  } else {
    InterpolateHermiteSimpson(h, s, x, f, u, x_out, u_out);
  }
}

}  // namespace vertiplan::transcription
