#include "solver/scp/subproblem_accuracy.h"

#include <algorithm>
#include <cmath>

namespace vertiplan::scp {

double InexactTolerance(const Options& options, double reference_defect) {
  if (!(options.inexact_defect_fraction > 0.0)) return 0.0;
  const double t = std::min(options.inexact_max_tolerance,
                            options.inexact_defect_fraction * reference_defect);
  const conic::Settings& c = options.conic;
  const double tight =
      std::max({c.tol_feas, std::min(c.tol_gap_abs, c.tol_gap_rel)});
  return std::isfinite(t) && t > tight ? t : 0.0;
}

bool MeetsTolerance(const conic::IterationRecord& r, double tol) {
  return r.primal_residual <= tol && r.dual_residual <= tol &&
         r.gap <= tol * std::max(1.0, std::abs(r.primal_objective));
}

bool NearlyInfeasible(const std::vector<conic::IterationRecord>& h,
                      double tol_feas, int min_iterations) {
  const int n = static_cast<int>(h.size());
  if (n < 4 || h.back().iteration < min_iterations) return false;
  const conic::IterationRecord& a = h[n - 1];
  if (!(a.primal_residual > tol_feas && a.mu < a.primal_residual)) return false;
  const conic::IterationRecord& b = h[n - 4];
  const bool stalled =
      a.primal_residual >= 0.5 * b.primal_residual && a.mu <= 1e-2 * b.mu;
  double best = a.primal_residual;
  for (const conic::IterationRecord& r : h) {
    best = std::min(best, r.primal_residual);
  }
  return stalled || a.primal_residual >= 10.0 * best;
}

}  // namespace vertiplan::scp
