#include "solver/nlp/interval_error.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "solver/nlp/dormand_prince.h"

namespace vertiplan::nlp {

std::vector<std::vector<double>> IntervalErrors(
    const transcription::CollocationProblem& problem,
    const transcription::CollocationSolution& s) {
  std::vector<std::vector<double>> errors(s.phases.size());
  for (size_t p = 0; p < s.phases.size(); ++p) {
    const auto& ph = s.phases[p];
    const auto& fn = *problem.phases[p].functions;
    const int nx = static_cast<int>(ph.x.rows()),
              nu = static_cast<int>(ph.u.rows());
    const Eigen::VectorXd denom =
        Eigen::VectorXd::Ones(nx) + ph.x.cwiseAbs().rowwise().maxCoeff();
    const std::vector<double> b = ph.mesh.Breakpoints();
    const int step = transcription::StencilFor(s.scheme).points_per_interval;
    Eigen::VectorXd xi(nx), ui(nu), z(nx + nu), out(fn.num_outputs());
    errors[p].assign(ph.mesh.num_intervals(), 0.0);
    for (int k = 0; k < ph.mesh.num_intervals(); ++k) {
      const double h = ph.duration * ph.mesh.fractions[k];
      if (!(h > 0.0)) continue;
      // Time measured from the interval start.
      OdeFunction rhs = [&](double t, const Eigen::VectorXd& x,
                            Eigen::VectorXd& xdot) {
        s.SampleInterval(static_cast<int>(p), k, std::clamp(t / h, 0.0, 1.0),
                         xi, ui);
        z << x, ui;
        fn.Evaluate(z, out);
        xdot = out.head(nx);
      };
      Eigen::VectorXd x = ph.x.col(k * step);
      double t = 0.0, worst = 0.0;
      for (double r : {0.25, 0.5, 0.75, 1.0}) {
        if (!IntegrateDormandPrince(rhs, t, r * h, x)) {
          worst = std::numeric_limits<double>::infinity();
          break;
        }
        t = r * h;
        s.SampleInterval(static_cast<int>(p), k, r, xi, ui);
        worst = std::max(worst,
                         ((xi - x).cwiseAbs().cwiseQuotient(denom)).maxCoeff());
      }
      errors[p][k] = worst;
    }
  }
  return errors;
}

double MaxError(const std::vector<std::vector<double>>& errors) {
  double m = 0.0;
  for (const auto& e : errors) {
    for (double v : e) m = std::max(m, v);
  }
  return m;
}

}  // namespace vertiplan::nlp
