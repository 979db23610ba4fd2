#include "solver/transcription/collocation_solution.h"

#include <algorithm>

namespace vertiplan::transcription {

void CollocationSolution::SampleInterval(int p, int k, double r,
                                         Eigen::Ref<Eigen::VectorXd> x,
                                         Eigen::Ref<Eigen::VectorXd> u) const {
  const CollocationPhaseSolution& ph = phases[p];
  const int ppi = StencilFor(scheme).points_per_interval;
  const int first = k * ppi;
  const double h = ph.duration * ph.mesh.fractions[k];
  InterpolateInterval(scheme, h, r, ph.x.middleCols(first, ppi + 1),
                      ph.f.middleCols(first, ppi + 1),
                      ph.u.middleCols(first, ppi + 1), x, u);
}

void CollocationSolution::Sample(int p, double s, Eigen::Ref<Eigen::VectorXd> x,
                                 Eigen::Ref<Eigen::VectorXd> u) const {
  const CollocationPhaseSolution& ph = phases[p];
  const std::vector<double> b = ph.mesh.Breakpoints();
  s = std::clamp(s, 0.0, 1.0);
  int k =
      static_cast<int>(std::upper_bound(b.begin(), b.end(), s) - b.begin()) - 1;
  k = std::clamp(k, 0, ph.mesh.num_intervals() - 1);
  const double r = (s - b[k]) / ph.mesh.fractions[k];
  SampleInterval(p, k, std::clamp(r, 0.0, 1.0), x, u);
}

}  // namespace vertiplan::transcription
